#pragma once
// What every part of a composed contact law declares (composed_law.hpp): a name, the configuration
// keys it reads (with unit and allowed range), and how many doubles of per-contact history it keeps.
// The declarations are metadata for people and checks: `shearbox verify --describe-laws` prints them, and a
// test holds each key, unit and range to the shear-box parameter table (model/io/parameters.cpp).
#include <array>
#include <cstddef>
#include <limits>
#include <string_view>

namespace dem {

struct PartParameter {
  std::string_view key;    // the configuration key, "section.key"
  std::string_view unit;
  double lo, hi;           // allowed range, as the parameter table has it (ends open or closed there)
  std::string_view meaning;
};

inline constexpr double part_unbounded = std::numeric_limits<double>::infinity();

}  // namespace dem
