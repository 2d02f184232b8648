#include "numerics/solvers.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace dem::numerics {

std::optional<double> brent_root(const std::function<double(double)>& f, double a, double b, double fa, double fb,
                                 double tol, int max_iter) {
  if (fa * fb > 0.0) return std::nullopt;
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

}  // namespace dem::numerics
