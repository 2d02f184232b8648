#pragma once
// OpenMP loops are split only when there is enough work: for a handful of particles (the impact and
// bond tests) the fork-join costs far more than the loop. Results never depend on this choice,
// because every loop writes each output slot from exactly one iteration.
#include <cstddef>

namespace dem {
inline bool parallel_worthwhile(std::size_t iterations) { return iterations >= 512; }
}  // namespace dem
