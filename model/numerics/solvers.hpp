#pragma once
// One-dimensional solvers of the calibration: GSL's bracketing Brent root finder and minimiser
// (GSL reference manual, "One Dimensional Root-Finding" and "One Dimensional Minimization"), and the
// downhill bracketing of a minimum (Press et al., Numerical Recipes, mnbrak) inside an interval.
#include <functional>
#include <optional>

namespace dem::numerics {

// Root of f in [a, b] by Brent's method, f(a) = fa and f(b) = fb known (not evaluated again); stops when
// the bracket is narrower than tol relative to the root (gsl_root_test_interval) or after max_iter
// iterations. Empty when f does not change sign on [a, b].
std::optional<double> brent_root(const std::function<double(double)>& f, double a, double b, double fa, double fb,
                                 double tol, int max_iter);

// Minimum of f in [a, b] by Brent's method from an interior point m with f(m) = fm below f(a) and f(b);
// same stopping rule as brent_root.
double brent_min(const std::function<double(double)>& f, double a, double m, double b, double fm, double tol,
                 int max_iter);

// A bracket a < m < b of a minimum of f (f(m) below f(a) and f(b)) found by walking downhill from x0
// in steps of `step` growing by 1.6, never leaving [lo, hi]. At an end with f still falling, the
// interval next to it is halved until a point below the end turns up (found) or the interval is
// narrower than `width` (not found: the minimum is at the end, m).
struct Bracket {
  double a = 0, m = 0, b = 0, fm = 0;
  bool found = false;
};
Bracket bracket_minimum(const std::function<double(double)>& f, double x0, double step, double lo, double hi,
                        double width);

}  // namespace dem::numerics
