#include "calibration/calibration.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <numeric>
#include <random>

#include "analysis/mohr_coulomb.hpp"
#include "calibration/steps.hpp"
#include "core/text.hpp"

namespace dem::calibration {

namespace {
double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }
}  // namespace

double refit_bond_radius(const std::vector<ResponsePoint>& response, const std::vector<double>& measured_peak_N,
                         std::size_t left_out) {
  if (response.size() < 3) return 0.0;
  const std::size_t nl = measured_peak_N.size();
  std::vector<double> lx;
  std::vector<std::vector<double>> mean_peak;  // [probe][load]
  for (const auto& pt : response) {
    lx.push_back(std::log(pt.bond_radius_m));
    std::vector<double> mp(nl, 0.0);
    for (const auto& per : pt.peak_N)
      for (std::size_t l = 0; l < nl; ++l) mp[l] += per[l] / double(pt.peak_N.size());
    mean_peak.push_back(mp);
  }
  auto sse = [&](double x) {  // x in [lx.front(), lx.back()]
    std::size_t k = 0;
    while (k + 2 < lx.size() && x > lx[k + 1]) ++k;
    const double w = (x - lx[k]) / (lx[k + 1] - lx[k]);
    double s = 0.0;
    for (std::size_t l = 0; l < nl; ++l) {
      if (l == left_out) continue;
      const double p = (1.0 - w) * mean_peak[k][l] + w * mean_peak[k + 1][l];
      s += std::pow(p / measured_peak_N[l] - 1.0, 2);
    }
    return s;
  };
  const int n = 2000;
  int best = 0;
  double fbest = sse(lx.front());
  for (int i = 1; i <= n; ++i) {
    const double f = sse(lx.front() + (lx.back() - lx.front()) * i / double(n));
    if (f < fbest) fbest = f, best = i;
  }
  if (best == 0 || best == n) return 0.0;
  return std::exp(lx.front() + (lx.back() - lx.front()) * best / double(n));
}

std::vector<ShearBoxConfig> with_packings(const ShearBoxConfig& c, const std::vector<unsigned>& seeds) {
  std::vector<ShearBoxConfig> v;
  for (unsigned s : seeds) {
    v.push_back(c);
    v.back().seed = s;
  }
  return v;
}

void set_shear_modulus(ShearBoxConfig& c, double G) {
  c.soil.young_modulus = 2.0 * G * (1.0 + c.soil.poisson_ratio);  // E = 2 G (1 + nu)
}

Measured simulate_measured(Simulator& sim, const ShearBoxConfig& truth, const std::vector<double>& loads,
                           int peak_window, double noise, std::uint64_t noise_seed, std::vector<Curve>* curves_out) {
  return measured_from_curves(sim.shear({truth}, loads)[0], loads, peak_window, noise, noise_seed, curves_out);
}

Measured measured_from_curves(std::vector<Curve> curves, const std::vector<double>& loads, int peak_window,
                              double noise, std::uint64_t noise_seed, std::vector<Curve>* curves_out) {
  Measured m;
  m.normal_loads_N = loads;
  for (std::size_t l = 0; l < loads.size(); ++l) {
    Curve& c = curves[l];
    if (noise > 0.0) {
      std::mt19937_64 rng(noise_seed * 1000003ull + static_cast<std::uint64_t>(std::llround(loads[l] * 1000.0)));
      std::normal_distribution<double> white(0.0, noise * curve_peak(c, peak_window));
      for (double& f : c.shear_force_N) f += white(rng);
      // The dilation's own gauge: white noise of sd `noise` x the curve's largest |dilation|, drawn after the force's.
      double top = 0.0;
      for (double z : c.dilation_m) top = std::max(top, std::abs(z));
      std::normal_distribution<double> gauge(0.0, noise * top);
      for (double& z : c.dilation_m) z += gauge(rng);
    }
    m.peak_shear_force_N.push_back(curve_peak(c, peak_window));
    m.curves.push_back({loads[l], c.displacement_m, c.shear_force_N, c.dilation_m});
    if (curves_out) curves_out->push_back(c);
  }
  return m;
}

double bond_stretch_allowance(const System& s) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    if (!s.bonds.intact[k]) continue;
    const auto [i, j] = s.bonds.pair[k];
    sum += s.particles.contact_radius[i] + s.particles.contact_radius[j] - (s.particles.x[j] - s.particles.x[i]).norm();
    ++n;
  }
  if (n == 0) throw CalibrationError("step 4: the sample has no bonds, so the bond stretch allowance is undefined");
  return sum / double(n);
}

double initial_gradient(const std::vector<double>& x, const std::vector<double>& f, double x_max) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < x.size() && k < f.size(); ++k) {
    if (x[k] < 0.0 || x[k] > x_max) continue;
    sx += x[k];
    sy += f[k];
    sxx += x[k] * x[k];
    sxy += x[k] * f[k];
    ++n;
  }
  if (n < 3) throw CalibrationError("step 1: fewer than 3 points of the curve lie within the gradient range 0 ... " +
                                    short_number(x_max) + " m");
  const double d = double(n) * sxx - sx * sx;
  return (double(n) * sxy - sx * sy) / d;
}

