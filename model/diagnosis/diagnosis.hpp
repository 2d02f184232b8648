#pragma once
// What the simulation gets wrong (docs/diagnosis.md): compare a frozen base model with measured direct shear
// curves, fit each catalogue effect's one parameter, rank the effects by an information criterion that
// accounts for correlated residuals, name one only when it beats `none` clearly, and measure the gain.
//
// Residual model. At each measured point x of the curve at load L the base model gives the mean m(x)
// of K packings' recorded curves. The residual F(x) - m(x) has two parts: the data's own noise
// (sigma_n, estimated from the second differences of the measured curve) and the packing-to-packing
// scatter of the DEM, s^2(x) (1 + 1/K) (the data come from a packing the model did not see). The
// second part is smooth in x, so neighbouring residuals are correlated: the effective number of
// independent points is n_eff = n (1 - rho) / (1 + rho), rho the lag-1 autocorrelation of the base
// model's standardised residuals (Bayley & Hammersley 1946 for an AR(1) sequence).
//
// Criterion. chi2(theta) = sum (F - m_theta)^2 / v_theta + ln(v_theta / v_base) (Gaussian -2 ln L;
// v_theta from the candidate's own packings, since an effect can change the scatter), scaled to
// independent points: X(theta) = chi2 n_eff / n. BIC = X + k ln n_eff (Schwarz 1978; k = 1 parameter per effect, 0 for none), so
// delta_BIC(effect) = X(theta*) - X_none + ln n_eff. Rule: the effect with the lowest delta_BIC is
// named when delta_BIC <= the threshold (Options::delta_bic_threshold: -10, "very strong" evidence on the
// Kass & Raftery 1995 scale, unless chosen otherwise, as for eight packings in docs/diagnosis.md); else none.
// The packings' own null: with each base packing in turn as the data and the other K - 1 as the model,
// the same fit gives each effect's delta_BIC where no effect is (a packing's deviation alone); the
// effect must also beat the lowest of these, so the rule's threshold is min(threshold, null_1, ..., null_K).
// Packing strength and stiffness: most of one packing's deviation from another is a factor on its whole
// curve (a stronger or weaker bed at every load) and a stretch along the displacement (a stiffer or
// softer bed). Every model, none included, is compared with the data as m_theta + c . u, u = (m_theta,
// x dm_theta/dx), c ~ N(0, P), P from the base packings' own coefficients (x (1 + 1/K)); c enters
// linearly, so it is marginalised exactly (a rank-two term in the residual covariance): an effect is
// named for what a stronger, weaker, stiffer or softer bed cannot explain.
// Dilation (Options::dilation, off by default): the measured dilation as a second channel beside the
// force, with its own noise, packing scatter and n_eff.
// ci95 (ci_method "profile_likelihood+packing_refits"): the profile-likelihood interval (the values
// with X <= X(theta*) + 3.84, one parameter) widened in ln(value) by the packing share: each base
// packing's deviation from the others' mean is added to the data and the fit repeated; with s_p the
// spread of ln(value) over the K refits, each half-width is sqrt(h_fit^2 + (t_{0.975,K} s_p)^2). The
// measured specimen is a packing the model never ran, and its deviation is smooth and shared by every
// load, which the profile likelihood (points independent after n_eff) does not see.
#include <stdexcept>
#include <string>
#include <vector>

#include "calibration/calibration.hpp"

