#pragma once
// The paper's five-step calibration of the bonded-sphere model to direct shear data (Kotrocz &
// Kerenyi 2016, "Development of the 3D discrete element model", Steps 1-5), plus an optional step 6.
//   1. shear modulus G (Poisson ratio held) so that the simulated initial gradient of the shear
//      force-displacement curve at the lowest load matches the measured one (curves only);
//   2. bond shear strength = the measured cohesion (OLS of the measured peaks on the shear area),
//      bond normal strength = 2 x that;
//   3. contact radius = the configured multiple of the radius;
//   4. bond stiffness S_n = S_t = tau_c / du, du measured on the sample at bond formation (Eq. 11,
//      see bond_stretch_allowance);
//   5. bond radius by a bracketing root finder (GSL Brent) so that the simulated peak matches the
//      measured peak at one load, or by a bracketing minimiser (GSL Brent) of the squared peak
//      errors over all loads whose probes are then pooled in a smooth fit (steps.cpp);
//   6. (beyond the paper) the ball-ball friction coefficient from the envelope's slope, then steps 4
//      and 5 again: when asked, or by default when the calibrated envelope's friction angle misses the
//      measured one by more than 1 degree (step 5 least squares; if step 6 finds no root, the
//      calibration before it is kept and the log says why).
// A cohesionless soil (bonds.enabled = false) has no bond parameters: steps 2-5 do not apply, step 1
// runs alone (a root in ln G, curves only) and step 6 always runs (without bonds the friction is what
// sets the peaks; matched to the peaks' level, not to the slope), then step 1 again at the fitted
// friction, and steps 6 and 1 again while step 1 moves G by more than 2 % (three rounds at most).
// With curves, steps 1 and 5 are solved together (Gauss-Newton in ln G, ln R_B): the gradient depends
// on the bonds and the peaks on the stiffness, and solving them one after the other converges slowly
// (measured on the synthetic truth: two alternations left R_B +25 ... +68 % off). Every probe runs the
// same packings, settled at the base G (common random numbers), so the solvers see a smooth function of
// the parameters; each packing is also calibrated on its own, and the spread of those values gives the
// reported 95 % interval.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/shear_box.hpp"
#include "runner/test_runner.hpp"

