#pragma once
// What a direct shear machine records, given what the ring does (the diagnosis' rig extensions, docs/diagnosis.md). The DEM
// moves the ring at a prescribed speed and gives its resisting force F(x); the instruments read the
// actuator's travel and the load cell's force. Three departures, each off at 0:
//   box_friction mu_b:       the load cell also carries ring-on-ring friction, F_rec = F + mu_b N (x > 0);
//   machine_compliance k:    the load train is a spring, the actuator runs ahead by F_rec / k;
//   seating_offset d0:       the actuator travels d0 before it engages the ring (F_rec = 0 meanwhile).
// Quasi-static (the DEM curve is rate-independent at these speeds), so the recorded curve is the ring's
// curve mapped point by point: x_rec = x + F_rec / k + d0, preceded by (0, 0) and (d0, 0) when d0 > 0;
// the actuator never steps back (x_rec is kept non-decreasing and >= 0: a snap-back is a force drop at
// fixed travel).
// With a rigid specimen-spring of stiffness k_s the recorded stiffness is k_s k / (k_s + k).
#include <vector>

#include "experiments/shear_box.hpp"

namespace dem {

struct RecordedCurve {
  std::vector<double> displacement_m, shear_force_N, dilation_m;  // dilation: empty when none was given
};

RecordedCurve record_through_load_train(const ShearBoxConfig::Extensions& e, double normal_load_N,
                                        const std::vector<double>& ring_displacement_m,
                                        const std::vector<double>& ring_force_N,
                                        const std::vector<double>& ring_dilation_m = {});

}  // namespace dem