Estimate estimate_over_packings(const std::vector<double>& v) {
  Estimate e;
  e.per_packing = v;
  std::vector<double> lv;
  for (double x : v) lv.push_back(std::log(x));
  const double m = mean(lv);
  e.value = e.lo = e.hi = std::exp(m);
  if (v.size() < 2) return e;
  double ss = 0.0;
  for (double x : lv) ss += (x - m) * (x - m);
  const double sd = std::sqrt(ss / double(v.size() - 1));
  const double half = gsl_cdf_tdist_Pinv(0.975, double(v.size() - 1)) * sd * std::sqrt(1.0 + 1.0 / double(v.size()));
  e.lo = std::exp(m - half);
  e.hi = std::exp(m + half);
  return e;
}

double curve_peak(const Curve& c, int window) {
  return analysis::find_peak(c.displacement_m, c.shear_force_N, static_cast<std::size_t>(window)).smoothed;
}

Result calibrate(const Measured& m, const ShearBoxConfig& base, const Options& o, Simulator& sim) {
  Calibration k = begin_calibration(m, base, o, sim);
  const bool curves = !m.curves.empty();
  if (!base.bonds_enabled) {  // a cohesionless soil: the steps that apply (calibration.hpp)
    const auto envelope = analysis::fit_mohr_coulomb(m.normal_loads_N, m.peak_shear_force_N, o.area_m2);
    k.result.log.push_back("steps 2-5 not run: bonds.enabled = false (a cohesionless soil) has no bond strength, contact "
                           "radius, bond stiffness or bond radius; the measured cohesion " +
                           short_number(envelope.cohesion_Pa) + " Pa is left to the friction and the packing");
    if (curves)
      step1_shear_modulus(k);
    else
      k.result.log.push_back("step 1: peaks only, no curves: the shear modulus stays at the configured " +
                             short_number(k.current.soil.shear_modulus()) + " Pa");
    if (!curves) k.result.shear_modulus_Pa = estimate_over_packings({k.current.soil.shear_modulus()});
    k.result.log.push_back("step 6 run: without bonds the ball-ball friction is what sets the peaks");
    step6_friction_from_peaks(k);
    // The peaks also move with G: step 1 again at the fitted friction, and steps 6 and 1 again while
    // step 1 moves G by more than 2 %, at most three rounds in all.
    for (int round = 0; curves && round < 3; ++round) {
      const double before = k.current.soil.shear_modulus();
      step1_shear_modulus(k);
      if (round == 2 || std::abs(k.current.soil.shear_modulus() / before - 1.0) <= 0.02) break;
      step6_friction_from_peaks(k);
    }
    finish_calibration(k);
    return k.result;
  }
  const auto measured_envelope = step2_bond_strengths(k);
  step3_contact_radius(k);
  step4_bond_stiffness(k);
  if (!curves)
    k.result.log.push_back("step 1: peaks only, no curves: the shear modulus stays at the configured " +
                           short_number(k.current.soil.shear_modulus()) + " Pa");
  if (!curves) k.result.shear_modulus_Pa = estimate_over_packings({k.current.soil.shear_modulus()});
  if (curves) steps1_and_5_jointly(k);
  else step5_bond_radius(k);
  auto steps_6_4_5 = [&] {  // step 6, then the bond stiffness and radius again at the new friction
    step6_friction(k, measured_envelope);
    step4_bond_stiffness(k);
    if (curves) steps1_and_5_jointly(k);
    else step5_bond_radius(k);
  };
  if (o.fit_friction) {
    steps_6_4_5();
  } else if (o.fit_friction_when_missed && o.fit == "least_squares") {
    std::vector<double> mean_peak(m.normal_loads_N.size(), 0.0);
    const auto pk = k.peaks(k.current, m.normal_loads_N);
    for (const auto& per : pk)
      for (std::size_t l = 0; l < mean_peak.size(); ++l) mean_peak[l] += per[l] / double(pk.size());
    const double phi = analysis::fit_mohr_coulomb(m.normal_loads_N, mean_peak, o.area_m2).friction_angle_deg;
    const double miss = phi - measured_envelope.friction_angle_deg;
    const std::string what = "the calibrated envelope's friction angle " + short_number(phi, 4) + " deg against the measured " +
                             short_number(measured_envelope.friction_angle_deg, 4) + " deg (" + short_number(miss, 3) + ")";
    if (std::abs(miss) <= o.friction_angle_tolerance_deg) {
      k.result.log.push_back("step 6 not run: " + what + " is within " + short_number(o.friction_angle_tolerance_deg) + " deg");
    } else {
      k.result.log.push_back("step 6 run: " + what + " misses by more than " + short_number(o.friction_angle_tolerance_deg) + " deg");
      const ShearBoxConfig before = k.current;
      const Result kept = k.result;
      try {
        steps_6_4_5();
      } catch (const CalibrationError& e) {
        k.current = before;
        k.result = kept;
        k.result.log.push_back(std::string("step 6 stopped, the calibration before it is kept: ") + e.what());
      }
    }
  }
  finish_calibration(k);
  return k.result;
}

}  // namespace dem::calibration
