// Law-specific checks: what a law's tangential history holds decides how its tangential force answers
// a change of the overlap while the contact sticks (contact_law.hpp, TangentialSpring). Each law is
// held to the closed form of its own kind, so the two Hertz-Mindlin laws pass different numbers here;
// the cases and the Mindlin-Deresiewicz reference are in docs/verification.md, law-specific cases.
#include <cmath>
#include <string>

#include "catalogue/catalogue.hpp"
#include "contact/registry.hpp"
#include "materials/materials.hpp"

namespace dem::verification {

namespace {

// One elastic (beta = 0), non-sliding (mu = 1e9) contact between two aluminium spheres, evaluated
// directly; the normal stays along z unless a case turns it.
struct Contact {
  PairParams p;
  ContactState s;
  ContactHistory h;
  Contact() {
    MaterialTable t;
    const int m = t.add({"al", 7.0e10, 0.3, 2700});
    t.set_pair_material(m, m, {1.0, 1e9});
    t.finalise();
    p = t.pair(m, m);
    p.beta = 0.0;
    s.Rstar = 0.005;
    s.mstar = 1e-3;
    s.dt = 1e-7;
    s.n = Vec3::UnitZ();
  }
  // St = 8 G* sqrt(R* dn), from the catalogue's own formula (not the law's).
  double St(double overlap) const { return 8.0 * p.Gstar * std::sqrt(s.Rstar * overlap); }
  // `steps` steps with tangential velocity vt along x while the overlap goes linearly to `overlap`.
  ContactForce move(int steps, double vt, double overlap, const AnyLaw& law) {
    const double vn = (overlap - s.overlap) / (steps * s.dt);  // > 0 approaching
    const double start = s.overlap;
    ContactForce f;
    for (int k = 1; k <= steps; ++k) {
      s.overlap = start + (overlap - start) * k / steps;
      s.vrel = s.vrel_damping = Vec3(vt, 0, 0) + vn * s.n;
      f = std::visit([&](const auto& l) { return l.evaluate(p, s, h); }, law);
    }
    return f;
  }
};

}  // namespace

// Stick at overlap d1 with tangential displacement xi, then, at fixed xi, load to d2 = 2.5 d1, unload to
// d3 = 0.4 d1, and take xi back to zero at d3. Forces in units of F1 = St(d1) xi:
//   total displacement:  sqrt(d2/d1), sqrt(d3/d1), 0        (Ft = St(dn) xi, path independent)
//   incremental force:   1,           1,           1 - sqrt(d3/d1)   (Ft keeps the St it was built with)
std::vector<CaseResult> tangential_history_cases(const AnyLaw& law, TangentialSpring assumed) {
  std::vector<CaseResult> out;
  const bool total = assumed == TangentialSpring::total_displacement;
  const double d1 = 1.0e-5, d2 = 2.5e-5, d3 = 0.4e-5, vt = 0.01;
  const int n = 10;
  Contact c;
  c.s.overlap = d1;
  const double xi = n * vt * c.s.dt;
  const ContactForce f1 = c.move(n, vt, d1, law);
  const double F1 = c.St(d1) * xi;
  out.push_back(check_rel("tangential_history/stick", "Ft [N] = St(d1) xi", F1, -f1.tangential.x(), 1e-9));
  const ContactForce f2 = c.move(n, 0.0, d2, law);
  out.push_back(check_abs("tangential_history/load_fixed_xi", "Ft / (St(d1) xi) [-]",
                          total ? std::sqrt(d2 / d1) : 1.0, -f2.tangential.x() / F1, 1e-9));
  const ContactForce f3 = c.move(n, 0.0, d3, law);
  out.push_back(check_abs("tangential_history/unload_fixed_xi", "Ft / (St(d1) xi) [-]",
                          total ? std::sqrt(d3 / d1) : 1.0, -f3.tangential.x() / F1, 1e-9));
  const ContactForce f4 = c.move(n, -vt, d3, law);
  out.push_back(check_abs("tangential_history/xi_back_to_zero", "Ft / (St(d1) xi) [-]",
                          total ? 0.0 : 1.0 - std::sqrt(d3 / d1), -f4.tangential.x() / F1, 1e-9));
  return out;
}

namespace {

std::vector<CaseResult> tangential_history(const AnyLaw& law) {
  return tangential_history_cases(law, tangential_spring(law));
}

// A stuck contact whose normal turns by 90 degrees about y in 1000 steps with no relative motion of the
// contact points (the pair turning as a rigid body): any law's tangential force must turn with the pair,
// keeping its magnitude and staying in the tangent plane.
std::vector<CaseResult> turning_pair(const AnyLaw& law) {
  std::vector<CaseResult> out;
  Contact c;
  c.s.overlap = 1.0e-5;
  const ContactForce f0 = c.move(10, 0.01, 1.0e-5, law);  // Ft along -x, normal along z
  const int steps = 1000;
  const double turn = 0.5 * pi;
  ContactForce f = f0;
  for (int k = 1; k <= steps; ++k) {
    const double a = turn * k / steps;
    c.s.n = Vec3(std::sin(a), 0, std::cos(a));  // z turned about y by a: x goes to (cos a, 0, -sin a)
    c.s.vrel = c.s.vrel_damping = Vec3::Zero();
    f = std::visit([&](const auto& l) { return l.evaluate(c.p, c.s, c.h); }, law);
  }
  const Vec3 expected_dir = -Vec3(std::cos(turn), 0, -std::sin(turn));  // -x turned with the pair
  const double mag0 = f0.tangential.norm(), mag = f.tangential.norm();
  out.push_back(check_rel("turning_pair/magnitude", "|Ft| after the turn / before [-]", 1.0, mag / mag0, 1e-9));
  out.push_back(check_abs("turning_pair/in_tangent_plane", "|Ft . n| / |Ft| [-]", 0.0,
                          std::abs(f.tangential.dot(c.s.n)) / mag, 1e-9));
  out.push_back(check_abs("turning_pair/direction", "angle between Ft and the turned Ft [rad]", 0.0,
                          std::acos(std::min(1.0, f.tangential.dot(expected_dir) / mag)), 1e-6));
  return out;
}

// The Coulomb limit of any law in this catalogue (docs/theory.md, the contact model): |Ft| <= mu Fn_elastic,
// the cap taken on the elastic normal force, whatever the normal damping adds or removes; and a contact
// that slid unloads elastically when the motion reverses (the history is reset to the capped force).
std::vector<CaseResult> coulomb(const AnyLaw& law) {
  std::vector<CaseResult> out;
  for (double vn : {0.05, -0.05}) {  // approaching: the damping adds to Fn; separating: it removes
    Contact c;
    c.p.mu = 0.3;
    c.p.beta = damping_ratio(0.5);
    c.s.overlap = 1.0e-5;
    c.s.vrel = c.s.vrel_damping = Vec3(2.0, 0, 0) + vn * c.s.n;
    const ContactForce f = std::visit([&](const auto& l) { return l.evaluate(c.p, c.s, c.h); }, law);
    const double fn_elastic = 4.0 / 3.0 * c.p.Estar * std::sqrt(c.s.Rstar) * std::pow(c.s.overlap, 1.5);
    out.push_back(check_rel(std::string("coulomb/cap_on_elastic_force/") + (vn > 0 ? "approaching" : "separating"),
                            "|Ft| / (mu Fn_elastic) [-] while sliding", 1.0, f.tangential.norm() / (c.p.mu * fn_elastic),
                            1e-12));
  }
  // Slide along +x by three times the elastic limit, then move back by one and by a half limit.
  Contact c;
  c.p.mu = 0.3;
  c.s.overlap = 1.0e-5;
  const double cap = c.p.mu * 4.0 / 3.0 * c.p.Estar * std::sqrt(c.s.Rstar) * std::pow(c.s.overlap, 1.5);
  const int m = 10;
  const double v = cap / (c.St(c.s.overlap) * m * c.s.dt);  // m steps at v span the elastic limit
  c.move(3 * m, v, c.s.overlap, law);
  const ContactForce half = c.move(m / 2, -v, c.s.overlap, law);
  const ContactForce back = c.move(m - m / 2, -v, c.s.overlap, law);
  out.push_back(check_abs("coulomb/unload_after_sliding/half", "Ft_x / (mu Fn) after half the elastic range back [-]",
                          -0.5, half.tangential.x() / cap, 1e-9));
  out.push_back(check_abs("coulomb/unload_after_sliding/full", "Ft_x / (mu Fn) after the elastic range back [-]", 0.0,
                          back.tangential.x() / cap, 1e-9));
  return out;
}

// The energy the law says a contact stores (ContactLaw::stored_energy, which the energy audit adds up)
// equals the work done on the contact along a reversible path: elastic (beta = 0) and sticking, the
// overlap loaded from 0 to d at zero tangential displacement, then, at fixed d, the displacement pushed
// from 0 to X. The work is the trapezoid sum of the law's own forces, so an energy that does not belong
// to the law's forces (a missing tangential term, a wrong factor) fails whatever the law.
std::vector<CaseResult> stored_energy(const AnyLaw& law) {
  Contact c;
  const double d = 2.0e-5, vt = 0.01;
  const int n = 4000, m = 100;
  auto evaluate = [&] { return std::visit([&](const auto& l) { return l.evaluate(c.p, c.s, c.h); }, law); };
  auto energy = [&] { return std::visit([&](const auto& l) { return l.stored_energy(c.p, c.s, c.h); }, law); };
  c.s.vrel = c.s.vrel_damping = Vec3::Zero();
  double normal_work = 0.0, before = 0.0;
  for (int k = 1; k <= n; ++k) {
    c.s.overlap = d * k / n;
    const double fn = evaluate().normal;
    normal_work += 0.5 * (before + fn) * (d / n);
    before = fn;
  }
  const double normal_energy = energy();
  double tangential_work = 0.0, ft_before = 0.0;
  c.s.vrel = c.s.vrel_damping = Vec3(vt, 0, 0);
  for (int k = 1; k <= m; ++k) {
    const double ft = evaluate().tangential.x();  // on i, which moves by +vt dt against j
    tangential_work -= 0.5 * (ft_before + ft) * vt * c.s.dt;
    ft_before = ft;
  }
  const double total = energy();
  return {check_rel("stored_energy/normal", "stored energy / work of Fn from 0 to d [-]", 1.0,
                    normal_energy / normal_work, 1e-6),
          check_rel("stored_energy/tangential", "(stored energy - normal part) / work of Ft at fixed d [-]", 1.0,
                    (total - normal_energy) / tangential_work, 1e-9)};
}

// What a law takes from each field of the contact state (contact_law.hpp, ContactState), evaluated directly
// with fields set apart, against the catalogue's own closed forms (docs/theory.md, the contact model):
// the damping from the predicted end-of-step velocity vrel_damping and not from the half-step vrel that
// moves the spring; a separating contact whose damping outweighs the elastic force keeps its tensile total
// normal force unless the law is told to clip it; the rolling moment from the relative spin without its
// twisting part along n.
std::vector<CaseResult> contact_state(const AnyLaw& law) {
  std::vector<CaseResult> out;
  auto evaluate = [](Contact& c, const AnyLaw& l) {
    return std::visit([&](const auto& x) { return x.evaluate(c.p, c.s, c.h); }, l);
  };
  const double beta = damping_ratio(0.5);
  {  // vrel = 0 (the spring does not move), vrel_damping approaching along n and sliding along x
    Contact c;
    c.p.beta = beta;
    c.s.overlap = 1.0e-5;
    c.s.vrel = Vec3::Zero();
    const double vn = 0.05, vt = 0.02;
    c.s.vrel_damping = Vec3(vt, 0, 0) + vn * c.s.n;
    const ContactForce f = evaluate(c, law);
    const double a = std::sqrt(c.s.Rstar * c.s.overlap);
    const double fn_elastic = 4.0 / 3.0 * c.p.Estar * a * c.s.overlap;
    const double Sn = 2.0 * c.p.Estar * a, St = 8.0 * c.p.Gstar * a;
    out.push_back(check_rel("contact_state/normal_damping_from_predicted_velocity",
                            "Fn [N] = Fn_elastic - 2 sqrt(5/6) beta sqrt(Sn m*) vn_damping", 
                            fn_elastic - 2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(Sn * c.s.mstar) * vn, f.normal, 1e-12));
    out.push_back(check_rel("contact_state/tangential_damping_from_predicted_velocity",
                            "Ft_x [N] = 2 sqrt(5/6) beta sqrt(St m*) vt_damping (no spring: vrel = 0)",
                            2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(St * c.s.mstar) * vt, f.tangential.x(), 1e-12));
  }
  {  // a barely touching contact separating fast: the damping outweighs the elastic force
    const double vn = -0.5;
    for (TensileDamping option : {TensileDamping::keep, TensileDamping::clip}) {
      Contact c;
      c.p.beta = beta;
      c.s.overlap = 1.0e-8;
      c.s.vrel = c.s.vrel_damping = vn * c.s.n;
      const ContactForce f = evaluate(c, with_tensile(law, option));
      const double a = std::sqrt(c.s.Rstar * c.s.overlap);
      const double total = 4.0 / 3.0 * c.p.Estar * a * c.s.overlap -
                           2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * c.p.Estar * a * c.s.mstar) * vn;
      const bool keep = option == TensileDamping::keep;
      out.push_back(keep ? check_rel("contact_state/tensile_kept", "Fn [N] = Fn_elastic + damping < 0 (tensile keep)",
                                     total, f.normal, 1e-12)
                         : check_abs("contact_state/tensile_clipped", "Fn [N] = max(0, Fn_elastic + damping) (tensile clip)",
                                     0.0, f.normal, 1e-30));
    }
  }
  {  // relative spin (3, 0, 5) rad/s with n along z: rolling (3, 0, 0), twisting 5 about n
    Contact c;
    c.p.mu_r = 0.1;
    c.s.overlap = 1.0e-5;
    c.s.vrel = c.s.vrel_damping = Vec3::Zero();
    c.s.wrel_damping = Vec3(3.0, 0.0, 5.0);
    const ContactForce f = evaluate(c, law);
    const double fn = 4.0 / 3.0 * c.p.Estar * std::sqrt(c.s.Rstar) * std::pow(c.s.overlap, 1.5);
    const double M = c.p.mu_r * c.s.Rstar * fn;
    out.push_back(check_rel("contact_state/rolling_moment", "M_x [N m] = -mu_r R* Fn (against the rolling along x)",
                            -M, f.rolling.x(), 1e-12));
    out.push_back(check_abs("contact_state/rolling_without_twist", "M_z / (mu_r R* Fn) [-] (the twist is not resisted)",
                            0.0, f.rolling.z() / M, 1e-12));
  }
  return out;
}

}  // namespace

std::vector<Group> law_groups() {
  return {
      {"tangential_history", "law-specific: Ft after the overlap changes at fixed tangential displacement, against "
                             "the closed form of the law's own history kind",
       tangential_history},
      {"turning_pair", "a stuck contact turned as a rigid body keeps its tangential force, turned with it",
       turning_pair},
      {"coulomb", "Coulomb cap on the elastic normal force whatever the damping; elastic unloading after sliding",
       coulomb},
      {"stored_energy", "the energy the law reports stored equals the work of its own forces on a reversible path",
       stored_energy},
      {"contact_state", "damping from the predicted velocity, a tensile normal force kept or clipped as asked, "
                        "rolling resistance without the twist",
       contact_state},
  };
}

}  // namespace dem::verification
