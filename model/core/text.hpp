#pragma once
// Text for messages, logs and console reports (files use the shortest exact form of
// io/parameters.hpp, format_number, instead).
#include <cstdarg>
#include <cstdio>
#include <string>

namespace dem {

// printf's %g with `digits` significant digits.
inline std::string short_number(double v, int digits = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// printf into a string (of any length).
inline std::string formatted(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
inline std::string formatted(const char* fmt, ...) {
  va_list ap, again;
  va_start(ap, fmt);
  va_copy(again, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  std::string s(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(s.data(), s.size() + 1, fmt, again);
  va_end(again);
  return s;
}

}  // namespace dem
