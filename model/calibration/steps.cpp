#include "calibration/steps.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <string>
#include <utility>

#include <Eigen/Dense>

#include "core/text.hpp"
#include "materials/materials.hpp"
#include "numerics/solvers.hpp"

namespace dem::calibration {

namespace {
double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }
double bond_radius_m(const ShearBoxConfig& c) { return c.bond.radius_is_factor ? c.bond.radius * c.radius_min : c.bond.radius; }

// A parameter search in log space: probes of all packings at once; the per-packing values come from
// each packing's own mismatch at the joint solution divided by the measured sensitivity.
struct Search {
  double joint;
  std::vector<double> per_packing;
};
Search search_root(Calibration& k, const std::string& what, double lo, double hi,
                   const std::function<ShearBoxConfig(double)>& apply,
                   const std::function<std::vector<double>(const ShearBoxConfig&)>& mismatch) {
  std::vector<std::pair<double, double>> seen;  // (log x, joint mismatch)
  auto f = [&](double lx) {
    const auto mm = mismatch(apply(std::exp(lx)));
    seen.emplace_back(lx, mean(mm));
    return seen.back().second;
  };
  const double a = std::log(lo), b = std::log(hi);
  const double fa = f(a), fb = f(b);
  const auto found = numerics::brent_root(f, a, b, fa, fb, k.options.tolerance, k.options.max_iterations);
  if (!found)
    throw CalibrationError(what + ": no root in the bracket [" + short_number(lo) + ", " + short_number(hi) + "] (the relative mismatch is " +
                           short_number(fa) + " and " + short_number(fb) + " at its ends); widen the bracket or check the data");
  const double root = *found;
  const auto at = mismatch(apply(std::exp(root)));
  // Sensitivity d(mismatch)/d(log x) from the two probes nearest the root on either side.
  std::sort(seen.begin(), seen.end());
  double slope = (fb - fa) / (b - a);
  for (std::size_t j = 0; j + 1 < seen.size(); ++j)
    if (seen[j].first <= root && seen[j + 1].first >= root && seen[j + 1].first > seen[j].first)
      slope = (seen[j + 1].second - seen[j].second) / (seen[j + 1].first - seen[j].first);
  Search out{std::exp(root), {}};
  for (double v : at) out.per_packing.push_back(std::exp(root - v / slope));
  k.result.log.push_back(what + ": " + short_number(out.joint) + " after " + std::to_string(seen.size() + 1) + " probes");
  return out;
}
// Step 5's probes pooled in a smooth model. Each probe is another realisation of the shear, so the sum of
// squared peak errors is noisy between nearby radii and Brent's minimum of it is only as good as that
// noise. Around Brent's minimum x0 = ln R_B, each load's peak is fitted by a quadratic in
// u = (R_B / R_0)^2 - 1, R_0 = e^x0 (a bond's strength scales with its area pi R_B^2, Potyondy & Cundall
// 2004, so a peak linear in u is the leading term), by least squares with tricube weights
// (1 - |t/h|^3)^3, t = x - x0, over the probes within h of x0, at least the four nearest (locally weighted
// regression, Cleveland 1979); the smooth sum of squared relative errors is minimised over the pooled
// probes' range.
struct Pooled {
  double lx = 0.0;      // the smooth minimum, ln R_B
  bool inside = false;  // false: at an end of the pooled probes' range (the smooth model cannot tell)
  int probes = 0;
};
Pooled pooled_minimum(const std::vector<double>& lx, const std::vector<std::vector<double>>& peak,  // [probe][load]
                      const std::vector<double>& measured, double x0, double h) {
  std::vector<std::size_t> order(lx.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::abs(lx[a] - x0) < std::abs(lx[b] - x0); });
  std::size_t n = 0;
  while (n < order.size() && (n < 4 || std::abs(lx[order[n]] - x0) <= h)) ++n;
  Pooled out;
  out.probes = static_cast<int>(n);
  if (n < 4) return out;
  const double reach = std::max(h, 1.0001 * std::abs(lx[order[n - 1]] - x0));
  Eigen::MatrixXd A(n, 3);
  Eigen::MatrixXd B(n, measured.size());
  double tmin = 0.0, tmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = order[i];
    const double t = lx[j] - x0, u = std::abs(t) / reach;
    const double w = std::sqrt(std::pow(1.0 - u * u * u, 3));  // rows scaled by sqrt(weight)
    const double v = std::expm1(2.0 * t);  // u
    A.row(i) << w, w * v, w * v * v;
    for (std::size_t l = 0; l < measured.size(); ++l) B(i, l) = w * peak[j][l] / measured[l];
    tmin = std::min(tmin, t);
    tmax = std::max(tmax, t);
  }
  const Eigen::MatrixXd coef = A.colPivHouseholderQr().solve(B);  // [a, b, c] per load (peak over measured)
  auto sse = [&](double t) {
    const double v = std::expm1(2.0 * t);
    double s = 0.0;
    for (Eigen::Index l = 0; l < coef.cols(); ++l) s += std::pow(coef(0, l) + v * (coef(1, l) + v * coef(2, l)) - 1.0, 2);
    return s;
  };
  const int steps = 4000;
  int best = 0;
  double fbest = sse(tmin);
  for (int i = 1; i <= steps; ++i)
    if (const double f = sse(tmin + (tmax - tmin) * i / steps); f < fbest) fbest = f, best = i;
  out.inside = best > 0 && best < steps;
  const double dt = (tmax - tmin) / steps, tb = tmin + dt * best;
  out.lx = x0 + (out.inside ? numerics::brent_min(sse, tb - dt, tb, tb + dt, fbest, 1e-10, 100) : tb);
  return out;
}
// The stiffest G a probe may take: protocol.dt and protocol.test_dt must stay <= 0.2 x the Rayleigh time
// of the smallest sphere (validate in experiments/shear_box.hpp), and that time falls as G rises. On
// spheres finer than the paper's the default step caps the bracket below Options::shear_modulus_max.
double stiffest_probe(const ShearBoxConfig& c, const Options& o) {
  const double step = std::max(c.dt, c.test_dt);
  return std::min(o.shear_modulus_max, (1.0 - 1e-9) * shear_modulus_for_rayleigh_time(c.soil, c.radius_min, step / 0.2));
}
std::string capped_by_step(const ShearBoxConfig& c, double G_max) {
  return "G searched up to " + short_number(G_max) + " Pa, the stiffest whose Rayleigh time allows protocol.dt = " +
         short_number(std::max(c.dt, c.test_dt)) + " s (0.2 x); a smaller protocol.dt searches higher";
}
}  // namespace

