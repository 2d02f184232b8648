#include "plugins/plugin_loader.hpp"

#include <dlfcn.h>

#include <stdexcept>

#include "contact/law_abi.h"

namespace dem::verification {

AnyLaw load_plugin_law(const std::string& path) {
  auto fail = [&](const std::string& what) { return std::runtime_error("--plugin " + path + ": " + what); };
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw fail(std::string("cannot load it (") + dlerror() + ")");
  auto entry = reinterpret_cast<shearbox_contact_law_fn>(dlsym(handle, "shearbox_contact_law"));
  if (!entry) throw fail("it exports no function shearbox_contact_law (see model/contact/law_abi.h)");
  const shearbox_law* api = entry();
  if (!api) throw fail("shearbox_contact_law() returned no law");
  if (api->abi_version != SHEARBOX_LAW_ABI_VERSION)
    throw fail("its abi_version is " + std::to_string(api->abi_version) + "; this shearbox reads version " +
               std::to_string(SHEARBOX_LAW_ABI_VERSION));
  if (!api->name || !*api->name) throw fail("its law has no name");
  for (const char* c = api->name; *c; ++c)
    if (!(std::isalnum(static_cast<unsigned char>(*c)) || *c == '_'))
      throw fail(std::string("its law's name \"") + api->name + "\" may hold letters, digits and '_' only");
  if (!api->evaluate) throw fail(std::string("its law \"") + api->name + "\" has no evaluate function");
  if (!api->stored_energy)
    throw fail(std::string("its law \"") + api->name + "\" has no stored_energy function (the energy audit needs it)");
  if (api->tangential_spring != SHEARBOX_TOTAL_DISPLACEMENT && api->tangential_spring != SHEARBOX_INCREMENTAL_FORCE)
    throw fail("tangential_spring = " + std::to_string(api->tangential_spring) +
               " is neither SHEARBOX_TOTAL_DISPLACEMENT (0) nor SHEARBOX_INCREMENTAL_FORCE (1)");
  PluginLaw law;
  law.api = api;
  return AnyLaw{law};
}

}  // namespace dem::verification
