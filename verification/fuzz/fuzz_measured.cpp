// libFuzzer target: the measured-data CSV reader (peaks and curves). Built by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>

#include "input_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)dem::fuzz::consume_measured(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
