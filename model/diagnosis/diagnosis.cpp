#include "diagnosis/diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <gsl/gsl_cdf.h>

#include "core/text.hpp"
#include "experiments/load_train.hpp"

namespace dem::diagnosis {

using calibration::Curve;
using calibration::Measured;

std::vector<Effect> effects() {
  return {{"machine_compliance", "N/m", 5e3, 2e6, false},
          {"seating_offset", "m", 2e-5, 2e-3, false},
          {"rolling_resistance", "-", 0.0, 0.0, true},  // range: Options::dem_grid
          {"box_friction", "-", 5e-3, 0.5, false}};
}

void set_effect(ShearBoxConfig& c, const std::string& name, double value) {
  auto& e = c.extensions;
  if (name == "machine_compliance") e.machine_compliance = value;
  else if (name == "seating_offset") e.seating_offset = value;
  else if (name == "rolling_resistance") e.rolling_resistance = value;
  else if (name == "box_friction") e.box_friction = value;
  else if (name != "none")
    throw std::invalid_argument("effect \"" + name +
                                "\" is not in the catalogue: none, machine_compliance, seating_offset, "
                                "rolling_resistance, box_friction");
}

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The 97.5 % quantile of Student's t with `dof` degrees of freedom.
double student_t975(int dof) { return gsl_cdf_tdist_Pinv(0.975, double(std::max(1, dof))); }

// Linear interpolation of a curve at x; NaN outside its displacement range.
double value_at(const Curve& c, double x) {
  const auto& xs = c.displacement_m;
  if (xs.empty() || x < xs.front() || x > xs.back()) return nan;
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  if (it == xs.end()) return c.shear_force_N.back();
  const std::size_t k = static_cast<std::size_t>(it - xs.begin());
  if (k == 0) return c.shear_force_N.front();
  const double w = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return (1.0 - w) * c.shear_force_N[k - 1] + w * c.shear_force_N[k];
}

// The measured points a curve contributes (about `n`, evenly spaced by index, x > 0) and its noise:
// for white noise of sd sigma the second difference has variance 6 sigma^2. Two channels: the shear
// force of every curve, then (when every curve has it) the dilation of every curve at the same points;
// `curve` is the index of the measured (and model) curve a channel's points come from.
struct DataCurve {
  double load = 0.0, noise_sd = 0.0;
  bool dilation = false;
  std::size_t curve = 0;
  std::vector<double> x, f;  // f: the channel's value (N, or m of dilation)
};
std::vector<DataCurve> select_points(const Measured& m, int n) {
  std::vector<DataCurve> out;
  bool all_dilation = !m.curves.empty();
  for (const auto& c : m.curves) all_dilation = all_dilation && c.dilation_m.size() == c.displacement_m.size();
  for (int channel = 0; channel < (all_dilation ? 2 : 1); ++channel)
    for (std::size_t i = 0; i < m.curves.size(); ++i) {
      const auto& c = m.curves[i];
      const auto& v = channel ? c.dilation_m : c.shear_force_N;
      DataCurve d;
      d.load = c.normal_load_N;
      d.dilation = channel == 1;
      d.curve = i;
      const std::size_t size = c.displacement_m.size();
      double s2 = 0.0;
      for (std::size_t k = 1; k + 1 < size; ++k) s2 += std::pow(v[k + 1] - 2.0 * v[k] + v[k - 1], 2);
      d.noise_sd = size > 2 ? std::sqrt(s2 / (6.0 * double(size - 2))) : 0.0;
      const std::size_t stride = std::max<std::size_t>(1, size / static_cast<std::size_t>(std::max(1, n)));
      for (std::size_t k = stride; k < size; k += stride)
        if (c.displacement_m[k] > 0.0) {
          d.x.push_back(c.displacement_m[k]);
          d.f.push_back(v[k]);
        }
      out.push_back(std::move(d));
    }
  return out;
}
// The force channel's curves come first, one per measured curve.
std::size_t force_curves(const std::vector<DataCurve>& data) {
  std::size_t n = 0;
  while (n < data.size() && !data[n].dilation) ++n;
  return n;
}

// Model curves as [packing][load] ring curves of one configuration.
using RingCurves = std::vector<std::vector<Curve>>;

// The model at every data point: mean over packings and the per-packing values (NaN where a packing's
// recorded curve does not reach the point).
struct ModelAt {
  std::vector<std::vector<double>> mean;                  // [load][point]
  std::vector<std::vector<std::vector<double>>> packing;  // [packing][load][point]
};
ModelAt evaluate(const RingCurves& ring, const ShearBoxConfig::Extensions& ext, const std::vector<DataCurve>& data) {
  const std::size_t np = ring.size(), nl = data.size();
  ModelAt m;
  m.mean.assign(nl, {});
  m.packing.assign(np, std::vector<std::vector<double>>(nl));
  for (std::size_t l = 0; l < nl; ++l) {
    m.mean[l].assign(data[l].x.size(), 0.0);
    for (std::size_t p = 0; p < np; ++p) {
      const Curve& q = ring[p][data[l].curve];
      const bool dz = data[l].dilation && q.dilation_m.size() == q.displacement_m.size();
      const RecordedCurve r =
          record_through_load_train(ext, data[l].load, q.displacement_m, q.shear_force_N, dz ? q.dilation_m : std::vector<double>{});
      const Curve c{r.displacement_m, data[l].dilation ? r.dilation_m : r.shear_force_N, {}};
      for (std::size_t k = 0; k < data[l].x.size(); ++k) {
        const double v = data[l].dilation && !dz ? nan : value_at(c, data[l].x[k]);  // a simulator without dilation
        m.packing[p][l].push_back(v);
        m.mean[l][k] += v / double(np);
      }
    }
  }
  return m;
}

ModelAt blend(const ModelAt& a, const ModelAt& b, double w) {
  ModelAt m = a;
  for (std::size_t l = 0; l < m.mean.size(); ++l)
    for (std::size_t k = 0; k < m.mean[l].size(); ++k) {
      m.mean[l][k] = (1.0 - w) * a.mean[l][k] + w * b.mean[l][k];
      for (std::size_t p = 0; p < m.packing.size(); ++p)
        m.packing[p][l][k] = (1.0 - w) * a.packing[p][l][k] + w * b.packing[p][l][k];
    }
  return m;
}

// The tests of one diagnosis, replayed: the packings' own null diagnoses a base packing with the others
// as the model, which asks for tests already run (fewer packings, the training loads); they are
// answered from here, never run again. Within one diagnosis the tests differ only by packing and
// rolling resistance, so those two and the load are the key.
class Replay : public calibration::Simulator {
 public:
  void keep(const std::vector<ShearBoxConfig>& packings, const std::vector<double>& loads,
            const std::vector<std::vector<Curve>>& curves) {
    for (std::size_t p = 0; p < packings.size(); ++p)
      for (std::size_t l = 0; l < loads.size(); ++l)
        tests_.push_back({packings[p].seed, packings[p].extensions.rolling_resistance, loads[l], curves[p][l]});
  }
  Sample sample(const ShearBoxConfig&) override { throw std::logic_error("the packings' null prepares no sample"); }
  std::vector<std::vector<Curve>> shear(const std::vector<ShearBoxConfig>& packings, const std::vector<double>& loads) override {
    std::vector<std::vector<Curve>> out(packings.size());
    for (std::size_t p = 0; p < packings.size(); ++p)
      for (double load : loads) {
        const Test* found = nullptr;
        for (const auto& t : tests_)
          if (t.seed == packings[p].seed && t.rolling == packings[p].extensions.rolling_resistance && t.load == load) found = &t;
        if (!found) throw std::logic_error("the packings' null asked for a test the diagnosis did not run");
        out[p].push_back(found->curve);
      }
    return out;
  }

