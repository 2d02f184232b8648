// An example contact-law plug-in (docs/add-a-contact-law.md): the EDEM Hertz-Mindlin no-slip law
// written against the C ABI alone (model/contact/law_abi.h), as a team outside the project would write
// it. Build it as a shared library and verify it with `shearbox verify --plugin libexample_law.so`.
//   Fn  = 4/3 E* sqrt(R*) dn^{3/2} - 2 sqrt(5/6) beta sqrt(Sn m*) vn,   Sn = 2 E* sqrt(R* dn)
//   Ft  = -St xi - 2 sqrt(5/6) beta sqrt(St m*) vt,                    St = 8 G* sqrt(R* dn)
//   |Ft| <= mu Fn_elastic; xi (the history) is the tangential displacement since first touch, turned into
//   the current tangent plane each step and reset to -Ft/St while sliding.
//   M_roll = -mu_r R* Fn w_r/|w_r| (Ai et al. 2011 type A), w_r the relative spin without its twist.
//   Stored energy: 8/15 E* sqrt(R*) dn^{5/2} + 1/2 St |xi|^2.
#include <math.h>

#include "contact/law_abi.h"

namespace {

double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void evaluate(const shearbox_pair_params* p, const shearbox_contact_state* s, shearbox_history* h, int clip_tensile,
              shearbox_force* f) {
  const double a = sqrt(s->Rstar * s->overlap);  // contact radius
  const double Sn = 2.0 * p->Estar * a, St = 8.0 * p->Gstar * a;
  const double c = -2.0 * sqrt(5.0 / 6.0) * p->beta;
  const double fn_elastic = 4.0 / 3.0 * p->Estar * a * s->overlap;
  f->normal = fn_elastic + c * sqrt(Sn * s->mstar) * dot(s->vrel_damping, s->n);
  if (clip_tensile && f->normal < 0.0) f->normal = 0.0;

  // Turn the stored displacement into the tangent plane, keeping its length.
  double* xi = h->tangential;
  const double len2 = dot(xi, xi), xn = dot(xi, s->n);
  for (int k = 0; k < 3; ++k) xi[k] -= xn * s->n[k];
  const double plen2 = dot(xi, xi);
  if (plen2 > 0.0)
    for (int k = 0; k < 3; ++k) xi[k] *= sqrt(len2 / plen2);

  const double vn = dot(s->vrel, s->n), vdn = dot(s->vrel_damping, s->n);
  const double ct = c * sqrt(St * s->mstar);
  for (int k = 0; k < 3; ++k) {
    xi[k] += (s->vrel[k] - vn * s->n[k]) * s->dt;
    f->tangential[k] = -St * xi[k] - ct * (s->vrel_damping[k] - vdn * s->n[k]);
  }
  const double limit = p->mu * fn_elastic, ft2 = dot(f->tangential, f->tangential);
  if (ft2 > limit * limit) {
    const double scale = limit / sqrt(ft2);
    for (int k = 0; k < 3; ++k) {
      f->tangential[k] *= scale;
      xi[k] = -f->tangential[k] / St;
    }
  }

  for (int k = 0; k < 3; ++k) f->rolling[k] = 0.0;
  if (p->mu_r > 0.0 && f->normal > 0.0) {
    const double wn = dot(s->wrel_damping, s->n);
    double roll[3];
    for (int k = 0; k < 3; ++k) roll[k] = s->wrel_damping[k] - wn * s->n[k];
    const double speed = sqrt(dot(roll, roll));
    if (speed > 0.0)
      for (int k = 0; k < 3; ++k) f->rolling[k] = -p->mu_r * s->Rstar * f->normal / speed * roll[k];
  }
}

double stored_energy(const shearbox_pair_params* p, const shearbox_contact_state* s, const shearbox_history* h) {
  if (!(s->overlap > 0.0)) return 0.0;
  const double a = sqrt(s->Rstar * s->overlap);
  const double* xi = h->tangential;
  return 8.0 / 15.0 * p->Estar * a * s->overlap * s->overlap + 0.5 * 8.0 * p->Gstar * a * dot(xi, xi);
}

const shearbox_law law = {SHEARBOX_LAW_ABI_VERSION, "example_hertz_mindlin",
                          "example plug-in: EDEM Hertz-Mindlin no-slip through the C ABI",
                          SHEARBOX_TOTAL_DISPLACEMENT, evaluate, stored_energy};

}  // namespace

extern "C" const shearbox_law* shearbox_contact_law(void) { return &law; }
