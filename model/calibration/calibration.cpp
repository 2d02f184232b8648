#include "calibration/calibration.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <numeric>
#include <sstream>
#include <thread>

#include "analysis/mohr_coulomb.hpp"

namespace dem::calibration {

namespace {
std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}
double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

// Runs job(k) for k in [0, n) on up to `threads` threads, one OpenMP thread each; rethrows the first error.
void pool(int threads, std::size_t n, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  std::vector<std::thread> th;
  for (int w = 0; w < std::max(1, std::min<int>(threads, static_cast<int>(n))); ++w)
    th.emplace_back([&] {
      omp_set_num_threads(1);
      for (std::size_t k = next++; k < n && !failed; k = next++) {
        try {
          job(k);
        } catch (...) {
          if (!failed.exchange(true)) error = std::current_exception();
        }
      }
    });
  for (auto& t : th) t.join();
  if (error) std::rethrow_exception(error);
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

void set_shear_modulus(ShearBoxConfig& c, double G) {
  c.soil.young_modulus = 2.0 * G * (1.0 + c.soil.poisson_ratio);
}
double shear_modulus(const ShearBoxConfig& c) { return c.soil.shear_modulus(); }
}  // namespace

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
  e.value = mean(v);
  if (v.size() < 2) {
    e.lo = e.hi = e.value;
    return e;
  }
  double ss = 0.0;
  for (double x : v) ss += (x - e.value) * (x - e.value);
  const double sd = std::sqrt(ss / double(v.size() - 1));
  const double half = gsl_cdf_tdist_Pinv(0.975, double(v.size() - 1)) * sd * std::sqrt(1.0 + 1.0 / double(v.size()));
  e.lo = e.value - half;
  e.hi = e.value + half;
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
  o << c.seed << '|' << c.soil.young_modulus << '|' << c.soil.poisson_ratio << '|' << c.contact_radius_factor << '|'
    << c.friction_particle << '|' << c.friction_wall;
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
  // Settle the packings not seen before, in parallel, then shear every (packing, load) in parallel.
  std::vector<std::size_t> missing;
  for (std::size_t p = 0; p < packings.size(); ++p) {
    bool have = false;
    for (const auto& [k, s] : cache_) have = have || k == settle_key(packings[p]);
    for (std::size_t q : missing) have = have || settle_key(packings[q]) == settle_key(packings[p]);
    if (!have) missing.push_back(p);
  }
  std::vector<Sample> fresh(missing.size());
  pool(threads_, missing.size(), [&](std::size_t k) {
    ShearBoxConfig u = packings[missing[k]];
    u.bonds_enabled = false;
    fresh[k] = prepare_sample(u, stop_);
  });
  for (std::size_t k = 0; k < missing.size(); ++k) cache_.emplace_back(settle_key(packings[missing[k]]), std::move(fresh[k]));
  std::vector<Sample> samples;
  for (const auto& c : packings) samples.push_back(sample(c));
  std::vector<std::vector<Curve>> out(packings.size(), std::vector<Curve>(loads.size()));
  pool(threads_, packings.size() * loads.size(), [&](std::size_t job) {
    const std::size_t p = job / loads.size(), l = job % loads.size();
    ShearTestState st = start_shear_test(samples[p], packings[p], loads[l]);
    ShearHooks hooks;
    hooks.stop = stop_;
    continue_shear_test(st, packings[p], hooks);
    const ShearResult& r = st.result;
    Curve& c = out[p][l];
    for (const auto& q : r.records) {
      c.displacement_m.push_back(q.shear_displacement_m);
      c.shear_force_N.push_back(q.shear_force_N);
    }
  });
  tests_ += packings.size() * loads.size();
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
  Result r;
  ShearBoxConfig cur = base;
  const auto& loads = m.normal_loads_N;
  const std::size_t nl = loads.size(), np = o.seeds.size();
  auto packings = [&](const ShearBoxConfig& c) {
    std::vector<ShearBoxConfig> v;
    for (unsigned s : o.seeds) {
      ShearBoxConfig p = c;
      p.seed = s;
      v.push_back(p);
    }
    return v;
  };
  auto peaks = [&](const ShearBoxConfig& c, const std::vector<double>& at) {
    const auto curves = sim.shear(packings(c), at);
    std::vector<std::vector<double>> pk(np, std::vector<double>(at.size()));
    for (std::size_t p = 0; p < np; ++p)
      for (std::size_t l = 0; l < at.size(); ++l) pk[p][l] = curve_peak(curves[p][l], o.peak_window);
    return pk;
  };

