#include "calibration/calibration.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <numeric>
#include <random>
#include <sstream>
#include <thread>

#include "analysis/mohr_coulomb.hpp"
#include "core/parallel.hpp"
#include "experiments/load_train.hpp"

namespace dem::calibration {

namespace {
std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}
double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

// Runs the jobs on the project's thread pool; rethrows the first error (no job starts after it).
void pool(int threads, std::size_t n, const std::function<void(std::size_t)>& job) {
  for (const auto& e : run_jobs(threads, n, job, true))
    if (e) std::rethrow_exception(e);
}

// 1-D bracketing root of f on [a, b] with GSL's Brent solver; f must change sign.
// The search runs in log x; messages show x.
double brent_root(const std::function<double(double)>& f, double a, double b, double fa, double fb, double tol,
                  int max_iter, const std::string& what) {
  if (fa * fb > 0.0)
    throw CalibrationError(what + ": no root in the bracket [" + num(std::exp(a)) + ", " + num(std::exp(b)) +
                           "] (the relative mismatch is " + num(fa) + " and " + num(fb) +
                           " at its ends); widen the bracket or check the data");
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  struct Ctx {
    const std::function<double(double)>* f;
    double a, b, fa, fb;
  } ctx{&f, a, b, fa, fb};
  gsl_function F;
  F.function = [](double x, void* p) {
    auto* c = static_cast<Ctx*>(p);
    if (x == c->a) return c->fa;  // the ends are known: do not rerun them
    if (x == c->b) return c->fb;
    return (*c->f)(x);
  };
  F.params = &ctx;
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, a, b);
  double root = 0.5 * (a + b);
  for (int it = 0; it < max_iter; ++it) {
    gsl_root_fsolver_iterate(s);
    root = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0.0, tol) == GSL_SUCCESS) break;
  }
  gsl_root_fsolver_free(s);
  return root;
}

// 1-D bracketing minimum of f on [a, b] with GSL's Brent minimiser from an interior point m with
// f(m) < f(a), f(b).
double brent_min(const std::function<double(double)>& f, double a, double m, double b, double fm, double tol,
                 int max_iter) {
  struct Ctx {
    const std::function<double(double)>* f;
  } ctx{&f};
  gsl_function F;
  F.function = [](double x, void* p) { return (*static_cast<Ctx*>(p)->f)(x); };
  F.params = &ctx;
  gsl_min_fminimizer* s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  gsl_min_fminimizer_set_with_values(s, &F, m, fm, a, f(a), b, f(b));
  double x = m;
  for (int it = 0; it < max_iter; ++it) {
    gsl_min_fminimizer_iterate(s);
    x = gsl_min_fminimizer_x_minimum(s);
    if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(s), gsl_min_fminimizer_x_upper(s), 0.0, tol) == GSL_SUCCESS)
      break;
  }
  gsl_min_fminimizer_free(s);
  return x;
}

// A bracket a < m < b of a minimum of f (f(m) below f(a) and f(b)) found by walking downhill from x0
// in steps of `step` growing by 1.6 (Press et al., Numerical Recipes, mnbrak), never leaving [lo, hi].
// At an end with f still falling, the interval next to it is halved until a point below the end turns
// up (found) or the interval is narrower than `width` (not found: the minimum is at the end, m).
struct Bracket {
  double a = 0, m = 0, b = 0, fm = 0;
  bool found = false;
};
Bracket bracket_minimum(const std::function<double(double)>& f, double x0, double step, double lo, double hi,
                        double width) {
  double xa = x0, fa = f(x0);
  double xb = std::clamp(x0 + step, lo, hi);
  if (xb == xa) xb = std::clamp(x0 - step, lo, hi);
  double fb = f(xb);
  if (fb > fa) {
    std::swap(xa, xb);
    std::swap(fa, fb);
  }
  for (;;) {  // f(xb) <= f(xa): keep going from xa through xb
    const double xc = std::clamp(xb + 1.6 * (xb - xa), lo, hi);
    if (xc == xb) break;  // xb is at the end of [lo, hi]
    const double fc = f(xc);
    if (fc > fb) return {std::min(xa, xc), xb, std::max(xa, xc), fb, true};
    xa = xb;
    fa = fb;
    xb = xc;
    fb = fc;
  }
  while (std::abs(xb - xa) > width) {
    const double xm = 0.5 * (xa + xb), fm = f(xm);
    if (fm < fb) return {std::min(xa, xb), xm, std::max(xa, xb), fm, true};
    xa = xm;
    fa = fm;
  }
  return {std::min(xa, xb), xb, std::max(xa, xb), fb, false};
}