std::vector<ShearBoxConfig> Calibration::packings(const ShearBoxConfig& c) const { return with_packings(c, options.seeds); }

std::vector<std::vector<double>> Calibration::peaks(const ShearBoxConfig& c, const std::vector<double>& at) {
  const auto curves = sim.shear(packings(c), at);
  std::vector<std::vector<double>> pk(options.seeds.size(), std::vector<double>(at.size()));
  for (std::size_t p = 0; p < pk.size(); ++p)
    for (std::size_t l = 0; l < at.size(); ++l) pk[p][l] = curve_peak(curves[p][l], options.peak_window);
  return pk;
}

std::vector<std::size_t> Calibration::fit_loads() const {
  const auto& loads = measured.normal_loads_N;
  const std::size_t nl = loads.size();
  std::vector<std::size_t> at;
  if (options.fit == "least_squares") {
    for (std::size_t l = 0; l < nl; ++l) at.push_back(l);
    return at;
  }
  std::size_t j = 0;
  if (options.fit_load_N > 0.0) {
    j = nl;
    for (std::size_t l = 0; l < nl; ++l)
      if (loads[l] == options.fit_load_N) j = l;
    if (j == nl) throw CalibrationError("step 5: the fit load " + short_number(options.fit_load_N) + " N is not a measured load");
  }
  return {j};
}