  // Step 2: bond strengths from the measured cohesion.
  const auto mc = analysis::fit_mohr_coulomb(loads, m.peak_shear_force_N, o.area_m2);
  if (!(mc.cohesion_Pa > 0.0))
    throw CalibrationError("step 2: the measured peaks give a cohesion of " + num(mc.cohesion_Pa) +
                           " Pa; bonds need a positive cohesion");
  cur.bond.shear_strength = mc.cohesion_Pa;
  cur.bond.normal_strength = 2.0 * mc.cohesion_Pa;
  r.bond_shear_strength_Pa = cur.bond.shear_strength;
  r.bond_normal_strength_Pa = cur.bond.normal_strength;
  r.log.push_back("step 2: measured cohesion " + num(mc.cohesion_Pa) + " Pa (OLS of the peaks on " + num(o.area_m2) +
                  " m^2, friction angle " + num(mc.friction_angle_deg) + " deg): tau_c = " + num(cur.bond.shear_strength) +
                  " Pa, sigma_c = " + num(cur.bond.normal_strength) + " Pa");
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

  // Step 1: the shear modulus from the initial gradient at the lowest load.
  auto step1 = [&] {
    const MeasuredCurve& low = m.curves.front();
    const double g_meas = initial_gradient(low.displacement_m, low.shear_force_N, o.gradient_range_m);
    if (!(g_meas > 0.0))
      throw CalibrationError("step 1: the measured initial gradient at " + num(low.normal_load_N) + " N is " +
                             num(g_meas) + " N/m; it must be positive");
    auto apply = [&](double G) {
      ShearBoxConfig c = cur;
      set_shear_modulus(c, G);
      c.shear_distance = 1.05 * o.gradient_range_m;
      return c;
    };
    auto mismatch = [&](const ShearBoxConfig& c) {
      const auto curves = sim.shear(packings(c), {low.normal_load_N});
      std::vector<double> v;
      for (const auto& pc : curves)
        v.push_back(std::log(std::max(1e-12, initial_gradient(pc[0].displacement_m, pc[0].shear_force_N,
                                                              o.gradient_range_m)) / g_meas));
      return v;
    };
    const Search s = search_root("step 1: shear modulus [Pa] from the gradient " + num(g_meas) + " N/m at " +
                                     num(low.normal_load_N) + " N",
                                 o.shear_modulus_min, o.shear_modulus_max, apply, mismatch);
    set_shear_modulus(cur, s.joint);
    r.shear_modulus_Pa = estimate_over_packings(s.per_packing);
    r.shear_modulus_Pa.value = s.joint;
    r.shear_modulus_fitted = true;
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
      std::size_t at = 0;
      if (o.fit_load_N > 0.0) {
        at = nl;
        for (std::size_t l = 0; l < nl; ++l)
          if (loads[l] == o.fit_load_N) at = l;
        if (at == nl) throw CalibrationError("step 5: the fit load " + num(o.fit_load_N) + " N is not a measured load");
      }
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
    // log R, bracketed on a 9-point grid.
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
    std::vector<double> grid, fg;
    const int points = 9;
    for (int k = 0; k < points; ++k) {
      grid.push_back(a + (b - a) * k / double(points - 1));
      fg.push_back(F(grid.back()));
    }
    const auto best = static_cast<std::size_t>(std::min_element(fg.begin(), fg.end()) - fg.begin());
    if (best == 0 || best + 1 == grid.size())
      throw CalibrationError("step 5: the squared peak error is smallest at the end of the bond-radius bracket (R_B = " +
                             num(std::exp(grid[best])) + " m of " + num(rmin) + " ... " + num(rmax) +
                             " m); widen the bracket or check the data");
    const double lx = brent_min(F, grid[best - 1], grid[best], grid[best + 1], fg[best], o.tolerance, o.max_iterations);
    // Per packing: one Gauss-Newton step from the joint minimum with the joint sensitivities.
    const auto at = residuals(lx);
    double h = 0.1;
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
  for (int round = 0; round < (curves ? std::max(1, o.rounds) : 1); ++round) {
    if (curves) step1();
    step5();
  }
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
    step5();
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