double shear_modulus(const ShearBoxConfig& c) { return c.soil.shear_modulus(); }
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
  Measured m;
  m.normal_loads_N = loads;
  auto curves = sim.shear({truth}, loads);
  for (std::size_t l = 0; l < loads.size(); ++l) {
    Curve& c = curves[0][l];
    if (noise > 0.0) {
      std::mt19937_64 rng(noise_seed * 1000003ull + static_cast<std::uint64_t>(std::llround(loads[l] * 1000.0)));
      std::normal_distribution<double> white(0.0, noise * curve_peak(c, peak_window));
      for (double& f : c.shear_force_N) f += white(rng);
    }
    m.peak_shear_force_N.push_back(curve_peak(c, peak_window));
    m.curves.push_back({loads[l], c.displacement_m, c.shear_force_N});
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
                                    num(x_max) + " m");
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

// ---- ParallelSimulator ----------------------------------------------------------------------------

namespace {
std::string settle_key(const ShearBoxConfig& c) {
  std::ostringstream o;
  o.precision(17);
  const double settle_E = c.settle_shear_modulus > 0.0 ? 2.0 * c.settle_shear_modulus * (1.0 + c.soil.poisson_ratio)
                                                        : c.soil.young_modulus;
  o << c.seed << '|' << settle_E << '|' << c.soil.poisson_ratio << '|' << c.contact_radius_factor << '|'
    << c.friction_particle << '|' << c.friction_wall << '|' << c.extensions.rolling_resistance;
  return o.str();
}
}  // namespace

const Sample& ParallelSimulator::settled(const ShearBoxConfig& c) {
  const std::string key = settle_key(c);
  for (const auto& [k, s] : cache_)
    if (k == key) return s;
  ShearBoxConfig u = c;
  u.bonds_enabled = false;
  cache_.emplace_back(key, prepare_sample(u, stop_));
  return cache_.back().second;
}

Sample ParallelSimulator::sample(const ShearBoxConfig& c) {
  Sample s = settled(c);
  if (c.bonds_enabled && c.bond_stage == "after_settling")
    s.report.bonds_formed = form_bonds(s.system.bonds, s.system.particles, c.bond);
  return s;
}

std::vector<std::vector<Curve>> ParallelSimulator::shear(const std::vector<ShearBoxConfig>& packings,
                                                         const std::vector<double>& loads) {
  // The tests the store does not have; the packings they need, settled once each (in parallel) if not
  // seen before; then those tests, in parallel, each kept as it finishes.
  std::vector<std::vector<Curve>> out(packings.size(), std::vector<Curve>(loads.size()));
  std::vector<std::pair<std::size_t, std::size_t>> todo;
  for (std::size_t p = 0; p < packings.size(); ++p)
    for (std::size_t l = 0; l < loads.size(); ++l) {
      if (store_.recall && store_.recall(packings[p], loads[l], out[p][l])) ++recalled_;
      else todo.emplace_back(p, l);
    }
  if (todo.empty()) return out;
  std::vector<std::size_t> missing;
  for (std::size_t p = 0; p < packings.size(); ++p) {
    bool needed = false, have = false;
    for (const auto& t : todo) needed = needed || t.first == p;
    for (const auto& [k, s] : cache_) have = have || k == settle_key(packings[p]);
    for (std::size_t q : missing) have = have || settle_key(packings[q]) == settle_key(packings[p]);
    if (needed && !have) missing.push_back(p);
  }
  std::vector<Sample> fresh(missing.size());
  pool(threads_, missing.size(), [&](std::size_t k) {
    ShearBoxConfig u = packings[missing[k]];
    u.bonds_enabled = false;
    fresh[k] = prepare_sample(u, stop_);
  });
  for (std::size_t k = 0; k < missing.size(); ++k) cache_.emplace_back(settle_key(packings[missing[k]]), std::move(fresh[k]));
  std::vector<Sample> samples(packings.size());
  for (std::size_t p = 0; p < packings.size(); ++p)
    for (const auto& t : todo)
      if (t.first == p) {
        samples[p] = sample(packings[p]);
        break;
      }
  std::mutex keeping;
  std::atomic<std::size_t> done{0};
  const auto batch_start = std::chrono::steady_clock::now();
  try {
    pool(threads_, todo.size(), [&](std::size_t job) {
      const auto [p, l] = todo[job];
      ShearTestState st = start_shear_test(samples[p], packings[p], loads[l]);
      ShearHooks hooks;
      hooks.stop = stop_;
      try {
        continue_shear_test(st, packings[p], hooks);
      } catch (const SimulationError& e) {  // say which test of the batch it was
        const auto& c = packings[p];
        throw SimulationError("shear test of packing " + std::to_string(c.seed) + " at " + num(loads[l]) + " N (G " +
                              num(c.soil.shear_modulus()) + " Pa, R_B " + num(c.bond.radius) + " m, friction " +
                              num(c.friction_particle) + "): " + e.what());
      }
      std::vector<double> x, f, dz;
      for (const auto& q : st.result.records) {
        x.push_back(q.shear_displacement_m);
        f.push_back(q.shear_force_N);
        dz.push_back(q.dilation_m);
      }
      RecordedCurve rec = record_through_load_train(packings[p].extensions, loads[l], x, f, dz);
      out[p][l] = {std::move(rec.displacement_m), std::move(rec.shear_force_N), std::move(rec.dilation_m)};
      const std::lock_guard<std::mutex> lock(keeping);
      ++done;
      if (store_.keep) store_.keep(packings[p], loads[l], out[p][l]);
      if (progress_)
        progress_(done, todo.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count(), tests_);
    });
  } catch (...) {
    tests_ += done;
    throw;
  }
  tests_ += done;
  return out;
}

