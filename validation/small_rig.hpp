#pragma once
// The small rig of the thread-count tests: a 32 mm box of 1.5-2.5 mm spheres that settles in 0.3 s and
// shears 0.3 mm at 3.32 mm/s, small enough to run twice (1 and 2 threads) in a medium-tier test.
#include "experiments/shear_box.hpp"

namespace validation {
inline dem::ShearBoxConfig small_rig() {
  dem::ShearBoxConfig c;
  c.box_radius = 0.016;
  c.ring_height = 0.008;
  c.radius_min = 0.0015;
  c.radius_max = 0.0025;
  c.rim_width = 0.008;
  c.fill_height = 0.045;
  c.sleeve_height = 0.05;
  c.settle_time_max = 0.3;
  c.settle_damping_time_max = 0.3;
  c.shear_distance = 3e-4;
  c.shear_speed = 3.32e-3;
  c.record_interval = 1e-3;
  return c;
}
}  // namespace validation
