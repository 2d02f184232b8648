#pragma once
// The [impact] TOML layout of `shearbox impact --config FILE.toml` (a contract for outside scripts).
#include <string>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "experiments/impact.hpp"

namespace dem::io {

// Reads and validates the [impact] table; unknown keys are rejected.
ImpactSetup read_impact(const toml::table& root);
// The full default [impact] document, every key with its unit.
std::string default_impact_toml();
// The result as the JSON of `shearbox impact` (NaN becomes null).
nlohmann::json impact_json(const ImpactSetup& s, const ImpactResult& r);

}  // namespace dem::io