Calibration begin_calibration(const Measured& m, const ShearBoxConfig& base, const Options& o, Simulator& sim) {
  if (m.normal_loads_N.size() < 2) throw CalibrationError("a calibration needs at least 2 normal loads");
  if (!(o.area_m2 > 0.0)) throw CalibrationError("the shear area must be > 0 m^2");
  if (o.seeds.empty()) throw CalibrationError("the calibration needs at least one packing seed");
  if (o.fit != "least_squares" && o.fit != "one_load")
    throw CalibrationError("step 5 fit \"" + o.fit + "\" is not allowed: least_squares or one_load");
  if (o.bond_strength != "cohesion" && o.bond_strength != "configured")
    throw CalibrationError("step 2 bond_strength \"" + o.bond_strength + "\" is not allowed: cohesion or configured");
  if (!m.curves.empty() && m.curves.size() != m.normal_loads_N.size())
    throw CalibrationError("the measured data have " + std::to_string(m.curves.size()) + " curves for " +
                           std::to_string(m.normal_loads_N.size()) + " loads; give one per load or none");
  Calibration k{m, o, sim, base, {}};
  // Every probe settles its packings at the base G (see ShearBoxConfig::settle_shear_modulus).
  if (!(k.current.settle_shear_modulus > 0.0)) k.current.settle_shear_modulus = base.soil.shear_modulus();
  return k;
}

analysis::MohrCoulomb step2_bond_strengths(Calibration& k) {
  ShearBoxConfig& cur = k.current;
  const auto mc = analysis::fit_mohr_coulomb(k.measured.normal_loads_N, k.measured.peak_shear_force_N, k.options.area_m2);
  if (k.options.bond_strength == "cohesion") {
    if (!(mc.cohesion_Pa > 0.0))
      throw CalibrationError("step 2: the measured peaks give a cohesion of " + short_number(mc.cohesion_Pa) +
                             " Pa; bonds need a positive cohesion");
    cur.bond.shear_strength = mc.cohesion_Pa;
    cur.bond.normal_strength = 2.0 * mc.cohesion_Pa;
    k.result.log.push_back("step 2: measured cohesion " + short_number(mc.cohesion_Pa) + " Pa (OLS of the peaks on " +
                           short_number(k.options.area_m2) + " m^2, friction angle " + short_number(mc.friction_angle_deg) +
                           " deg): tau_c = " + short_number(cur.bond.shear_strength) + " Pa, sigma_c = " +
                           short_number(cur.bond.normal_strength) + " Pa");
  } else {
    k.result.log.push_back("step 2: bond strengths as configured: tau_c = " + short_number(cur.bond.shear_strength) +
                           " Pa, sigma_c = " + short_number(cur.bond.normal_strength) + " Pa (measured cohesion " +
                           short_number(mc.cohesion_Pa) + " Pa not used)");
  }
  k.result.bond_shear_strength_Pa = cur.bond.shear_strength;
  k.result.bond_normal_strength_Pa = cur.bond.normal_strength;
  k.result.steps_run.push_back(2);
  return mc;
}

void step3_contact_radius(Calibration& k) {
  k.result.contact_radius_factor = k.current.contact_radius_factor;
  k.result.log.push_back("step 3: contact radius = " + short_number(k.current.contact_radius_factor) + " x the radius (as configured)");
  k.result.steps_run.push_back(3);
}

void step4_bond_stiffness(Calibration& k) {
  Result& r = k.result;
  ShearBoxConfig& cur = k.current;
  std::vector<double> du;
  for (const auto& p : k.packings(cur)) du.push_back(bond_stretch_allowance(k.sim.sample(p).system));
  r.stretch_allowance_m = mean(du);
  r.bond_stiffness_Pa_m = cur.bond.shear_strength / r.stretch_allowance_m;
  cur.bond.normal_stiffness = cur.bond.shear_stiffness = r.bond_stiffness_Pa_m;
  r.log.push_back("step 4: du = mean of Rc_i + Rc_j - |xi - xj| over the bonds at formation = " +
                  short_number(r.stretch_allowance_m) + " m; S_n = S_t = tau_c / du = " + short_number(r.bond_stiffness_Pa_m) + " Pa/m");
  r.steps_run.push_back(4);
}