 private:
  struct Test {
    unsigned seed;
    double rolling, load;
    Curve curve;
  };
  std::vector<Test> tests_;
};

// The packing directions of a model's force curve at point k (docs/diagnosis.md, packing strength and
// stiffness): u0 = m (the bed stronger or weaker by a factor) and u1 = x dm/dx (the curve stretched
// along x: the bed stiffer or softer), the slope by central differences over the data points.
Eigen::Vector2d packing_directions(const std::vector<double>& x, const std::vector<double>& m, std::size_t k) {
  const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < x.size() ? k + 1 : k;
  const double slope = b > a && !std::isnan(m[a]) && !std::isnan(m[b]) ? (m[b] - m[a]) / (x[b] - x[a]) : 0.0;
  return {m[k], x[k] * slope};
}

// The weights and the correlation of the residual model, from the base model's packings.
struct NoiseModel {
  std::vector<std::vector<double>> var;  // [data curve][point]
  double rho[2] = {0.0, 0.0};            // per channel: force, dilation
  // Covariance of a new packing's coefficients on the packing directions (strength, stiffness).
  Eigen::Matrix2d packing_cov = Eigen::Matrix2d::Zero();
};
NoiseModel noise_model(const ModelAt& base, const std::vector<DataCurve>& data) {
  const std::size_t np = base.packing.size(), nl = data.size();
  NoiseModel nm;
  nm.var.assign(nl, {});
  double num_[2] = {0.0, 0.0}, den[2] = {0.0, 0.0}, frac[2] = {0.0, 0.0};
  std::size_t count[2] = {0, 0};
  for (std::size_t l = 0; l < nl; ++l) {
    const std::size_t n = data[l].x.size();
    // Scatter over the packings that reach the point (NaN where fewer than two do).
    std::vector<double> s2(n, nan);
    for (std::size_t k = 0; k < n; ++k) {
      double sum = 0.0, ss = 0.0;
      int c = 0;
      for (std::size_t p = 0; p < np; ++p)
        if (!std::isnan(base.packing[p][l][k])) {
          sum += base.packing[p][l][k];
          ++c;
        }
      if (c < 2) continue;
      for (std::size_t p = 0; p < np; ++p)
        if (!std::isnan(base.packing[p][l][k])) ss += std::pow(base.packing[p][l][k] - sum / c, 2);
      s2[k] = ss / double(c - 1);
    }
    // Smooth the scatter over +-2 points (four packings give a rough variance per point); points beyond
    // the base model's reach (e.g. data recorded through a compliant load train) take the last value.
    nm.var[l].assign(n, nan);
    const int ch = data[l].dilation;
    double top = 0.0;
    for (double v : data[l].f) top = std::max(top, std::abs(v));
    const double floor2 = std::pow(ch ? std::max(1e-3 * top, 1e-7) : 1e-3 * std::max(1.0, top), 2);  // [N^2] or [m^2]
    double last = floor2;
    for (std::size_t k = 0; k < n; ++k) {
      double sum = 0.0;
      int c = 0;
      for (std::size_t q = k >= 2 ? k - 2 : 0; q <= std::min(n - 1, k + 2); ++q)
        if (!std::isnan(s2[q])) {
          sum += s2[q];
          ++c;
        }
      const double pack = c ? (sum / c) * (1.0 + 1.0 / double(np)) : last;
      last = pack;
      nm.var[l][k] = std::max(floor2, pack + data[l].noise_sd * data[l].noise_sd);
      frac[ch] += pack / nm.var[l][k];
      ++count[ch];
    }
    // Lag-1 correlation of each packing's deviation from the others' mean (the packing part of the noise).
    for (std::size_t p = 0; p < np && np > 1; ++p)
      for (std::size_t k = 0; k + 1 < n; ++k) {
        auto dev = [&](std::size_t q) {
          return (base.packing[p][l][q] - base.mean[l][q]) * double(np) / double(np - 1);
        };
        if (std::isnan(dev(k)) || std::isnan(dev(k + 1))) continue;
        num_[ch] += dev(k) * dev(k + 1);
        den[ch] += dev(k) * dev(k);
      }
  }
  for (int ch = 0; ch < 2; ++ch) {
    const double rho_pack = den[ch] > 0.0 ? std::clamp(num_[ch] / den[ch], 0.0, 0.98) : 0.0;
    nm.rho[ch] = rho_pack * (count[ch] ? frac[ch] / double(count[ch]) : 0.0);  // the white data noise is uncorrelated
  }
  // Each packing's force curves as the mean + c_p . u (u the packing directions of the mean), c_p by
  // least squares over all points; the covariance of a new packing about the K-mean:
  // (1 + 1/K) sum c_p c_p^T / (K - 1).
  for (std::size_t p = 0; p < np && np > 1; ++p) {
    Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    for (std::size_t l = 0; l < nl; ++l)
      for (std::size_t k = 0; k < data[l].x.size() && !data[l].dilation; ++k) {
        const double v = base.packing[p][l][k], m = base.mean[l][k];
        if (std::isnan(v) || std::isnan(m)) continue;
        const Eigen::Vector2d u = packing_directions(data[l].x, base.mean[l], k);
        H += u * u.transpose();
        g += (v - m) * u;
      }
    const Eigen::Vector2d c = H.ldlt().solve(g);
    if (c.allFinite()) nm.packing_cov += c * c.transpose();
  }
  if (np > 1) nm.packing_cov *= (1.0 + 1.0 / double(np)) / double(np - 1);
  return nm;
}

struct Fit {
  double chi2[2] = {0.0, 0.0};  // per channel
  // force: sum of r u / v and u u^T / v (r = F - m, u the packing directions), the normal equations of
  // the packing's coefficients
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  std::size_t n[2] = {0, 0};
};
// -2 ln L up to a constant, per point: (F - m)^2 / v_m + ln(v_m / v_base), with v_m the candidate model's
// own packing scatter (an effect can change it: rolling resistance loosens the packing) and v_base
// the base model's (so the base has no log term).
Fit chi2_of(const ModelAt& m, const NoiseModel& base, const std::vector<DataCurve>& data, const std::vector<int>& use) {
  const NoiseModel own = noise_model(m, data);
  Fit f;
  for (std::size_t l = 0; l < data.size(); ++l) {
    if (!use[l]) continue;
    for (std::size_t k = 0; k < data[l].x.size(); ++k) {
      const double mv = m.mean[l][k];
      if (std::isnan(mv)) continue;
      const double res = data[l].f[k] - mv;
      const int ch = data[l].dilation;
      f.chi2[ch] += res * res / own.var[l][k] + std::log(own.var[l][k] / base.var[l][k]);
      if (!ch) {
        const Eigen::Vector2d u = packing_directions(data[l].x, m.mean[l], k);
        f.g += res * u / own.var[l][k];
        f.H += u * u.transpose() / own.var[l][k];
      }
      ++f.n[ch];
    }
  }
  return f;
}
}  // namespace

