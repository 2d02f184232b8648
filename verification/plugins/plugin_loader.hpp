#pragma once
// Loads a contact law compiled outside this project: a shared library exporting
// `shearbox_contact_law` (model/contact/law_abi.h). docs/add-a-contact-law.md walks through one.
#include <string>

#include "contact/registry.hpp"

namespace dem::verification {

// The plug-in's law; the library stays loaded until the process ends. Throws std::runtime_error naming
// the file and the problem (cannot be opened, no shearbox_contact_law, another ABI version, a missing
// name or evaluate function, an unknown tangential_spring).
AnyLaw load_plugin_law(const std::string& path);

}  // namespace dem::verification
