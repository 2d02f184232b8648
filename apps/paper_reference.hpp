#pragma once
// Reference numbers of Kotrocz & Kerenyi (2016), Tables 2 and 3 (also in data/kotrocz2016/ with their
// source; the validation tests check that the two agree).
#include <array>

namespace shearbox::paper {
inline constexpr std::array<double, 3> loads_N{200.0, 400.0, 600.0};
inline constexpr std::array<double, 3> simulated_peak_N{165.99, 237.56, 288.72};  // Table 2, EDEM
inline constexpr std::array<double, 3> measured_peak_N{179.03, 215.23, 310.54};   // Table 2, laboratory
inline constexpr double simulated_cohesion_Pa = 3.82e4, measured_cohesion_Pa = 3.66e4;  // Table 3
inline constexpr double simulated_phi_deg = 17.06, measured_phi_deg = 17.89;            // Table 3
}  // namespace shearbox::paper