namespace dem::calibration {

struct MeasuredCurve {
  double normal_load_N = 0.0;
  std::vector<double> displacement_m, shear_force_N;
  std::vector<double> dilation_m;  // empty when not measured (positive: the specimen grows)
};
struct Measured {
  std::vector<double> normal_loads_N, peak_shear_force_N;
  std::vector<MeasuredCurve> curves;  // empty: peaks only
};

// Step 4 (Eq. 11): du = 2 R_contact - NO. Read here per bond as the stretch the pair can take before
// its contact radii stop overlapping, Rc_i + Rc_j - |x_i - x_j| at formation, averaged over the
// intact bonds (with equal radii this is 2 Rc - NO, NO the mean centre distance). [m]
double bond_stretch_allowance(const System& s);

// Least-squares slope of F against x over 0 <= x <= x_max (the initial gradient of Step 1). [N/m]
double initial_gradient(const std::vector<double>& x, const std::vector<double>& f, double x_max);

// A positive value with a 95 % interval, in log space (the parameters are scale parameters):
// exp(mean of ln v_p +- t(0.975, n-1) sd(ln v_p) sqrt(1 + 1/n)) over the per-packing values v_p (a
// prediction interval: it covers the packing-to-packing scatter, not only the mean's error).
struct Estimate {
  double value = 0.0, lo = 0.0, hi = 0.0;
  std::vector<double> per_packing;
};
Estimate estimate_over_packings(const std::vector<double>& values);

// How the calibration runs the DEM (it never runs it another way): runner/test_runner.hpp.
using runner::Curve;
using runner::Simulator;

struct Options {
  std::vector<unsigned> seeds{101, 102};  // packings the calibration uses
  std::string fit = "least_squares";     // step 5: "least_squares" over all loads, or "one_load"
  double fit_load_N = 0.0;               // for "one_load": the load (0 = the lowest)
  double area_m2 = 0.0;                  // shear area of the cohesion (step 2)
  double gradient_range_m = 1e-3;        // step 1: displacement range of the initial gradient
  double shear_modulus_min = 2e5, shear_modulus_max = 5e7;  // step 1 bracket [Pa]
  // Step 5 bracket x radius_min. Up to twice the smallest radius: the measured soil's cohesion needs
  // bonds wider than the smallest spheres (docs/calibration.md).
  double bond_radius_min_factor = 0.05, bond_radius_max_factor = 2.0;
  int peak_window = 5;                   // moving-average window of the peak (as the series)
  // Step 2: "cohesion" (the paper: tau_c = the measured cohesion, sigma_c = 2 tau_c) or "configured"
  // (the base's strengths are kept, e.g. measured on bonded specimens, or a synthetic truth's).
  std::string bond_strength = "cohesion";
  bool fit_friction = false;             // step 6 always
  // Step 6 when the calibrated envelope's friction angle misses the measured one by more than the
  // tolerance (least squares only: one_load matches one peak, not a slope).
  bool fit_friction_when_missed = true;
  double friction_angle_tolerance_deg = 1.0;  double tolerance = 0.01;               // relative tolerance of the root finders (and of the joint steps 1 + 5)
  int max_iterations = 30;               // of each root finder
  int joint_iterations = 4;              // Gauss-Newton iterations of the joint steps 1 + 5 (last two pooled)
};

// One probe of step 5 (peaks only, least squares): a bond radius and the peaks it gave [packing][load].
struct ResponsePoint {
  double bond_radius_m = 0.0;
  std::vector<std::vector<double>> peak_N;
};

struct Result {
  Estimate shear_modulus_Pa, bond_radius_m;
  double bond_shear_strength_Pa = 0.0, bond_normal_strength_Pa = 0.0, contact_radius_factor = 0.0;
  double bond_stiffness_Pa_m = 0.0, stretch_allowance_m = 0.0;
  double friction_particle = 0.0;
  bool shear_modulus_fitted = false, friction_fitted = false;
  std::vector<double> simulated_peak_N;  // of the calibrated model, mean over the packings
  std::vector<std::vector<double>> simulated_peak_per_packing_N;
  std::vector<ResponsePoint> bond_radius_response;  // step 5's probes by radius (peaks only, least squares)
  double bond_radius_brent_m = 0.0;  // step 5 (peaks only, least squares): Brent's minimum, before the pooled fit
  std::vector<std::string> log;          // what each step did, in order
  std::vector<int> steps_run;            // the steps that ran, in order (a step run twice listed twice)
  ShearBoxConfig calibrated;
};

// A calibration that cannot proceed (no bracket, too few loads, ...): the message says why, with values.
struct CalibrationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Result calibrate(const Measured& m, const ShearBoxConfig& base, const Options& o, Simulator& sim);

// Step 5 (least squares) again without load `left_out`, on the peaks step 5 measured: each load's
// packing-mean peak interpolated linearly in ln R_B between the probes, the sum of squared relative
// errors over the other loads minimised on that interpolant. Returns R_B [m], or 0 when the minimum is
// at the end of the probed radii (the interpolant cannot tell; rerun the calibration without the load).
double refit_bond_radius(const std::vector<ResponsePoint>& response, const std::vector<double>& measured_peak_N,
                         std::size_t left_out);

// The configuration once per packing seed (the packings every probe of a calibration or diagnosis runs).
std::vector<ShearBoxConfig> with_packings(const ShearBoxConfig& c, const std::vector<unsigned>& seeds);

// G with the Poisson ratio held (E = 2 G (1 + nu)).
void set_shear_modulus(ShearBoxConfig& c, double G);

// Synthetic "measured" data: the curves and peaks of configuration `truth` (its own packing) at the
// loads, with the dilation the simulator records. noise > 0 adds white Gaussian noise of sd noise x each
// curve's peak to its forces and of sd noise x its largest |dilation| to its dilation (seeded by
// noise_seed and the load, so the same arguments give the same data); peaks are of the noisy curves.
Measured simulate_measured(Simulator& sim, const ShearBoxConfig& truth, const std::vector<double>& loads,
                           int peak_window, double noise = 0.0, std::uint64_t noise_seed = 0,
                           std::vector<Curve>* curves_out = nullptr);

// The same from curves already run (one per load, in the loads' order): the noise and peaks of
// simulate_measured, for curves that were transformed first (a load train applied to a clean run).
Measured measured_from_curves(std::vector<Curve> curves, const std::vector<double>& loads, int peak_window,
                              double noise = 0.0, std::uint64_t noise_seed = 0, std::vector<Curve>* curves_out = nullptr);

// The peak of a curve as the series defines it (maximum of the centred moving average).
double curve_peak(const Curve& c, int window);

}  // namespace dem::calibration