namespace dem::diagnosis {

// The catalogue: effect names as in the [extensions] table, each with the range its parameter is
// searched over (log-spaced, scanned on a grid, then refined).
struct Effect {
  std::string name;       // machine_compliance, seating_offset, rolling_resistance, box_friction
  std::string unit;
  double lo = 0.0, hi = 0.0;  // search range of the parameter
  bool needs_dem = false;     // rolling_resistance changes the contacts: new DEM runs per value
};
// The effect catalogue the diagnosis chooses from (not the verification catalogue of checks).
std::vector<Effect> effects();
// Sets the effect's parameter on a configuration (std::invalid_argument for an unknown name).
void set_effect(ShearBoxConfig& c, const std::string& name, double value);

struct Options {
  std::vector<unsigned> seeds{107, 108, 109, 110};  // packings of the base model
  std::vector<double> dem_grid{0.02, 0.04, 0.08, 0.12, 0.16, 0.24, 0.32, 0.48};  // rolling_resistance values run
  double delta_bic_threshold = -10.0;
  int pair_grid = 41;  // values per parameter in the joint fit of two effects (then refined once)
  int points_per_curve = 40;  // measured points used per curve (evenly spaced in displacement)
  double gradient_range_m = 1e-3;  // curve parts: the initial stiffness over 0 <= x <= this (calibration's step 1)
  // Fit the measured dilation beside the force (a second channel, its own noise and correlation). Off by
  // default: on the twin specimen the packings' dilation scatter swamps every effect (docs/diagnosis.md).
  bool dilation = false;
  // Marginalise the measured specimen's packing strength factor and its stiffness factor (the curve
  // stretched along the displacement): docs/diagnosis.md, packing strength and stiffness.
  bool packing_strength = true;
  bool packing_stiffness = true;
  // The packings' own null (docs/diagnosis.md, the packings' own null): each base packing in turn is the
  // data and the others the model; an effect is named only when its delta_BIC is below what every one
  // of them reached for it. Needs at least 3 packings.
  bool packing_null = true;
  bool effect_pairs = true;  // fit every pair of effects (effect_sets); off, only none and the singles
};

// The method behind every ci95 (JSON `ci_method`).
inline constexpr const char* ci_method = "profile_likelihood+packing_refits";

struct Candidate {
  std::string effect;
  double value = 0.0, ci_lo = 0.0, ci_hi = 0.0;  // ci: fit and packing share together
  double delta_bic = 0.0;
  double fit_lo = 0.0, fit_hi = 0.0;  // the profile-likelihood interval alone
  double packing_sd_log = 0.0;        // s_p: the spread of ln(value) over the packing refits
  std::vector<double> null_delta_bic;  // the effect's delta_BIC with each base packing as the data
  double threshold = 0.0;              // what delta_BIC must reach: the rule's, or below every null
};

// Effects fitted together: none (no names), one effect, or a pair; ranked by delta_BIC (k = number of
// names). `chosen` marks the diagnosis' set: the single rule's choice, or the best pair when its
// delta_BIC is below that choice's by the rule's margin again.
struct EffectSet {
  std::vector<std::string> names;
  std::vector<double> values;  // each name's fitted parameter
  double delta_bic = 0.0;
  bool chosen = false;
};

struct LoadResidual {
  double normal_load_N = 0.0;
  double rmse_N = 0.0, mean_N = 0.0;  // base model against the data
  double noise_floor_N = 0.0;         // rms of sqrt(v) over the points: what the packings alone explain
  // by displacement range (thirds of the measured range): mean residual [N]
  double early_N = 0.0, middle_N = 0.0, late_N = 0.0;
};

// Peaks-only data cannot be diagnosed this way (the curves carry the evidence): DiagnosisError says so.
struct DiagnosisError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Which part of the curve the base model misses, and by how much (docs/diagnosis.md, curve parts): the
// measured curve at one load against the base model's packing mean at the same displacements.
struct CurveParts {
  double normal_load_N = 0.0;
  // initial stiffness: least-squares slope of F over 0 <= x <= gradient_range [N/m]; NaN when fewer than 3
  // measured points lie there
  double gradient_measured_N_m = 0.0, gradient_base_N_m = 0.0;
  // peak: the largest force and where it is [N], [m]
  double peak_measured_N = 0.0, peak_base_N = 0.0, peak_at_measured_m = 0.0, peak_at_base_m = 0.0;
  // post-peak: mean of measured - base after the measured peak [N]; NaN when the data peak in the
  // last tenth of their range (no post-peak part to compare)
  double post_peak_mean_N = 0.0;
  // dilation at the last measured point [m]; NaN when the data have no dilation
  double dilation_measured_m = 0.0, dilation_base_m = 0.0;
};
// x, f (and dilation, or empty): the measured curve; base_f, base_dilation: the base model at the same x
// (NaN where it does not reach). The initial stiffness is NaN when fewer than 3 measured points lie in the
// gradient range (a seating slack as long as the range).
CurveParts curve_parts(double normal_load_N, const std::vector<double>& x, const std::vector<double>& f,
                       const std::vector<double>& dilation, const std::vector<double>& base_f,
                       const std::vector<double>& base_dilation, double gradient_range_m);

struct CurvePoint {
  double x = 0.0, measured = 0.0, base = 0.0, extended = 0.0, sd = 0.0;
};

struct Result {
  std::string effect = "none";
  std::string parameter_name;
  double value = 0.0, ci_lo = 0.0, ci_hi = 0.0;
  double fit_lo = 0.0, fit_hi = 0.0, packing_sd_log = 0.0;  // as in Candidate
  std::vector<Candidate> candidates;  // best first
  std::vector<EffectSet> effect_sets;  // none, the singles and the pairs, best first
  std::vector<std::string> effect_set;  // the chosen set's names (empty: none)
  std::vector<LoadResidual> residuals;
  std::vector<CurveParts> curve_parts;  // per training load
  double n_points = 0.0, n_eff = 0.0, rho = 0.0, noise_N = 0.0;
  bool dilation_channel = false;  // the dilation curves were fitted beside the force
  double rho_dilation = 0.0;      // the dilation channel's lag-1 correlation
  double strength_sd = 0.0;       // sd of the packing strength factor, from the base packings
  double stiffness_sd = 0.0;      // sd of the packing stiffness factor (x stretch), from the base packings
  double rmse_before_N = 0.0, rmse_after_N = 0.0;
  std::string gain_on;  // "held-out data" or "leave-one-load-out"
  std::vector<std::vector<CurvePoint>> training_points;  // per load, for the report's plots
  std::vector<std::string> log;
};


// check: held-out curves (empty normal_loads_N: leave-one-load-out on the training loads instead).
Result diagnose(const calibration::Measured& train, const calibration::Measured& check, const ShearBoxConfig& base,
                const Options& o, calibration::Simulator& sim);

}  // namespace dem::diagnosis