// ---- the calibration --------------------------------------------------------------------------------

namespace {
// One probe: every packing of the calibration with parameter value x applied by `apply`.
struct Probe {
  double x = 0.0;
  std::vector<std::vector<double>> value;  // [packing][load]: the measured quantity of the probe
};
}  // namespace

Result calibrate(const Measured& m, const ShearBoxConfig& base, const Options& o, Simulator& sim) {
  if (m.normal_loads_N.size() < 2) throw CalibrationError("a calibration needs at least 2 normal loads");
  if (!(o.area_m2 > 0.0)) throw CalibrationError("the shear area must be > 0 m^2");
  if (o.seeds.empty()) throw CalibrationError("the calibration needs at least one packing seed");
  if (o.fit != "least_squares" && o.fit != "one_load")
    throw CalibrationError("step 5 fit \"" + o.fit + "\" is not allowed: least_squares or one_load");
  if (o.bond_strength != "cohesion" && o.bond_strength != "configured")
    throw CalibrationError("step 2 bond_strength \"" + o.bond_strength + "\" is not allowed: cohesion or configured");
  Result r;
  ShearBoxConfig cur = base;
  // Every probe settles its packings at the base G (see ShearBoxConfig::settle_shear_modulus).
  if (!(cur.settle_shear_modulus > 0.0)) cur.settle_shear_modulus = base.soil.shear_modulus();
  const auto& loads = m.normal_loads_N;
  const std::size_t nl = loads.size(), np = o.seeds.size();
  auto packings = [&](const ShearBoxConfig& c) { return with_packings(c, o.seeds); };
  auto peaks = [&](const ShearBoxConfig& c, const std::vector<double>& at) {
    const auto curves = sim.shear(packings(c), at);
    std::vector<std::vector<double>> pk(np, std::vector<double>(at.size()));
    for (std::size_t p = 0; p < np; ++p)
      for (std::size_t l = 0; l < at.size(); ++l) pk[p][l] = curve_peak(curves[p][l], o.peak_window);
    return pk;
  };

  // Step 2: bond strengths from the measured cohesion (or as configured).
  const auto mc = analysis::fit_mohr_coulomb(loads, m.peak_shear_force_N, o.area_m2);
  if (o.bond_strength == "cohesion") {
    if (!(mc.cohesion_Pa > 0.0))
      throw CalibrationError("step 2: the measured peaks give a cohesion of " + num(mc.cohesion_Pa) +
                             " Pa; bonds need a positive cohesion");
    cur.bond.shear_strength = mc.cohesion_Pa;
    cur.bond.normal_strength = 2.0 * mc.cohesion_Pa;
    r.log.push_back("step 2: measured cohesion " + num(mc.cohesion_Pa) + " Pa (OLS of the peaks on " + num(o.area_m2) +
                    " m^2, friction angle " + num(mc.friction_angle_deg) + " deg): tau_c = " +
                    num(cur.bond.shear_strength) + " Pa, sigma_c = " + num(cur.bond.normal_strength) + " Pa");
  } else {
    r.log.push_back("step 2: bond strengths as configured: tau_c = " + num(cur.bond.shear_strength) +
                    " Pa, sigma_c = " + num(cur.bond.normal_strength) + " Pa (measured cohesion " +
                    num(mc.cohesion_Pa) + " Pa not used)");
  }
  r.bond_shear_strength_Pa = cur.bond.shear_strength;
  r.bond_normal_strength_Pa = cur.bond.normal_strength;
  // Step 3: the contact radius factor as configured.
  r.contact_radius_factor = cur.contact_radius_factor;
  r.log.push_back("step 3: contact radius = " + num(cur.contact_radius_factor) + " x the radius (as configured)");

  // Step 4: bond stiffness from the stretch allowance of the bonds at formation (per packing, averaged).
  auto step4 = [&] {
    std::vector<double> du;
    for (const auto& p : packings(cur)) du.push_back(bond_stretch_allowance(sim.sample(p).system));
    r.stretch_allowance_m = mean(du);
    r.bond_stiffness_Pa_m = cur.bond.shear_strength / r.stretch_allowance_m;
    cur.bond.normal_stiffness = cur.bond.shear_stiffness = r.bond_stiffness_Pa_m;
    r.log.push_back("step 4: du = mean of Rc_i + Rc_j - |xi - xj| over the bonds at formation = " +
                    num(r.stretch_allowance_m) + " m; S_n = S_t = tau_c / du = " + num(r.bond_stiffness_Pa_m) + " Pa/m");
  };

  // A parameter search in log space: probes of all packings at once; the per-packing values come from
  // each packing's own mismatch at the joint solution divided by the measured sensitivity.
  struct Search {
    double joint;
    std::vector<double> per_packing;
  };
  auto search_root = [&](const std::string& what, double lo, double hi, const std::function<ShearBoxConfig(double)>& apply,
                         const std::function<std::vector<double>(const ShearBoxConfig&)>& mismatch) {
    std::vector<std::pair<double, double>> seen;  // (log x, joint mismatch)
    auto f = [&](double lx) {
      const auto mm = mismatch(apply(std::exp(lx)));
      seen.emplace_back(lx, mean(mm));
      return seen.back().second;
    };
    const double a = std::log(lo), b = std::log(hi);
    const double fa = f(a), fb = f(b);
    const double root = brent_root(f, a, b, fa, fb, o.tolerance, o.max_iterations, what);
    const auto at = mismatch(apply(std::exp(root)));
    // Sensitivity d(mismatch)/d(log x) from the two probes nearest the root on either side.
    std::sort(seen.begin(), seen.end());
    double slope = (fb - fa) / (b - a);
    for (std::size_t k = 0; k + 1 < seen.size(); ++k)
      if (seen[k].first <= root && seen[k + 1].first >= root && seen[k + 1].first > seen[k].first)
        slope = (seen[k + 1].second - seen[k].second) / (seen[k + 1].first - seen[k].first);
    Search out{std::exp(root), {}};
    for (double v : at) out.per_packing.push_back(std::exp(root - v / slope));
    r.log.push_back(what + ": " + num(out.joint) + " after " + std::to_string(seen.size() + 1) + " probes");
    return out;
  };

  // Steps 1 and 5 together (with curves): the initial gradient depends on the bonds and the peaks on the
  // stiffness, so G and R_B are solved jointly by Gauss-Newton in (ln G, ln R_B) on the residuals
  // [ln(gradient_sim / gradient_meas) at the lowest load, peak_sim / peak_meas - 1 at the fit loads]
  // (one load for "one_load", all for "least_squares"); the Jacobian by forward differences of h = 0.1.
  auto fit_loads = [&] {
    std::vector<std::size_t> at;
    if (o.fit == "least_squares") {
      for (std::size_t l = 0; l < nl; ++l) at.push_back(l);
      return at;
    }
    std::size_t k = 0;
    if (o.fit_load_N > 0.0) {
      k = nl;
      for (std::size_t l = 0; l < nl; ++l)
        if (loads[l] == o.fit_load_N) k = l;
      if (k == nl) throw CalibrationError("step 5: the fit load " + num(o.fit_load_N) + " N is not a measured load");
    }
    return std::vector<std::size_t>{k};
  };
  auto steps_1_and_5 = [&] {
    const MeasuredCurve& low = m.curves.front();
    const double g_meas = initial_gradient(low.displacement_m, low.shear_force_N, o.gradient_range_m);
    if (!(g_meas > 0.0))
      throw CalibrationError("step 1: the measured initial gradient at " + num(low.normal_load_N) + " N is " +
                             num(g_meas) + " N/m; it must be positive");
    const std::vector<std::size_t> at = fit_loads();
    std::vector<double> run_loads{loads.front()};
    for (std::size_t l : at)
      if (l != 0) run_loads.push_back(loads[l]);
    const double lo[2] = {std::log(o.shear_modulus_min), std::log(o.bond_radius_min_factor * cur.radius_min)};
    const double hi[2] = {std::log(o.shear_modulus_max), std::log(o.bond_radius_max_factor * cur.radius_min)};
    int evaluations = 0;
    // Residuals [packing][gradient at the lowest load, peaks at the fit loads, gradients at the other
    // fit loads] at (ln G, ln R_B).
    auto residuals = [&](const double x[2]) {
      ShearBoxConfig c = cur;
      set_shear_modulus(c, std::exp(x[0]));
      c.bond.radius = std::exp(x[1]);
      c.bond.radius_is_factor = false;
      const auto curves = sim.shear(packings(c), run_loads);
      ++evaluations;
      std::vector<std::vector<double>> res(np);
      for (std::size_t p = 0; p < np; ++p) {
        const Curve& cl = curves[p][0];
        res[p].push_back(std::log(std::max(1e-12, initial_gradient(cl.displacement_m, cl.shear_force_N, o.gradient_range_m)) / g_meas));
        auto run_index = [&](std::size_t l) {
          return l == 0 ? std::size_t{0}
                        : static_cast<std::size_t>(std::find(run_loads.begin(), run_loads.end(), loads[l]) - run_loads.begin());
        };
        for (std::size_t l : at)
          res[p].push_back(curve_peak(curves[p][run_index(l)], o.peak_window) / m.peak_shear_force_N[l] - 1.0);
        // With several fit loads, their gradients too: the contacts stiffen with the load (Hertz:
        // k ~ G^(2/3) F^(1/3)) while the bonds do not, which is what tells G from R_B.
        for (std::size_t l : at) {
          if (l == 0) continue;
          const Curve& cu = curves[p][run_index(l)];
          const double gm = initial_gradient(m.curves[l].displacement_m, m.curves[l].shear_force_N, o.gradient_range_m);
          const double gs = initial_gradient(cu.displacement_m, cu.shear_force_N, o.gradient_range_m);
          res[p].push_back(std::log(std::max(1e-12, gs) / std::max(1e-12, gm)));
        }
      }
      return res;
    };
    auto mean_of = [&](const std::vector<std::vector<double>>& res) {
      std::vector<double> v(res[0].size(), 0.0);
      for (const auto& rp : res)
        for (std::size_t k = 0; k < v.size(); ++k) v[k] += rp[k] / double(np);
      return v;
    };
    // Every evaluation is kept: (x, residuals per packing).
    struct Eval {
      double x[2];
      std::vector<std::vector<double>> res;
    };
    std::vector<Eval> evals;
    auto evaluate = [&](double a0, double a1) -> const Eval& {
      const double x[2] = {a0, a1};
      evals.push_back({{a0, a1}, residuals(x)});
      return evals.back();
    };
    // The affine model r(x) = c + J x fitted by least squares to evaluations [first, end) for packing p
    // (p = np: the mean over packings), and its least-squares solution x* = argmin |c + J x|.
    auto affine_solution = [&](std::size_t first, std::size_t p, double out[2]) {
      const std::size_t m_ = evals.size() - first, nr = evals.front().res[0].size();
      double cx[2] = {0, 0};
      for (std::size_t e = first; e < evals.size(); ++e)
        for (int k = 0; k < 2; ++k) cx[k] += evals[e].x[k] / double(m_);
      // Per residual component: r = c + j0 (x0 - cx0) + j1 (x1 - cx1) by least squares.
      double sxx = 0, sxy = 0, syy = 0;
      for (std::size_t e = first; e < evals.size(); ++e) {
        const double d0 = evals[e].x[0] - cx[0], d1 = evals[e].x[1] - cx[1];
        sxx += d0 * d0;
        sxy += d0 * d1;
        syy += d1 * d1;
      }
      const double det = sxx * syy - sxy * sxy;
      if (!(det > 0.0)) return false;
      std::vector<double> c(nr), j0(nr), j1(nr);
      for (std::size_t k = 0; k < nr; ++k) {
        double mr = 0, s0 = 0, s1 = 0;
        auto val = [&](std::size_t e) { return p < np ? evals[e].res[p][k] : mean_of(evals[e].res)[k]; };
        for (std::size_t e = first; e < evals.size(); ++e) mr += val(e) / double(m_);
        for (std::size_t e = first; e < evals.size(); ++e) {
          const double d0 = evals[e].x[0] - cx[0], d1 = evals[e].x[1] - cx[1], y = val(e) - mr;
          s0 += d0 * y;
          s1 += d1 * y;
        }
        j0[k] = (syy * s0 - sxy * s1) / det;
        j1[k] = (sxx * s1 - sxy * s0) / det;
        c[k] = mr;
      }
      // Normal equations of |c + J d| in d = x - cx.
      double A = 0, B = 0, D = 0, g0 = 0, g1 = 0;
      for (std::size_t k = 0; k < nr; ++k) {
        A += j0[k] * j0[k];
        B += j0[k] * j1[k];
        D += j1[k] * j1[k];
        g0 += j0[k] * c[k];
        g1 += j1[k] * c[k];
      }
      const double dd = A * D - B * B;
      if (!(dd > 1e-9 * A * D)) return false;
      out[0] = cx[0] - (D * g0 - B * g1) / dd;
      out[1] = cx[1] - (A * g1 - B * g0) / dd;
      return true;
    };
    double x[2] = {std::log(shear_modulus(cur)), std::log(cur.bond.radius_is_factor ? cur.bond.radius * cur.radius_min
                                                                                    : cur.bond.radius)};
    for (int k = 0; k < 2; ++k) x[k] = std::clamp(x[k], lo[k], hi[k]);
    // Gauss-Newton iterations, each on the triangle x, x + h e_G, x + h e_R (h = 0.1 in ln): the DEM's
    // residuals carry probe-to-probe noise of about 1 %, so the last iterations' points are then pooled
    // in one affine fit, whose solution is the answer (and, packing by packing, the per-packing values).
    const double h = 0.1;
    std::size_t pooled_from = 0;
    for (int it = 0; it < o.joint_iterations; ++it) {
      if (it == std::max(0, o.joint_iterations - 2)) pooled_from = evals.size();  // pool the last two
      const std::size_t first = evals.size();
      evaluate(x[0], x[1]);
      evaluate(x[0] + h, x[1]);
      evaluate(x[0], x[1] + h);
      double next[2];
      if (!affine_solution(first, np, next))
        throw CalibrationError("steps 1 and 5: the gradient and the peaks do not tell G and R_B apart here");
      double step[2] = {next[0] - x[0], next[1] - x[1]};
      const double longest = std::max(std::abs(step[0]), std::abs(step[1]));
      const double shrink = longest > 0.7 ? 0.7 / longest : 1.0;  // at most a factor 2 per iteration
      const auto r0 = mean_of(evals[first].res);
      for (int k = 0; k < 2; ++k) x[k] = std::clamp(x[k] + shrink * step[k], lo[k], hi[k]);
      r.log.push_back("steps 1+5, iteration " + std::to_string(it + 1) + ": gradient residual " + num(r0[0]) +
                      ", peak residual " + num(r0[1]) + " -> G " + num(std::exp(x[0])) + " Pa, R_B " +
                      num(std::exp(x[1])) + " m");
    }
    double pooled[2];
    const bool converged = affine_solution(pooled_from, np, pooled);
    if (converged)
      for (int k = 0; k < 2; ++k) x[k] = std::clamp(pooled[k], lo[k], hi[k]);
    const Eval& fin = evaluate(x[0], x[1]);
    const auto rf = mean_of(fin.res);
    double worst = 0.0;
    for (double v : rf) worst = std::max(worst, std::abs(v));
    for (int k = 0; k < 2; ++k)
      if ((x[k] <= lo[k] || x[k] >= hi[k]) && worst > 0.05)
        throw CalibrationError(std::string("steps 1 and 5: the solution runs into the end of the ") +
                               (k == 0 ? "shear-modulus" : "bond-radius") + " bracket (" + num(std::exp(lo[k])) + " ... " +
                               num(std::exp(hi[k])) + "); largest residual " + num(worst) + "; widen it or check the data");
    // Per packing: the same pooled affine fit on that packing's own residuals.
    std::vector<double> per_g, per_r;
    for (std::size_t p = 0; p < np; ++p) {
      double xp[2] = {x[0], x[1]};
      affine_solution(pooled_from, p, xp);
      per_g.push_back(std::exp(std::clamp(xp[0], lo[0] - 2.0, hi[0] + 2.0)));
      per_r.push_back(std::exp(std::clamp(xp[1], lo[1] - 2.0, hi[1] + 2.0)));
    }
    set_shear_modulus(cur, std::exp(x[0]));
    cur.bond.radius = std::exp(x[1]);
    cur.bond.radius_is_factor = false;
    r.shear_modulus_Pa = estimate_over_packings(per_g);
    r.shear_modulus_Pa.value = std::exp(x[0]);
    r.bond_radius_m = estimate_over_packings(per_r);
    r.bond_radius_m.value = std::exp(x[1]);
    r.shear_modulus_fitted = true;
    r.log.push_back("step 1: shear modulus [Pa] from the gradient " + num(g_meas) + " N/m at " + num(low.normal_load_N) +
                    " N: " + num(std::exp(x[0])) + "; step 5: bond radius [m] " + num(std::exp(x[1])) + " (" +
                    (o.fit == "one_load" ? "the peak at one load" : "least squares over all loads") + "), jointly after " +
                    std::to_string(evaluations) + " probes (the last " + std::to_string(evals.size() - 1 - pooled_from) +
                    " pooled in an affine fit; largest residual there " + num(worst) + ")" +
                    (converged ? "" : " (the pooled fit was singular: the last iterate is kept)"));
  };

  // Step 5: the bond radius from the peaks.
  auto step5 = [&] {
    const double rmin = o.bond_radius_min_factor * cur.radius_min, rmax = o.bond_radius_max_factor * cur.radius_min;
    auto apply = [&](double R) {
      ShearBoxConfig c = cur;
      c.bond.radius = R;
      c.bond.radius_is_factor = false;
      return c;
    };
    if (o.fit == "one_load") {
      const std::size_t at = fit_loads().front();
      auto mismatch = [&](const ShearBoxConfig& c) {
        const auto pk = peaks(c, {loads[at]});
        std::vector<double> v;
        for (const auto& p : pk) v.push_back(p[0] / m.peak_shear_force_N[at] - 1.0);
        return v;
      };
      const Search s = search_root("step 5: bond radius [m] matching the peak at " + num(loads[at]) + " N", rmin, rmax,
                                   apply, mismatch);
      cur.bond.radius = s.joint;
      r.bond_radius_m = estimate_over_packings(s.per_packing);
      r.bond_radius_m.value = s.joint;
      return;
    }
    // Least squares over all loads: GSL Brent minimiser of the sum of squared relative peak errors in
    // log R, bracketed by walking downhill from the configured radius (steps of 0.5 in ln R growing
    // by 1.6, as Numerical Recipes' mnbrak) inside [rmin, rmax].
    std::vector<std::pair<double, std::vector<std::vector<double>>>> seen;
    auto residuals = [&](double lx) {
      for (const auto& [x, pk] : seen)
        if (x == lx) return pk;
      seen.emplace_back(lx, peaks(apply(std::exp(lx)), loads));
      return seen.back().second;
    };
    auto sse_of = [&](const std::vector<std::vector<double>>& pk) {
      double s = 0.0;
      for (std::size_t l = 0; l < nl; ++l) {
        double mp = 0.0;
        for (std::size_t p = 0; p < np; ++p) mp += pk[p][l] / double(np);
        s += std::pow(mp / m.peak_shear_force_N[l] - 1.0, 2);
      }
      return s;
    };
    auto F = [&](double lx) { return sse_of(residuals(lx)); };
    const double a = std::log(rmin), b = std::log(rmax);
    const Bracket br = bracket_minimum(
        F, std::clamp(std::log(cur.bond.radius_is_factor ? cur.bond.radius * cur.radius_min : cur.bond.radius), a, b),
        0.5, a, b, 1e-2);
    if (!br.found)
      throw CalibrationError("step 5: the squared peak error is smallest at the end of the bond-radius bracket (R_B = " +
                             num(std::exp(br.m)) + " m of " + num(rmin) + " ... " + num(rmax) +
                             " m); widen the bracket or check the data");
    const double lx = brent_min(F, br.a, br.m, br.b, br.fm, o.tolerance, o.max_iterations);
    // Per packing: one Gauss-Newton step from the joint minimum with the joint sensitivities.
    const auto at = residuals(lx);
    const double h = lx + 0.1 <= b ? 0.1 : -0.1;  // the sensitivity probe stays inside the bracket
    const auto up = residuals(lx + h);
    std::vector<double> per;
    for (std::size_t p = 0; p < np; ++p) {
      double num_ = 0.0, den = 0.0;
      for (std::size_t l = 0; l < nl; ++l) {
        double J = 0.0;
        for (std::size_t q = 0; q < np; ++q) J += (up[q][l] - at[q][l]) / (h * double(np) * m.peak_shear_force_N[l]);
        const double res = at[p][l] / m.peak_shear_force_N[l] - 1.0;
        num_ += J * res;
        den += J * J;
      }
      per.push_back(std::exp(lx - (den > 0.0 ? num_ / den : 0.0)));
    }
    cur.bond.radius = std::exp(lx);
    r.bond_radius_response.clear();
    for (const auto& [x, pk] : seen) r.bond_radius_response.push_back({std::exp(x), pk});
    std::sort(r.bond_radius_response.begin(), r.bond_radius_response.end(),
              [](const ResponsePoint& u, const ResponsePoint& v) { return u.bond_radius_m < v.bond_radius_m; });
    r.bond_radius_m = estimate_over_packings(per);
    r.bond_radius_m.value = cur.bond.radius;
    r.log.push_back("step 5: bond radius [m] by least squares over all loads: " + num(cur.bond.radius) + " after " +
                    std::to_string(seen.size()) + " probes (sum of squared relative errors " + num(sse_of(at)) + ")");
  };

  step4();
  const bool curves = !m.curves.empty();
  if (!curves) {
    r.shear_modulus_Pa = estimate_over_packings({shear_modulus(cur)});
    r.log.push_back("step 1: peaks only, no curves: the shear modulus stays at the configured " +
                    num(shear_modulus(cur)) + " Pa");
  }
  if (curves) steps_1_and_5();
  else step5();
  if (o.fit_friction) {
    // Step 6: the ball-ball friction from the envelope's slope (then the bond radius again).
    auto apply = [&](double mu) {
      ShearBoxConfig c = cur;
      c.friction_particle = mu;
      return c;
    };
    auto mismatch = [&](const ShearBoxConfig& c) {
      const auto pk = peaks(c, loads);
      std::vector<double> v;
      for (const auto& p : pk) v.push_back(analysis::fit_mohr_coulomb(loads, p, o.area_m2).slope / mc.slope - 1.0);
      return v;
    };
    const Search s = search_root("step 6: ball-ball friction from the envelope slope " + num(mc.slope), 0.1, 1.5, apply,
                                 mismatch);
    cur.friction_particle = s.joint;
    r.friction_fitted = true;
    step4();
    if (curves) steps_1_and_5();
    else step5();
  }
  r.friction_particle = cur.friction_particle;
  r.simulated_peak_per_packing_N = peaks(cur, loads);
  r.simulated_peak_N.assign(nl, 0.0);
  for (std::size_t l = 0; l < nl; ++l)
    for (std::size_t p = 0; p < np; ++p) r.simulated_peak_N[l] += r.simulated_peak_per_packing_N[p][l] / double(np);
  r.calibrated = cur;
  return r;
}

}  // namespace dem::calibration
