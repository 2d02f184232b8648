#pragma once
// Numbers in messages and logs: printf's %g with `digits` significant digits (files use the shortest
// exact form of io/parameters.hpp, format_number, instead).
#include <cstdio>
#include <string>

namespace dem {
inline std::string short_number(double v, int digits = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
}  // namespace dem
