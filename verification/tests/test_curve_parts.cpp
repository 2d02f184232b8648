// Curve parts of the diagnosis (model/diagnosis/diagnosis.hpp, docs/diagnosis.md): which part of a
// measured curve the base model misses, on curves whose parts are known in closed form.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "diagnosis/diagnosis.hpp"

using dem::diagnosis::curve_parts;

namespace {
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
// A curve rising at k to the peak P at x_p, then softening linearly by s [N/m]: F = min(k x, P - s (x - x_p)^+).
double curve(double x, double k, double P, double s) {
  const double xp = P / k;
  return x <= xp ? k * x : P - s * (x - xp);
}
}  // namespace

TEST_CASE("curve parts: stiffness, peak, post-peak and dilation told apart on closed-form curves", "[verification]") {
  std::vector<double> x, f, base, dil, base_dil;
  for (int n = 0; n <= 400; ++n) {
    x.push_back(8e-3 * n / 400.0);
    // Measured: 60 kN/m to 150 N at 2.5 mm, softening 5 kN/m; base: 40 kN/m to 120 N at 3 mm, no softening.
    f.push_back(curve(x.back(), 6e4, 150.0, 5e3));
    base.push_back(curve(x.back(), 4e4, 120.0, 0.0));
    dil.push_back(0.1 * x.back());
    base_dil.push_back(0.05 * x.back());
  }
  const auto c = curve_parts(200.0, x, f, dil, base, base_dil, 1e-3);
  CHECK(c.normal_load_N == 200.0);
  // The stiffness from the first millimetre only (both curves are still linear there): a slope taken
  // over the whole curve, or the secant to the peak, would not give these.
  CHECK(c.gradient_measured_N_m == Approx(6e4).epsilon(1e-9));
  CHECK(c.gradient_base_N_m == Approx(4e4).epsilon(1e-9));
  CHECK(c.peak_measured_N == Approx(150.0).epsilon(1e-12));
  CHECK(c.peak_base_N == Approx(120.0).epsilon(1e-12));
  CHECK(c.peak_at_measured_m == Approx(2.5e-3).epsilon(1e-12));
  CHECK(c.peak_at_base_m == Approx(3e-3).epsilon(1e-12));
  // After 2.5 mm: measured 150 - 5e3 (x - 2.5e-3), base min(4e4 x, 120); the mean of their difference
  // over the points after the measured peak, computed here point by point.
  double s = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k] > 2.5e-3 + 1e-12) {
      s += f[k] - base[k];
      ++n;
    }
  CHECK(c.post_peak_mean_N == Approx(s / n).epsilon(1e-12));
  CHECK(c.dilation_measured_m == Approx(0.8e-3).epsilon(1e-12));
  CHECK(c.dilation_base_m == Approx(0.4e-3).epsilon(1e-12));
}

TEST_CASE("curve parts: no post-peak part when the data peak at the end, no dilation when none was measured, "
          "a base curve that stops short judged where it reaches",
          "[verification]") {
  std::vector<double> x, f, base;
  for (int n = 0; n <= 100; ++n) {
    x.push_back(4e-3 * n / 100.0);
    f.push_back(100.0 * std::tanh(x.back() / 1e-3));  // still rising at 4 mm
    base.push_back(x.back() <= 3e-3 ? 90.0 * std::tanh(x.back() / 1e-3) : not_a_number);
  }
  const auto c = curve_parts(400.0, x, f, {}, base, std::vector<double>(x.size(), not_a_number), 1e-3);
  CHECK(std::isnan(c.post_peak_mean_N));
  CHECK(std::isnan(c.dilation_measured_m));
  CHECK(c.peak_at_measured_m == Approx(4e-3));
  CHECK(c.peak_at_base_m == Approx(3e-3));  // the last point the base reaches, not a NaN taken as the largest
  CHECK(c.peak_base_N == Approx(90.0 * std::tanh(3.0)).epsilon(1e-12));
  // Too few points within the gradient range (a seating slack as long as the range): that part is not
  // compared, the others are. Kills: a diagnosis refused for the slack it should name.
  const std::vector<double> sparse{0.0, 1e-3, 2e-3, 4e-3}, sf{0.0, 0.0, 50.0, 90.0}, sb{0.0, 20.0, 60.0, 80.0};
  const auto p = curve_parts(400.0, sparse, sf, {}, sb, {not_a_number, not_a_number, not_a_number, not_a_number}, 1e-3);
  CHECK(std::isnan(p.gradient_measured_N_m));
  CHECK(std::isnan(p.gradient_base_N_m));
  CHECK(p.peak_measured_N == 90.0);
  CHECK(p.peak_base_N == 80.0);
}
