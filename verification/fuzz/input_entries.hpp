#pragma once
// The entry points the fuzz targets and the malformed-input corpus test drive: the text of a file as a
// user would give it to `shearbox`. A rejection is an error of the documented kinds (its message names
// the key or line, the value and what is allowed); anything else escaping is a bug.
#include <string>
#include <string_view>

#include "io/impact_config.hpp"
#include "io/measured_data.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"

namespace dem::fuzz {

// Returns "" when the input is accepted, else the rejection message.
inline std::string consume_config(std::string_view text) {
  try {
    const toml::table t = io::parse_toml(std::string(text), true);
    // The same file as a series and as an impact configuration: both readers must stay in control.
    if (t.contains("impact"))
      (void)io::read_impact(t);
    else
      (void)io::read_series(t);
    return "";
  } catch (const io::ConfigError& e) {
    return e.what();
  }
}

inline std::string consume_measured(std::string_view text) {
  try {
    (void)io::parse_measured(text, "measured.csv", 2, 3.6e-3);  // stresses on a 60 mm x 60 mm box
    return "";
  } catch (const io::MeasuredDataError& e) {
    return e.what();
  }
}

}  // namespace dem::fuzz