CurveParts curve_parts(double load, const std::vector<double>& x, const std::vector<double>& f,
                       const std::vector<double>& dilation, const std::vector<double>& base_f,
                       const std::vector<double>& base_dilation, double gradient_range_m) {
  CurveParts c;
  c.normal_load_N = load;
  // The base model where it reaches the data (a model that stops short is judged on the rest).
  std::vector<double> bx, bf;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!std::isnan(base_f[k])) {
      bx.push_back(x[k]);
      bf.push_back(base_f[k]);
    }
  if (bx.empty()) throw DiagnosisError("curve parts at " + short_number(load) + " N: the base model reaches no measured point");
  // The initial stiffness needs 3 points in the range, of the data and of the base where it reaches them; a
  // curve whose seating slack spans the range has fewer, and this part is then not compared (NaN).
  auto in_range = [gradient_range_m](const std::vector<double>& at) {
    return std::count_if(at.begin(), at.end(), [gradient_range_m](double v) { return v >= 0.0 && v <= gradient_range_m; });
  };
  if (in_range(x) >= 3 && in_range(bx) >= 3) {
    c.gradient_measured_N_m = calibration::initial_gradient(x, f, gradient_range_m);
    c.gradient_base_N_m = calibration::initial_gradient(bx, bf, gradient_range_m);
  } else {
    c.gradient_measured_N_m = c.gradient_base_N_m = nan;
  }
  const auto km = static_cast<std::size_t>(std::max_element(f.begin(), f.end()) - f.begin());
  const auto kb = static_cast<std::size_t>(std::max_element(bf.begin(), bf.end()) - bf.begin());
  c.peak_measured_N = f[km];
  c.peak_at_measured_m = x[km];
  c.peak_base_N = bf[kb];
  c.peak_at_base_m = bx[kb];
  c.post_peak_mean_N = nan;
  if (x[km] < x.front() + 0.9 * (x.back() - x.front())) {
    double s = 0.0;
    int n = 0;
    for (std::size_t k = km + 1; k < x.size(); ++k)
      if (!std::isnan(base_f[k])) {
        s += f[k] - base_f[k];
        ++n;
      }
    if (n > 0) c.post_peak_mean_N = s / n;
  }
  c.dilation_measured_m = c.dilation_base_m = nan;
  if (!dilation.empty())
    for (std::size_t k = x.size(); k-- > 0;)
      if (!std::isnan(base_dilation[k])) {  // the last point the model reaches
        c.dilation_measured_m = dilation[k];
        c.dilation_base_m = base_dilation[k];
        break;
      }
  return c;
}