// The residuals [ln(gradient_sim / gradient_meas) at the lowest load, peak_sim / peak_meas - 1 at the
// fit loads, ln of the gradients' ratio at the other fit loads] (one load for "one_load", all for
// "least_squares"); the Jacobian by forward differences of h = 0.1 in ln.
void steps1_and_5_jointly(Calibration& k) {
  const Measured& m = k.measured;
  const Options& o = k.options;
  Result& r = k.result;
  ShearBoxConfig& cur = k.current;
  const auto& loads = m.normal_loads_N;
  const std::size_t np = o.seeds.size();
  if (m.curves.empty()) throw CalibrationError("steps 1 and 5 together need the measured curves");
  const MeasuredCurve& low = m.curves.front();
  const double g_meas = initial_gradient(low.displacement_m, low.shear_force_N, o.gradient_range_m);
  if (!(g_meas > 0.0))
    throw CalibrationError("step 1: the measured initial gradient at " + short_number(low.normal_load_N) + " N is " + short_number(g_meas) +
                           " N/m; it must be positive");
  const std::vector<std::size_t> at = k.fit_loads();
  std::vector<double> run_loads{loads.front()};
  for (std::size_t l : at)
    if (l != 0) run_loads.push_back(loads[l]);
  const double G_max = stiffest_probe(cur, o);
  if (G_max < o.shear_modulus_max) r.log.push_back("steps 1 and 5 together: " + capped_by_step(cur, G_max));
  const double lo[2] = {std::log(o.shear_modulus_min), std::log(o.bond_radius_min_factor * cur.radius_min)};
  const double hi[2] = {std::log(G_max), std::log(o.bond_radius_max_factor * cur.radius_min)};
  int evaluations = 0;
  auto residuals = [&](const double x[2]) {
    ShearBoxConfig c = cur;
    set_shear_modulus(c, std::exp(x[0]));
    c.bond.radius = std::exp(x[1]);
    c.bond.radius_is_factor = false;
    const auto curves = k.sim.shear(k.packings(c), run_loads);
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
      for (std::size_t j = 0; j < v.size(); ++j) v[j] += rp[j] / double(np);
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
      for (int j = 0; j < 2; ++j) cx[j] += evals[e].x[j] / double(m_);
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
    for (std::size_t j = 0; j < nr; ++j) {
      double mr = 0, s0 = 0, s1 = 0;
      auto val = [&](std::size_t e) { return p < np ? evals[e].res[p][j] : mean_of(evals[e].res)[j]; };
      for (std::size_t e = first; e < evals.size(); ++e) mr += val(e) / double(m_);
      for (std::size_t e = first; e < evals.size(); ++e) {
        const double d0 = evals[e].x[0] - cx[0], d1 = evals[e].x[1] - cx[1], y = val(e) - mr;
        s0 += d0 * y;
        s1 += d1 * y;
      }
      j0[j] = (syy * s0 - sxy * s1) / det;
      j1[j] = (sxx * s1 - sxy * s0) / det;
      c[j] = mr;
    }
    // Normal equations of |c + J d| in d = x - cx.
    double A = 0, B = 0, D = 0, g0 = 0, g1 = 0;
    for (std::size_t j = 0; j < nr; ++j) {
      A += j0[j] * j0[j];
      B += j0[j] * j1[j];
      D += j1[j] * j1[j];
      g0 += j0[j] * c[j];
      g1 += j1[j] * c[j];
    }
    const double dd = A * D - B * B;
    if (!(dd > 1e-9 * A * D)) return false;
    out[0] = cx[0] - (D * g0 - B * g1) / dd;
    out[1] = cx[1] - (A * g1 - B * g0) / dd;
    return true;
  };
  double x[2] = {std::log(cur.soil.shear_modulus()), std::log(bond_radius_m(cur))};
  for (int j = 0; j < 2; ++j) x[j] = std::clamp(x[j], lo[j], hi[j]);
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
    for (int j = 0; j < 2; ++j) x[j] = std::clamp(x[j] + shrink * step[j], lo[j], hi[j]);
    r.log.push_back("steps 1+5, iteration " + std::to_string(it + 1) + ": gradient residual " + short_number(r0[0]) +
                    ", peak residual " + short_number(r0[1]) + " -> G " + short_number(std::exp(x[0])) + " Pa, R_B " + short_number(std::exp(x[1])) +
                    " m");
  }
  double pooled[2];
  const bool converged = affine_solution(pooled_from, np, pooled);
  if (converged)
    for (int j = 0; j < 2; ++j) x[j] = std::clamp(pooled[j], lo[j], hi[j]);
  const Eval& fin = evaluate(x[0], x[1]);
  const auto rf = mean_of(fin.res);
  double worst = 0.0;
  for (double v : rf) worst = std::max(worst, std::abs(v));
  for (int j = 0; j < 2; ++j)
    if ((x[j] <= lo[j] || x[j] >= hi[j]) && worst > 0.05)
      throw CalibrationError(std::string("steps 1 and 5: the solution runs into the end of the ") +
                             (j == 0 ? "shear-modulus" : "bond-radius") + " bracket (" + short_number(std::exp(lo[j])) + " ... " +
                             short_number(std::exp(hi[j])) + "); largest residual " + short_number(worst) + "; widen it or check the data");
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
  r.steps_run.push_back(1);
  r.steps_run.push_back(5);
  r.log.push_back("step 1: shear modulus [Pa] from the gradient " + short_number(g_meas) + " N/m at " + short_number(low.normal_load_N) +
                  " N: " + short_number(std::exp(x[0])) + "; step 5: bond radius [m] " + short_number(std::exp(x[1])) + " (" +
                  (o.fit == "one_load" ? "the peak at one load" : "least squares over all loads") + "), jointly after " +
                  std::to_string(evaluations) + " probes (the last " + std::to_string(evals.size() - 1 - pooled_from) +
                  " pooled in an affine fit; largest residual there " + short_number(worst) + ")" +
                  (converged ? "" : " (the pooled fit was singular: the last iterate is kept)"));
}

