#pragma once
// Bitwise comparison of two shear-test time series (the recorded quantities the tests gate on).
#include <cstddef>

#include "experiments/shear_box.hpp"

namespace validation {
// Number of records whose shear force, normal force, dilation or intact-bond count differ in any bit.
// The two series must have the same length (checked by the caller).
inline std::size_t records_differing(const dem::ShearResult& a, const dem::ShearResult& b) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.records.size(); ++k)
    n += a.records[k].shear_force_N != b.records[k].shear_force_N ||
         a.records[k].normal_force_N != b.records[k].normal_force_N ||
         a.records[k].dilation_m != b.records[k].dilation_m || a.records[k].intact_bonds != b.records[k].intact_bonds;
  return n;
}
}  // namespace validation