Result diagnose(const Measured& train, const Measured& check, const ShearBoxConfig& base, const Options& o,
                calibration::Simulator& sim) {
  if (train.curves.empty())
    throw DiagnosisError("the measured data are peaks only: the diagnosis compares curves (give "
                         "normal_load_N,displacement_m,shear_force_N[,dilation_m]); three peaks leave one degree of "
                         "freedom after the Mohr-Coulomb line, too few to tell effects apart");
  if (train.curves.size() < 2) throw DiagnosisError("the diagnosis needs curves at 2 or more normal loads");
  if (o.seeds.size() < 2) throw DiagnosisError("the diagnosis needs at least 2 packings for its noise floor");
  if (o.dilation)
    for (const auto& c : train.curves)
      if (c.dilation_m.size() != c.displacement_m.size())
        throw DiagnosisError("the dilation channel needs the dilation of every training curve; the curve at " +
                             short_number(c.normal_load_N) + " N has none (a dilation_m column)");
  Result r;
  auto data = select_points(train, o.points_per_curve);
  const bool held_out = !check.curves.empty();
  auto check_data = held_out ? select_points(check, o.points_per_curve) : std::vector<DataCurve>{};
  check_data.resize(force_curves(check_data));

  // Every load the model must run: training and held-out (the held-out curves: force only, for the gain).
  const std::size_t n_train = train.curves.size();
  std::vector<double> loads;
  for (const auto& c : train.curves) loads.push_back(c.normal_load_N);
  for (const auto& c : check.curves) loads.push_back(c.normal_load_N);
  Replay replay;                   // every test run, for the packings' own null
  ShearBoxConfig ring_cfg = base;  // the DEM part; the load train is applied to its curves
  ring_cfg.extensions.machine_compliance = ring_cfg.extensions.seating_offset = ring_cfg.extensions.box_friction = 0.0;
  auto run = [&](const ShearBoxConfig& c) {
    const auto packings = calibration::with_packings(c, o.seeds);
    const auto all = sim.shear(packings, loads);
    replay.keep(packings, loads, all);
    RingCurves tr(all.size()), ch(all.size());
    for (std::size_t p = 0; p < all.size(); ++p)
      for (std::size_t l = 0; l < loads.size(); ++l) (l < n_train ? tr : ch)[p].push_back(all[p][l]);
    return std::pair{tr, ch};
  };
  // (named variables, not a structured binding: the lambdas below capture them, which clang 14 refuses)
  const auto base_runs = run(ring_cfg);
  const RingCurves& ring_train = base_runs.first;
  const RingCurves& ring_check = base_runs.second;
  // The dilation channel when asked for (the simulator must keep the dilation too).
  if (!o.dilation) data.resize(force_curves(data));
  for (const auto& per : ring_train)
    for (const auto& c : per)
      if (o.dilation && c.dilation_m.size() != c.displacement_m.size())
        throw DiagnosisError("the dilation channel needs the model's dilation, and the simulator keeps none");
  const std::size_t n_force = force_curves(data);
  r.dilation_channel = data.size() > n_force;
  const auto& ext0 = base.extensions;
  const ModelAt base_train = evaluate(ring_train, ext0, data);
  NoiseModel nm = noise_model(base_train, data);
  if (!o.packing_strength) nm.packing_cov(0, 0) = nm.packing_cov(0, 1) = nm.packing_cov(1, 0) = 0.0;
  if (!o.packing_stiffness) nm.packing_cov(1, 1) = nm.packing_cov(0, 1) = nm.packing_cov(1, 0) = 0.0;
  const std::vector<int> all_loads(data.size(), 1);
  // The data curves of the training loads `use_load` (both channels of each).
  auto of_loads = [&](const std::vector<int>& use_load) {
    std::vector<int> use(data.size());
    for (std::size_t i = 0; i < data.size(); ++i) use[i] = use_load[data[i].curve];
    return use;
  };
  const Fit f0 = chi2_of(base_train, nm, data, all_loads);
  double points[2] = {0.0, 0.0}, scale[2] = {1.0, 1.0};
  for (const auto& d : data) points[d.dilation] += double(d.x.size());
  r.n_points = points[0] + points[1];
  r.rho = nm.rho[0];
  r.rho_dilation = nm.rho[1];
  r.n_eff = 0.0;
  for (int ch = 0; ch < 2; ++ch)
    if (points[ch] > 0.0) {
      const double n_eff = std::max(1.0, points[ch] * (1.0 - nm.rho[ch]) / (1.0 + nm.rho[ch]));
      scale[ch] = n_eff / points[ch];
      r.n_eff += n_eff;
    }
  r.strength_sd = std::sqrt(nm.packing_cov(0, 0));
  r.stiffness_sd = std::sqrt(nm.packing_cov(1, 1));
  // Per channel: chi2 per point reached x every data point of the curves used, scaled to independent
  // points (a model whose recorded curve does not reach a point, e.g. one without compliance, is judged
  // on the rest). The measured specimen's coefficients c on the packing directions u of the force,
  // c ~ N(0, P), are marginalised (linear, so exactly; a rank-two term in the residual covariance):
  // X = sum k chi2 - k^2 g^T (I + k P H)^-1 P g + ln det(I + k P H), g = sum r u / v, H = sum u u^T / v,
  // k the force channel's scaling (docs/diagnosis.md, packing strength and stiffness).
  auto scaled = [&](const Fit& f, const std::vector<int>& use) {
    double n[2] = {0.0, 0.0}, X = 0.0, k[2] = {0.0, 0.0};
    for (std::size_t l = 0; l < data.size(); ++l) n[data[l].dilation] += use[l] ? double(data[l].x.size()) : 0.0;
    for (int ch = 0; ch < 2; ++ch) {
      if (n[ch] == 0.0) continue;
      if (!f.n[ch]) return std::numeric_limits<double>::infinity();
      k[ch] = n[ch] / double(f.n[ch]) * scale[ch];
      X += k[ch] * f.chi2[ch];
    }
    const Eigen::Matrix2d& P = nm.packing_cov;
    if (k[0] == 0.0 || P.isZero()) return X;
    const Eigen::Matrix2d A = Eigen::Matrix2d::Identity() + k[0] * P * f.H;
    return X - k[0] * k[0] * f.g.dot(A.partialPivLu().solve(P * f.g)) + std::log(A.determinant());
  };
  {
    double s = 0.0;
    for (std::size_t l = 0; l < n_force; ++l) s += data[l].noise_sd * data[l].noise_sd / double(n_force);
    r.noise_N = std::sqrt(s);
  }
  r.log.push_back("base model: " + std::to_string(o.seeds.size()) + " packings, " + std::to_string(f0.n[0]) +
                  " force points (lag-1 correlation " + short_number(nm.rho[0], 5) + ")" +
                  (r.dilation_channel ? ", " + std::to_string(f0.n[1]) + " dilation points (" + short_number(nm.rho[1], 5) + ")" : std::string()) +
                  " -> n_eff " + short_number(r.n_eff, 5) + ", packing strength sd " + short_number(r.strength_sd, 3) +
                  ", data noise " + short_number(r.noise_N, 5) + " N, scaled chi2 " + short_number(scaled(f0, all_loads), 5));

  // Rolling resistance: DEM runs on the grid (plus the base value), interpolated linearly in between.
  std::vector<double> grid{base.extensions.rolling_resistance};
  for (double g : o.dem_grid)
    if (g > grid.back()) grid.push_back(g);
  std::vector<ModelAt> roll_train, roll_check;
  std::vector<RingCurves> roll_ring_train, roll_ring_check;
  for (std::size_t g = 0; g < grid.size(); ++g) {
    if (g == 0) {
      roll_train.push_back(base_train);
      roll_ring_train.push_back(ring_train);
      roll_ring_check.push_back(ring_check);
      continue;
    }
    ShearBoxConfig c = ring_cfg;
    c.extensions.rolling_resistance = grid[g];
    const auto [tr, ch] = run(c);
    roll_train.push_back(evaluate(tr, ext0, data));
    roll_ring_train.push_back(tr);
    roll_ring_check.push_back(ch);
  }
  // The grid cell of a rolling resistance and the weight of its upper end (linear interpolation).
  auto grid_cell = [&](double v) {
    std::size_t g = 1;
    while (g + 1 < grid.size() && grid[g] < v) ++g;
    return std::pair{g, std::clamp((v - grid[g - 1]) / (grid[g] - grid[g - 1]), 0.0, 1.0)};
  };

  // The model of effect e at value v on a set of data points (train or check).
  auto model = [&](const std::string& e, double v, bool on_check) -> ModelAt {
    const auto& d = on_check ? check_data : data;
    if (e == "rolling_resistance") {
      const auto [g, w] = grid_cell(v);
      if (!on_check) return blend(roll_train[g - 1], roll_train[g], w);
      return blend(evaluate(roll_ring_check[g - 1], ext0, d), evaluate(roll_ring_check[g], ext0, d), w);
    }
    ShearBoxConfig c = base;
    set_effect(c, e, v);
    return evaluate(on_check ? ring_check : ring_train, c.extensions, d);
  };
  // Fit e on the training loads `use` of the data `d` (the measured points, or the same points
  // perturbed by a packing's deviation): a 121-point log scan, refined between its values, and the profile interval.
  struct Scan {
    double best = 0.0, x_best = 0.0, lo = 0.0, hi = 0.0;
  };
  const int n_scan = 121;
  auto scan_values = [&](const Effect& e) {
    const double lo = e.needs_dem ? grid[1] : e.lo, hi = e.needs_dem ? grid.back() : e.hi;
    std::vector<double> xs;
    for (int k = 0; k < n_scan; ++k) xs.push_back(std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * k / double(n_scan - 1)));
    return xs;
  };
  auto scan = [&](const std::vector<double>& xs, const std::vector<ModelAt>& models, const std::vector<DataCurve>& d,
                  const std::vector<int>& use) {
    std::vector<double> X;
    for (const auto& m : models) X.push_back(scaled(chi2_of(m, nm, d, use), use));
    const auto kb = static_cast<std::size_t>(std::min_element(X.begin(), X.end()) - X.begin());
    Scan s{X[kb], xs[kb], xs[kb], xs[kb]};
    // Between the scan's values, in ln(value): the minimum from the parabola through the best value
    // and its neighbours, the interval's ends where X crosses best + 3.84 (linear interpolation).
    if (kb > 0 && kb + 1 < xs.size()) {
      const double a = X[kb - 1], b = X[kb], c = X[kb + 1], curv = a - 2.0 * b + c;
      if (curv > 0.0) {
        const double t = std::clamp(0.5 * (a - c) / curv, -0.5, 0.5), h = std::log(xs[kb + 1] / xs[kb]);
        s.x_best = xs[kb] * std::exp(t * h);
        s.best = b - 0.25 * (a - c) * t;
      }
    }
    const double cut = s.best + 3.84;
    auto crossing = [&](std::size_t in, std::size_t out) {  // X[in] <= cut < X[out], neighbours
      const double w = (cut - X[in]) / (X[out] - X[in]);
      return xs[in] * std::exp(w * std::log(xs[out] / xs[in]));
    };
    std::size_t k = kb;
    while (k > 0 && X[k - 1] <= cut) --k;
    s.lo = k > 0 ? crossing(k, k - 1) : xs[0];
    k = kb;
    while (k + 1 < xs.size() && X[k + 1] <= cut) ++k;
    s.hi = k + 1 < xs.size() ? crossing(k, k + 1) : xs.back();
    s.lo = std::min(s.lo, s.x_best);
    s.hi = std::max(s.hi, s.x_best);
    return s;
  };
  auto models_of = [&](const Effect& e, const std::vector<double>& xs) {
    std::vector<ModelAt> ms;
    for (double v : xs) ms.push_back(model(e.name, v, false));
    return ms;
  };
  auto fit = [&](const Effect& e, const std::vector<int>& use) {
    const auto xs = scan_values(e);
    return scan(xs, models_of(e, xs), data, use);
  };
  // The packing share of the interval (docs/diagnosis.md, intervals): the measured specimen is a
  // packing the model never ran, so its deviation from the packing mean moves the fit. Each base
  // packing's deviation from the mean of the others, at the fitted value, is added to the data and the
  // fit repeated; the spread of ln(value) over the K refits, s_p, widens the profile interval in log
  // space: half-width sqrt(h_fit^2 + (t_{0.975,K} s_p)^2) on either side (Student's t: s_p is
  // estimated from K deviations).
  auto packing_refits = [&](const Effect& e, const std::vector<double>& xs, const std::vector<ModelAt>& ms,
                            const Scan& s, Candidate& c) {
    const ModelAt at = model(e.name, s.x_best, false);
    const std::size_t K = at.packing.size();
    double ss = 0.0;
    int fits = 0;
    for (std::size_t p = 0; p < K; ++p) {
      auto d = data;
      for (std::size_t l = 0; l < d.size(); ++l)
        for (std::size_t k = 0; k < d[l].x.size(); ++k) {
          double others = 0.0;
          for (std::size_t q = 0; q < K; ++q)
            if (q != p) others += at.packing[q][l][k] / double(K - 1);
          const double dev = at.packing[p][l][k] - others;
          if (!std::isnan(dev)) d[l].f[k] += dev;
        }
      ss += std::pow(std::log(scan(xs, ms, d, all_loads).x_best / s.x_best), 2);
      ++fits;
    }
    c.packing_sd_log = fits ? std::sqrt(ss / fits) : 0.0;
    c.fit_lo = s.lo;
    c.fit_hi = s.hi;
    const double t = student_t975(static_cast<int>(K));
    const double lo = std::log(s.x_best / s.lo), hi = std::log(s.hi / s.x_best), w = t * c.packing_sd_log;
    c.ci_lo = s.x_best * std::exp(-std::hypot(lo, w));
    c.ci_hi = s.x_best * std::exp(std::hypot(hi, w));
  };

  const double X0 = scaled(f0, all_loads);
  for (const auto& e : effects()) {
    const auto xs = scan_values(e);
    const auto ms = models_of(e, xs);
    const Scan s = scan(xs, ms, data, all_loads);
    Candidate c;
    c.effect = e.name;
    c.value = s.x_best;
    c.ci_lo = s.lo;
    c.ci_hi = s.hi;
    c.delta_bic = s.best - X0 + std::log(r.n_eff);
    packing_refits(e, xs, ms, s, c);
    r.candidates.push_back(c);
    r.log.push_back("candidate " + e.name + " = " + short_number(c.value, 5) + " " + e.unit + " [" + short_number(c.ci_lo, 5) + ", " +
                    short_number(c.ci_hi, 5) + "] (fit alone [" + short_number(c.fit_lo, 5) + ", " + short_number(c.fit_hi, 5) +
                    "], packing sd of ln(value) " + short_number(c.packing_sd_log, 3) + "): delta_BIC " + short_number(c.delta_bic, 5));
  }
  // The packings' own null: each base packing's training curves (through the base's load train) as the
  // data, the other packings as the model, the same fit of every effect.
  for (auto& c : r.candidates) c.threshold = o.delta_bic_threshold;
  if (o.packing_null && o.seeds.size() >= 3) {
    Options inner = o;
    inner.packing_null = false;
    inner.effect_pairs = false;
    for (std::size_t p = 0; p < o.seeds.size(); ++p) {
      inner.seeds.clear();
      for (std::size_t q = 0; q < o.seeds.size(); ++q)
        if (q != p) inner.seeds.push_back(o.seeds[q]);
      Measured as_data;
      for (std::size_t l = 0; l < n_train; ++l) {
        const Curve& q = ring_train[p][l];
        const RecordedCurve rec = record_through_load_train(ext0, loads[l], q.displacement_m, q.shear_force_N, q.dilation_m);
        as_data.normal_loads_N.push_back(loads[l]);
        as_data.curves.push_back({loads[l], rec.displacement_m, rec.shear_force_N, rec.dilation_m});
      }
      const Result null = diagnose(as_data, Measured{}, base, inner, replay);
      for (auto& c : r.candidates)
        for (const auto& n : null.candidates)
          if (n.effect == c.effect) {
            c.null_delta_bic.push_back(n.delta_bic);
            c.threshold = std::min(c.threshold, n.delta_bic);
          }
    }
    for (const auto& c : r.candidates) {
      std::string v;
      for (double n : c.null_delta_bic) v += (v.empty() ? "" : ", ") + short_number(n, 4);
      r.log.push_back("packings' null of " + c.effect + ": delta_BIC " + v + " -> threshold " + short_number(c.threshold, 5));
    }
  }
  std::sort(r.candidates.begin(), r.candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.delta_bic < b.delta_bic; });
  // Named: the best candidate that reaches its threshold (the rule's, and its packings' null).
  const Candidate* pass = nullptr;
  for (const auto& c : r.candidates)
    if (!pass && c.delta_bic <= c.threshold) pass = &c;
  const Candidate& top = pass ? *pass : r.candidates.front();
  if (pass) {
    r.effect = top.effect;
    r.parameter_name = top.effect;
    r.value = top.value;
    r.ci_lo = top.ci_lo;
    r.ci_hi = top.ci_hi;
    r.fit_lo = top.fit_lo;
    r.fit_hi = top.fit_hi;
    r.packing_sd_log = top.packing_sd_log;
    r.log.push_back("named " + top.effect + ": delta_BIC " + short_number(top.delta_bic, 5) + " <= " + short_number(top.threshold, 5));
  } else {
    r.log.push_back("none: the best candidate (" + top.effect + ", delta_BIC " + short_number(top.delta_bic, 5) +
                    ") does not reach " + short_number(top.threshold, 5) + ", nor does any other its own");
  }

  // Effect sets (docs/diagnosis.md, two effects at once): every pair fitted together on a log grid of
  // pair_grid values per parameter, refined once around its best cell; BIC with k = 2. The pair is
  // chosen over the single choice (none: delta_BIC 0) only when its delta_BIC is lower by the rule's
  // margin again: the second parameter must earn "very strong" evidence of its own.
  if (!o.effect_pairs) {
    r.effect_sets.push_back({{}, {}, 0.0, r.effect == "none"});
    for (const auto& c : r.candidates) r.effect_sets.push_back({{c.effect}, {c.value}, c.delta_bic, c.effect == r.effect});
    std::sort(r.effect_sets.begin(), r.effect_sets.end(),
              [](const EffectSet& x, const EffectSet& y) { return x.delta_bic < y.delta_bic; });
    if (r.effect != "none") r.effect_set = {r.effect};
  } else {
    const auto cat = effects();
    auto model_set = [&](const std::vector<std::string>& names, const std::vector<double>& values) {
      ShearBoxConfig c = base;
      double roll = -1.0;
      for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k] == "rolling_resistance") roll = values[k];
        else set_effect(c, names[k], values[k]);
      if (roll < 0.0) return evaluate(ring_train, c.extensions, data);
      const auto [g, w] = grid_cell(roll);
      return blend(evaluate(roll_ring_train[g - 1], c.extensions, data), evaluate(roll_ring_train[g], c.extensions, data), w);
    };
    auto range_of = [&](const Effect& e) {
      return e.needs_dem ? std::pair{grid[1], grid.back()} : std::pair{e.lo, e.hi};
    };
    auto log_values = [](double lo, double hi, int n) {
      std::vector<double> v;
      for (int k = 0; k < n; ++k) v.push_back(std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * k / double(n - 1)));
      return v;
    };
    r.effect_sets.push_back({{}, {}, 0.0, false});
    for (const auto& c : r.candidates) r.effect_sets.push_back({{c.effect}, {c.value}, c.delta_bic, false});
    const int n = std::max(3, o.pair_grid);
    for (std::size_t a = 0; a < cat.size(); ++a)
      for (std::size_t b = a + 1; b < cat.size(); ++b) {
        const std::vector<std::string> names{cat[a].name, cat[b].name};
        auto [alo, ahi] = range_of(cat[a]);
        auto [blo, bhi] = range_of(cat[b]);
        double best = std::numeric_limits<double>::infinity(), va = alo, vb = blo;
        for (int pass = 0; pass < 2; ++pass) {
          const auto xa = log_values(alo, ahi, n), xb = log_values(blo, bhi, n);
          std::size_t ia = 0, ib = 0;
          for (std::size_t i = 0; i < xa.size(); ++i)
            for (std::size_t j = 0; j < xb.size(); ++j) {
              const double X = scaled(chi2_of(model_set(names, {xa[i], xb[j]}), nm, data, all_loads), all_loads);
              if (X < best) {
                best = X;
                va = xa[i];
                vb = xb[j];
                ia = i;
                ib = j;
              }
            }
          // the second pass: the cells either side of the best point
          alo = xa[ia > 0 ? ia - 1 : 0];
          ahi = xa[std::min(xa.size() - 1, ia + 1)];
          blo = xb[ib > 0 ? ib - 1 : 0];
          bhi = xb[std::min(xb.size() - 1, ib + 1)];
          if (alo == ahi || blo == bhi) break;
        }
        r.effect_sets.push_back({names, {va, vb}, best - X0 + 2.0 * std::log(r.n_eff), false});
      }
    std::sort(r.effect_sets.begin(), r.effect_sets.end(),
              [](const EffectSet& x, const EffectSet& y) { return x.delta_bic < y.delta_bic; });
    const double single = r.effect == "none" ? 0.0 : top.delta_bic;
    const EffectSet* pair = nullptr;
    for (const auto& e : r.effect_sets)
      if (e.names.size() == 2) {
        pair = &e;
        break;
      }
    const bool two = pair && pair->delta_bic <= single + o.delta_bic_threshold;
    for (auto& e : r.effect_sets) {
      e.chosen = two ? &e == pair
                     : (r.effect == "none" ? e.names.empty() : e.names.size() == 1 && e.names[0] == r.effect);
      if (e.chosen) r.effect_set = e.names;
    }
    if (pair)
      r.log.push_back("best pair " + pair->names[0] + " = " + short_number(pair->values[0], 5) + " + " + pair->names[1] +
                      " = " + short_number(pair->values[1], 5) + ": delta_BIC " + short_number(pair->delta_bic, 5) +
                      (two ? " (chosen: at least " : " (not chosen: needs ") + short_number(-o.delta_bic_threshold, 5) +
                      " below the single choice's " + short_number(single, 5) + ")");
  }

  // Residuals of the base model by load and by displacement range; the curves for the report.
  const ModelAt ext_train = r.effect == "none" ? base_train : model(r.effect, r.value, false);
  for (std::size_t l = 0; l < n_force; ++l) {
    LoadResidual lr;
    lr.normal_load_N = data[l].load;
    const std::size_t n = data[l].x.size();
    double ss = 0.0, s = 0.0, fl = 0.0, third[3] = {0, 0, 0};
    int cnt[3] = {0, 0, 0}, used = 0;
    const double xmax = data[l].x.back();
    std::vector<CurvePoint> pts;
    for (std::size_t k = 0; k < n; ++k) {
      const double res = data[l].f[k] - base_train.mean[l][k];
      pts.push_back({data[l].x[k], data[l].f[k], base_train.mean[l][k], ext_train.mean[l][k], std::sqrt(nm.var[l][k])});
      if (std::isnan(res)) continue;
      ss += res * res;
      s += res;
      fl += nm.var[l][k];
      ++used;
      const int t = std::min(2, static_cast<int>(3.0 * data[l].x[k] / xmax));
      third[t] += res;
      ++cnt[t];
    }
    lr.rmse_N = used ? std::sqrt(ss / used) : nan;
    lr.mean_N = used ? s / used : nan;
    lr.noise_floor_N = used ? std::sqrt(fl / used) : nan;
    lr.early_N = cnt[0] ? third[0] / cnt[0] : nan;
    lr.middle_N = cnt[1] ? third[1] / cnt[1] : nan;
    lr.late_N = cnt[2] ? third[2] / cnt[2] : nan;
    r.residuals.push_back(lr);
    r.training_points.push_back(std::move(pts));
  }

  // Curve parts: every measured point of each training curve against the base model's packing mean
  // there (force through the base's load train; dilation as the ring curves record it).
  for (std::size_t l = 0; l < train.curves.size(); ++l) {
    const auto& mc = train.curves[l];
    std::vector<DataCurve> full(1);
    full[0].load = mc.normal_load_N;
    full[0].x = mc.displacement_m;
    full[0].f = mc.shear_force_N;
    RingCurves one(ring_train.size());
    for (std::size_t p = 0; p < ring_train.size(); ++p) one[p].push_back(ring_train[p][l]);
    const ModelAt at = evaluate(one, ext0, full);
    std::vector<double> dil(mc.displacement_m.size(), nan);
    if (!mc.dilation_m.empty())
      for (std::size_t k = 0; k < dil.size(); ++k) {
        double s = 0.0;
        for (const auto& per : one)
          s += per[0].dilation_m.size() == per[0].displacement_m.size()
                   ? value_at(Curve{per[0].displacement_m, per[0].dilation_m, {}}, mc.displacement_m[k])
                   : nan;  // a simulator that does not keep the dilation
        dil[k] = s / double(one.size());
      }
    r.curve_parts.push_back(curve_parts(mc.normal_load_N, mc.displacement_m, mc.shear_force_N, mc.dilation_m, at.mean[0],
                                        dil, o.gradient_range_m));
  }

  // Gain: RMSE [N] of the base and the extended model on held-out data, or leave-one-load-out.
  auto sq_err = [](const ModelAt& m, const std::vector<DataCurve>& d, std::size_t l, double& ss, std::size_t& n) {
    for (std::size_t k = 0; k < d[l].x.size(); ++k)
      if (!std::isnan(m.mean[l][k])) {
        ss += std::pow(d[l].f[k] - m.mean[l][k], 2);
        ++n;
      }
  };
  double sb = 0.0, sa = 0.0;
  std::size_t nb = 0, na = 0;
  const Effect* named = nullptr;
  static const auto cat = effects();
  for (const auto& e : cat)
    if (e.name == r.effect) named = &e;
  if (held_out) {
    r.gain_on = "held-out data";
    const ModelAt before = evaluate(ring_check, ext0, check_data);
    const ModelAt after = named ? model(r.effect, r.value, true) : before;
    for (std::size_t l = 0; l < check_data.size(); ++l) {
      sq_err(before, check_data, l, sb, nb);
      sq_err(after, check_data, l, sa, na);
    }
  } else {
    r.gain_on = "leave-one-load-out";
    for (std::size_t l = 0; l < n_force; ++l) {
      sq_err(base_train, data, l, sb, nb);
      if (!named) {
        sq_err(base_train, data, l, sa, na);
        continue;
      }
      std::vector<int> use_load(n_train, 1);
      use_load[data[l].curve] = 0;
      const Scan s = fit(*named, of_loads(use_load));
      sq_err(model(r.effect, s.x_best, false), data, l, sa, na);
    }
  }
  r.rmse_before_N = nb ? std::sqrt(sb / double(nb)) : nan;
  r.rmse_after_N = na ? std::sqrt(sa / double(na)) : nan;
  r.log.push_back("gain on " + r.gain_on + ": RMSE " + short_number(r.rmse_before_N, 5) + " N -> " + short_number(r.rmse_after_N, 5) + " N");
  return r;
}

}  // namespace dem::diagnosis