void step1_shear_modulus(Calibration& k) {
  const Measured& m = k.measured;
  const Options& o = k.options;
  if (m.curves.empty()) throw CalibrationError("step 1 needs the measured curves");
  const MeasuredCurve& low = m.curves.front();
  const double g_meas = initial_gradient(low.displacement_m, low.shear_force_N, o.gradient_range_m);
  if (!(g_meas > 0.0))
    throw CalibrationError("step 1: the measured initial gradient at " + short_number(low.normal_load_N) + " N is " +
                           short_number(g_meas) + " N/m; it must be positive");
  auto apply = [&](double G) {
    ShearBoxConfig c = k.current;
    set_shear_modulus(c, G);
    return c;
  };
  auto mismatch = [&](const ShearBoxConfig& c) {
    std::vector<double> v;
    for (const auto& per : k.sim.shear(k.packings(c), {low.normal_load_N})) {
      const double g = initial_gradient(per[0].displacement_m, per[0].shear_force_N, o.gradient_range_m);
      v.push_back(std::log(std::max(1e-12, g) / g_meas));
    }
    return v;
  };
  // The bracket: from the current G by factors of 2 towards the measured gradient until the mismatch
  // changes sign (the gradient over a fixed range saturates at high G, where the curve reaches its peak
  // within the range, so the ends of the whole allowed range need not bracket the root).
  auto mean_mismatch = [&](double G) {
    const auto v = mismatch(apply(G));
    double sum = 0.0;
    for (double x : v) sum += x;
    return sum / double(v.size());
  };
  const double G_max = stiffest_probe(k.current, o);
  double a = std::clamp(k.current.soil.shear_modulus(), o.shear_modulus_min, G_max);
  const double fa = mean_mismatch(a);
  const double factor = fa < 0.0 ? 2.0 : 0.5;
  double b = a, fb = fa;
  for (int walk = 0; walk < 12; ++walk) {
    b = std::clamp(a * factor, o.shear_modulus_min, G_max);
    if (b == a) break;
    fb = mean_mismatch(b);
    if ((fb < 0.0) != (fa < 0.0)) break;
    a = b;
  }
  if (std::max(a, b) == G_max && G_max < o.shear_modulus_max) {
    if ((fb < 0.0) == (fa < 0.0))
      throw CalibrationError("step 1: the measured gradient " + short_number(g_meas) + " N/m needs a stiffer soil than " +
                             capped_by_step(k.current, G_max));
    k.result.log.push_back("step 1: " + capped_by_step(k.current, G_max));
  }
  const Search s = search_root(k, "step 1: shear modulus [Pa] from the gradient " + short_number(g_meas) + " N/m at " +
                                      short_number(low.normal_load_N) + " N",
                               std::min(a, b), std::max(a, b), apply, mismatch);
  set_shear_modulus(k.current, s.joint);
  k.result.shear_modulus_Pa = estimate_over_packings(s.per_packing);
  k.result.shear_modulus_Pa.value = s.joint;
  k.result.shear_modulus_fitted = true;
  k.result.steps_run.push_back(1);
}

