#include "experiments/load_train.hpp"

#include <algorithm>

namespace dem {

RecordedCurve record_through_load_train(const ShearBoxConfig::Extensions& e, double normal_load_N,
                                        const std::vector<double>& x, const std::vector<double>& f,
                                        const std::vector<double>& dilation) {
  RecordedCurve r;
  if (e.seating_offset > 0.0) {
    r.displacement_m = {0.0};
    r.shear_force_N = {0.0};
    if (!dilation.empty()) r.dilation_m = {0.0};
  }
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double force = f[k] + (x[k] > 0.0 ? e.box_friction * normal_load_N : 0.0);
    const double spring = e.machine_compliance > 0.0 ? force / e.machine_compliance : 0.0;
    // The actuator only advances: where the mapping would step back (the force drops faster than k
    // times the ring's advance: snap-back), the real load train jumps, the force falling at fixed travel.
    const double travel = std::max(x[k] + spring + e.seating_offset, r.displacement_m.empty() ? 0.0 : r.displacement_m.back());
    r.displacement_m.push_back(travel);
    r.shear_force_N.push_back(force);
    if (!dilation.empty()) r.dilation_m.push_back(dilation[k]);
  }
  return r;
}

}  // namespace dem
