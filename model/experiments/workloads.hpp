#pragma once
// Workloads shared by the benchmarks, the peer-race exporter and the thread-determinism test: the
// paper's shear-box sample and dense polydisperse packings of N spheres.
#include <cstddef>

#include "experiments/shear_box.hpp"
#include "integrate/system.hpp"

namespace dem::workloads {
// The settled shear-box sample of the paper's configuration (seed 1), bonded or not, cached per process.
const dem::Sample& shear_box_sample(bool bonded);
// A dense packing of n spheres (radius 2.00-2.01 mm) on a cubic lattice whose neighbours all overlap a
// little (<= 24 um), closed in a box of six planes (walls 0-5: x lo, x hi, y lo, y hi, z lo, z hi),
// small random velocities, paper material, no gravity. Deterministic.
dem::System dense_packing(std::size_t n);
}  // namespace dem::workloads