void step5_bond_radius(Calibration& k) {
  const Measured& m = k.measured;
  const Options& o = k.options;
  Result& r = k.result;
  ShearBoxConfig& cur = k.current;
  const auto& loads = m.normal_loads_N;
  const std::size_t nl = loads.size(), np = o.seeds.size();
  const double rmin = o.bond_radius_min_factor * cur.radius_min, rmax = o.bond_radius_max_factor * cur.radius_min;
  auto apply = [&](double R) {
    ShearBoxConfig c = cur;
    c.bond.radius = R;
    c.bond.radius_is_factor = false;
    return c;
  };
  if (o.fit == "one_load") {
    const std::size_t at = k.fit_loads().front();
    auto mismatch = [&](const ShearBoxConfig& c) {
      const auto pk = k.peaks(c, {loads[at]});
      std::vector<double> v;
      for (const auto& p : pk) v.push_back(p[0] / m.peak_shear_force_N[at] - 1.0);
      return v;
    };
    const Search s =
        search_root(k, "step 5: bond radius [m] matching the peak at " + short_number(loads[at]) + " N", rmin, rmax, apply, mismatch);
    cur.bond.radius = s.joint;
    cur.bond.radius_is_factor = false;
    r.bond_radius_m = estimate_over_packings(s.per_packing);
    r.bond_radius_m.value = s.joint;
    r.steps_run.push_back(5);
    return;
  }
  // Least squares over all loads: GSL Brent minimiser of the sum of squared relative peak errors in
  // log R, bracketed by walking downhill from the configured radius (steps of 0.5 in ln R growing by
  // 1.6) inside [rmin, rmax].
  std::vector<std::pair<double, std::vector<std::vector<double>>>> seen;
  auto residuals = [&](double lx) {
    for (const auto& [x, pk] : seen)
      if (x == lx) return pk;
    seen.emplace_back(lx, k.peaks(apply(std::exp(lx)), loads));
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
  const numerics::Bracket br = numerics::bracket_minimum(F, std::clamp(std::log(bond_radius_m(cur)), a, b), 0.5, a, b, 1e-2);
  if (!br.found)
    throw CalibrationError("step 5: the squared peak error is smallest at the end of the bond-radius bracket (R_B = " +
                           short_number(std::exp(br.m)) + " m of " + short_number(rmin) + " ... " + short_number(rmax) +
                           " m); widen the bracket or check the data");
  const double brent = numerics::brent_min(F, br.a, br.m, br.b, br.fm, o.tolerance, o.max_iterations);
  // Probes on both sides of the minimum for the pooled fit: 0.1 in ln R_B each way, inside the bracket.
  for (const double d : {0.1, -0.1})
    if (brent + d >= a && brent + d <= b) residuals(brent + d);
  std::vector<double> xs;
  std::vector<std::vector<double>> mean_peak;  // [probe][load], the packings' mean
  for (const auto& [x, pk] : seen) {
    xs.push_back(x);
    std::vector<double> mp(nl, 0.0);
    for (std::size_t p = 0; p < np; ++p)
      for (std::size_t l = 0; l < nl; ++l) mp[l] += pk[p][l] / double(np);
    mean_peak.push_back(mp);
  }
  const double window = 0.3;  // h of the pooled fit, in ln R_B
  const Pooled pooled = pooled_minimum(xs, mean_peak, m.peak_shear_force_N, brent, window);
  const double lx = pooled.inside ? pooled.lx : brent;
  // Per packing: the same pooled fit of that packing's own peaks.
  std::vector<double> per;
  for (std::size_t p = 0; p < np; ++p) {
    std::vector<std::vector<double>> own;
    for (const auto& [x, pk] : seen) own.push_back(pk[p]);
    const Pooled q = pooled_minimum(xs, own, m.peak_shear_force_N, lx, window);
    per.push_back(std::exp(q.inside ? q.lx : lx));
  }
  r.bond_radius_brent_m = std::exp(brent);
  cur.bond.radius = std::exp(lx);
  cur.bond.radius_is_factor = false;
  r.bond_radius_response.clear();
  for (const auto& [x, pk] : seen) r.bond_radius_response.push_back({std::exp(x), pk});
  std::sort(r.bond_radius_response.begin(), r.bond_radius_response.end(),
            [](const ResponsePoint& u, const ResponsePoint& v) { return u.bond_radius_m < v.bond_radius_m; });
  r.bond_radius_m = estimate_over_packings(per);
  r.bond_radius_m.value = cur.bond.radius;
  r.log.push_back("step 5: bond radius [m] by least squares over all loads: " + short_number(cur.bond.radius) + " after " +
                  std::to_string(seen.size()) + " probes: Brent's minimum of the probes' sum of squared relative errors " +
                  short_number(std::exp(brent)) + " (sum " + short_number(F(brent)) + "), " +
                  (pooled.inside ? "the minimum of a smooth fit pooled over the " + std::to_string(pooled.probes) + " probes within " +
                                       short_number(window) + " of it in ln R_B"
                                 : "kept: the smooth fit pooled over " + std::to_string(pooled.probes) +
                                       " probes has its minimum at an end of their range"));
  r.steps_run.push_back(5);
}

// Step 6's root in ln mu (0.1 ... 1.5) of a per-packing mismatch, whichever quantity it matches.
void fit_friction(Calibration& k, const std::string& what, const std::function<std::vector<double>(const ShearBoxConfig&)>& mismatch) {
  auto apply = [&](double mu) {
    ShearBoxConfig c = k.current;
    c.friction_particle = mu;
    return c;
  };
  const Search s = search_root(k, what, 0.1, 1.5, apply, mismatch);
  k.current.friction_particle = s.joint;
  k.result.friction_fitted = true;
  k.result.steps_run.push_back(6);
}

void step6_friction(Calibration& k, const analysis::MohrCoulomb& measured) {
  const auto& loads = k.measured.normal_loads_N;
  fit_friction(k, "step 6: ball-ball friction from the envelope slope " + short_number(measured.slope), [&](const ShearBoxConfig& c) {
    std::vector<double> v;
    for (const auto& p : k.peaks(c, loads)) v.push_back(analysis::fit_mohr_coulomb(loads, p, k.options.area_m2).slope / measured.slope - 1.0);
    return v;
  });
}

void step6_friction_from_peaks(Calibration& k) {
  const auto& loads = k.measured.normal_loads_N;
  const auto& measured = k.measured.peak_shear_force_N;
  fit_friction(k, "step 6: ball-ball friction from the level of the peaks (their mean relative error)", [&](const ShearBoxConfig& c) {
    std::vector<double> v;
    for (const auto& p : k.peaks(c, loads)) {
      double s = 0.0;
      for (std::size_t l = 0; l < loads.size(); ++l) s += (p[l] / measured[l] - 1.0) / double(loads.size());
      v.push_back(s);
    }
    return v;
  });
}

void finish_calibration(Calibration& k) {
  Result& r = k.result;
  const auto& loads = k.measured.normal_loads_N;
  const std::size_t nl = loads.size(), np = k.options.seeds.size();
  r.friction_particle = k.current.friction_particle;
  r.simulated_peak_per_packing_N = k.peaks(k.current, loads);
  r.simulated_peak_N.assign(nl, 0.0);
  for (std::size_t l = 0; l < nl; ++l)
    for (std::size_t p = 0; p < np; ++p) r.simulated_peak_N[l] += r.simulated_peak_per_packing_N[p][l] / double(np);
  r.calibrated = k.current;
}

}  // namespace dem::calibration
