#pragma once
// The calibration's steps one by one (calibration.hpp says what each does and why steps 1 and 5 are
// solved together with curves). calibrate() runs them in the paper's order; each is also a unit of its
// own, tested against a simulator with a closed form (validation/test_calibration_steps.cpp).
#include <cstddef>
#include <vector>

#include "analysis/mohr_coulomb.hpp"
#include "calibration/calibration.hpp"

namespace dem::calibration {

// What the steps share: the data and the options (copies), the simulator, the configuration as
// calibrated so far and the result being filled (each step appends what it did to result.log).
struct Calibration {
  Measured measured;
  Options options;
  Simulator& sim;
  ShearBoxConfig current;
  Result result;

  // The configuration once per packing of the options.
  std::vector<ShearBoxConfig> packings(const ShearBoxConfig& c) const;
  // The peaks of configuration c at the loads, [packing][load].
  std::vector<std::vector<double>> peaks(const ShearBoxConfig& c, const std::vector<double>& at);
  // The indices of the loads step 5 fits: all for least_squares, one for one_load.
  std::vector<std::size_t> fit_loads() const;
};

// Checks the data and options (CalibrationError naming what is wrong) and starts from `base`, whose
// packings settle at its own shear modulus in every probe.
Calibration begin_calibration(const Measured& m, const ShearBoxConfig& base, const Options& o, Simulator& sim);

// Step 2: tau_c = the measured cohesion, sigma_c = 2 tau_c (or the strengths as configured). Returns the
// Mohr-Coulomb fit of the measured peaks (step 6 matches its slope).
analysis::MohrCoulomb step2_bond_strengths(Calibration& k);
// Step 3: the contact radius factor as configured.
void step3_contact_radius(Calibration& k);
// Step 4: S_n = S_t = tau_c / du, du = bond_stretch_allowance averaged over the packings.
void step4_bond_stiffness(Calibration& k);
// Steps 1 and 5 together (curves): Gauss-Newton in (ln G, ln R_B), the last iterations pooled.
void steps1_and_5_jointly(Calibration& k);
// Step 1 alone (curves; a cohesionless soil): the G whose simulated initial gradient at the lowest load
// matches the measured one, a Brent root in ln G of the packing-mean ln(gradient ratio).
void step1_shear_modulus(Calibration& k);
// Step 5 alone (peaks only): the bond radius by a root at one load or least squares over all loads.
void step5_bond_radius(Calibration& k);
// Step 6: the ball-ball friction whose envelope slope matches the measured one.
void step6_friction(Calibration& k, const analysis::MohrCoulomb& measured);
// Step 6 of a cohesionless soil: the friction whose peaks match the measured ones in level, a Brent root
// in ln mu of the packing-mean of the mean relative error (simulated / measured - 1) over the loads. Without bonds
// the envelope's intercept is friction and interlocking too, and its slope flattens with mu while the
// peaks still rise (docs/calibration.md, cohesionless soils), so the slope alone cannot carry mu.
void step6_friction_from_peaks(Calibration& k);
// The calibrated model's peaks at the measured loads, and the calibrated configuration.
void finish_calibration(Calibration& k);

}  // namespace dem::calibration
