// Contact-law checks: static Hertz closed forms, material mixing, and the Chung & Ooi (2011) impact
// benchmarks (Granular Matter 13:643-656), with the setups and expected values in docs/verification.md.
#include <cmath>
#include <string>

#include "catalogue/catalogue.hpp"
#include "contact/hertz_closed_form.hpp"
#include "experiments/impact.hpp"
#include "materials/materials.hpp"

namespace dem::verification {

namespace {

struct Mat {
  const char* name;
  double E, nu, rho;
};
// Chung & Ooi 2011, Table 1.
constexpr Mat glass{"glass", 4.8e10, 0.20, 2800}, limestone{"limestone", 2.0e10, 0.25, 2500},
    al_alloy{"al_alloy", 7.0e10, 0.30, 2699}, mg_alloy{"mg_alloy", 4.0e10, 0.35, 1800},
    al_oxide{"al_oxide", 3.8e11, 0.23, 4000}, cast_iron{"cast_iron", 1.0e11, 0.25, 7000},
    al_alloy_33{"al_alloy", 7.0e10, 0.33, 2700}, steel{"steel", 2.08e11, 0.30, 7850},
    polyethylene{"polyethylene", 1.0e9, 0.40, 1400}, nylon{"nylon", 2.5e9, 0.40, 1000},
    copper{"copper", 1.2e11, 0.35, 8900};

ImpactBody body(const Mat& m, double R, const Vec3& x, const Vec3& v, const Vec3& w = Vec3::Zero()) {
  ImpactBody b;
  b.radius = R;
  b.density = m.rho;
  b.young_modulus = m.E;
  b.poisson_ratio = m.nu;
  b.position = x;
  b.velocity = v;
  b.spin = w;
  return b;
}

// A sphere of material m just above the plane z = 0 with velocity v and spin w.
ImpactSetup on_wall(const Mat& m, double R, const Vec3& v, double e, double mu, const Vec3& w = Vec3::Zero()) {
  ImpactSetup s;
  s.wall = true;
  s.body1 = body(m, R, Vec3(0, 0, R * 1.0001), v, w);
  s.restitution = e;
  s.friction = mu;
  return s;
}

// Two spheres on the z axis, body 1 above body 2, just apart.
ImpactSetup two_spheres(const Mat& m1, double R1, const Vec3& v1, const Vec3& w1, const Mat& m2, double R2,
                        const Vec3& v2, const Vec3& w2, double e, double mu) {
  ImpactSetup s;
  s.wall = false;
  const double gap = 1e-4 * std::min(R1, R2);
  s.body1 = body(m1, R1, Vec3(0, 0, R1 + gap), v1, w1);
  s.body2 = body(m2, R2, Vec3(0, 0, -R2), v2, w2);
  s.restitution = e;
  s.friction = mu;
  return s;
}

double deg(double rad) { return rad * 180.0 / pi; }

std::vector<CaseResult> hertz_static(const AnyLaw& law) {
  std::vector<CaseResult> out;
  // A mixed pair of two materials at a fixed overlap; the law is evaluated directly.
  Material a{"a", 7.0e10, 0.3, 2700}, b{"b", 2.0e11, 0.25, 7800};
  MaterialTable t;
  const int ia = t.add(a), ib = t.add(b);
  t.set_pair_material(ia, ib, {0.5, 0.4});
  t.finalise();
  const PairParams& p = t.pair(ia, ib);
  ContactState s;
  s.overlap = 2.0e-5;
  s.n = Vec3(1, 2, 2) / 3.0;
  s.Rstar = 1.0 / (1.0 / 0.01 + 1.0 / 0.004);
  s.mstar = 0.003;
  s.dt = 1e-7;
  const double Fn = 4.0 / 3.0 * p.Estar * std::sqrt(s.Rstar) * std::pow(s.overlap, 1.5);
  const double Sn = 2.0 * p.Estar * std::sqrt(s.Rstar * s.overlap);
  const double St = 8.0 * p.Gstar * std::sqrt(s.Rstar * s.overlap);
  std::visit(
      [&](const auto& l) {
        // Static: no relative velocity.
        ContactHistory h;
        s.vrel = s.vrel_damping = Vec3::Zero();
        const ContactForce f0 = l.evaluate(p, s, h);
        out.push_back(check_rel("hertz_static/normal_force", "Fn [N]", Fn, f0.normal, 1e-12));
        // Sn from the normal damping it sets: Fd = 2 sqrt(5/6) |beta| sqrt(Sn m*) vn.
        ContactHistory h1;
        s.vrel = s.vrel_damping = s.n * 0.01;
        const ContactForce f1 = l.evaluate(p, s, h1);
        const double c = (f1.normal - f0.normal) / 0.01;
        const double Sn_meas = std::pow(c / (-2.0 * sqrt_5_6 * p.beta), 2) / s.mstar;
        out.push_back(check_rel("hertz_static/normal_stiffness", "Sn [N/m] (from the damping it sets)", Sn, Sn_meas,
                                1e-12));
        // St from one step of tangential motion without damping or sliding: Ft = -St vt dt.
        PairParams elastic = p;
        elastic.beta = 0.0;
        elastic.mu = 1e9;
        ContactHistory h2;
        const Vec3 tdir = Vec3(2, -2, 1) / 3.0;  // unit, normal to n
        s.vrel = s.vrel_damping = tdir * 0.02;
        const ContactForce f2 = l.evaluate(elastic, s, h2);
        const double St_meas = -f2.tangential.dot(tdir) / (0.02 * s.dt);
        out.push_back(check_rel("hertz_static/tangential_stiffness", "St [N/m]", St, St_meas, 1e-12));
        // The tangential damping coefficient 2 sqrt(5/6) |beta| sqrt(St m*), from one damped step (no sliding).
        PairParams damped = p;
        damped.mu = 1e9;
        ContactHistory h3;
        const ContactForce f3 = l.evaluate(damped, s, h3);
        const double ct = (-f3.tangential.dot(tdir) - St * 0.02 * s.dt) / 0.02;
        out.push_back(check_rel("hertz_static/tangential_damping", "c_t [N s/m] = 2 sqrt(5/6) |beta| sqrt(St m*)",
                                2.0 * sqrt_5_6 * std::abs(p.beta) * std::sqrt(St * s.mstar), ct, 1e-9));
      },
      law);
  // G* against a hand value (E 7e10/nu 0.3 with E 2e11/nu 0.25):
  // G1 = 7e10/2.6, G2 = 2e11/2.5 = 8e10; G* = 1/(1.7/G1 + 1.75/G2) = 1.1762234824616676e10 Pa.
  out.push_back(check_rel("mixing/shear_modulus", "G* [Pa]", 1.1762234824616676e10, mixed_shear(a, b), 1e-12));
  // E* = 1/(0.91/7e10 + 0.9375/2e11) = 5.653710247349823e10 Pa.
  out.push_back(check_rel("mixing/young_modulus", "E* [Pa]", 5.653710247349823e10, mixed_young(a, b), 1e-12));
  // Rayleigh time of R = 2 mm with the paper's material (rho 1800, G 2.88e6, nu 0.3):
  // pi 0.002 sqrt(1800/2.88e6) / (0.1631 0.3 + 0.8766) = 1.69719e-4 s (so the paper's dt = 1e-5 s is 5.9 % of it).
  Material soil{"soil", 2.0 * 2.88e6 * 1.3, 0.3, 1800};
  out.push_back(check_rel("mixing/rayleigh_time_paper", "T_R [s] at R = 2 mm", 1.69719e-4, rayleigh_time(soil, 0.002),
                          1e-4));
  return out;
}

void push_impact(std::vector<CaseResult>& out, const std::string& name, const ImpactResult& r, double F, double d,
                 double tc, double tol) {
  out.push_back(check_rel(name + "/max_force", "Fmax [N]", F, r.max_normal_force_N, tol));
  out.push_back(check_rel(name + "/max_overlap", "delta_max [m]", d, r.max_overlap_m, tol));
  out.push_back(check_rel(name + "/duration", "t_c [s]", tc, r.contact_duration_s, tol));
}

std::vector<CaseResult> chung_ooi_1(const ImpactRunner& run) {
  std::vector<CaseResult> out;
  struct Row {
    Mat m;
    double F, d, tc;
  };
  for (const Row& row : {Row{glass, 10.697e3, 274.11e-6, 40.339e-6}, Row{limestone, 7.108e3, 368.30e-6, 54.200e-6}}) {
    ImpactSetup s = two_spheres(row.m, 0.010, Vec3(0, 0, -10), Vec3::Zero(), row.m, 0.010, Vec3(0, 0, 10),
                                Vec3::Zero(), 1.0, 0.35);
    s.steps_per_contact = 400;
    const ImpactResult r = run(s);
    const std::string name = std::string("chung_ooi_1/") + row.m.name;
    push_impact(out, name, r, row.F, row.d, row.tc, 5e-3);
    out.push_back(check_abs(name + "/restitution", "e_out [-]", 1.0, r.restitution_normal, 1e-3));
  }
  return out;
}

std::vector<CaseResult> chung_ooi_2(const ImpactRunner& run) {
  std::vector<CaseResult> out;
  struct Row {
    Mat m;
    double F, d, tc;
  };
  for (const Row& row : {Row{al_alloy, 11.370e3, 49.717e-6, 731.65e-6}, Row{mg_alloy, 7.233e3, 52.123e-6, 767.06e-6}}) {
    ImpactSetup s = on_wall(row.m, 0.10, Vec3(0, 0, -0.2), 1.0, 0.0);
    s.steps_per_contact = 400;
    const ImpactResult r = run(s);
    push_impact(out, std::string("chung_ooi_2/") + row.m.name, r, row.F, row.d, row.tc, 5e-3);
  }
  return out;
}

std::vector<CaseResult> chung_ooi_3(const ImpactRunner& run) {
  std::vector<CaseResult> out;
  for (const Mat& m : {al_oxide, cast_iron}) {
    for (double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      ImpactSetup s = on_wall(m, 0.0025, Vec3(0, 0, -3.9), e, 0.0);
      s.steps_per_contact = 81;  // of the elastic contact time (the damped contacts last a little longer)
      const ImpactResult r = run(s);
      const std::string name = std::string("chung_ooi_3/") + m.name + "/e=" + std::to_string(e).substr(0, 3);
      out.push_back(check_abs(name, "e_out [-] (tensile damping kept)", e, r.restitution_normal, 2e-3));
      out.push_back(at_least(name + "/steps", "steps per contact", 80.0, r.steps_per_contact));
    }
  }
  // With the total normal force clipped at zero the achieved restitution is higher (docs/theory.md, the contact model).
  for (auto [e, achieved] : {std::pair{0.2, 0.3249}, std::pair{0.5, 0.5503}, std::pair{0.8, 0.8081}}) {
    ImpactSetup s = on_wall(al_oxide, 0.0025, Vec3(0, 0, -3.9), e, 0.0);
    s.tensile = TensileDamping::clip;
    s.steps_per_contact = 400;
    const ImpactResult r = run(s);
    out.push_back(check_abs("chung_ooi_3/clipped/e=" + std::to_string(e).substr(0, 3), "e_out [-] (tensile damping clipped)",
                            achieved, r.restitution_normal, 2e-3));
  }
  return out;
}

std::vector<CaseResult> chung_ooi_4(const ImpactRunner& run) {
  std::vector<CaseResult> out;
  const double v = 3.9, e = 0.98, mu = 0.092, R = 0.0025;
  for (const Mat& m : {al_oxide, al_alloy_33}) {
    for (double theta_deg : {40.0, 50.0, 60.0, 70.0, 80.0}) {
      const double th = theta_deg * pi / 180.0;
      ImpactSetup s = on_wall(m, R, Vec3(v * std::sin(th), 0, -v * std::cos(th)), e, mu);
      const ImpactResult r = run(s);
      const std::string name = std::string("chung_ooi_4/") + m.name + "/theta=" + std::to_string(int(theta_deg));
      // Sliding throughout (tan theta >= 3.5 mu (1 + e)): rigid-body impulse relations.
      const double et = 1.0 - mu * (1.0 + e) / std::tan(th);
      const double spin = 2.5 * mu * (1.0 + e) * v * std::cos(th) / R;  // about +y for motion along +x
      const double phi = deg(std::atan((std::tan(th) - 3.5 * mu * (1.0 + e)) / e));
      out.push_back(check_rel(name + "/tangential_restitution", "e_t [-]", et, r.restitution_tangential, 1e-2));
      out.push_back(check_rel(name + "/rebound_spin", "omega_y' [rad/s]", spin, r.rebound_spin.y(), 1e-2));
      out.push_back(check_abs(name + "/rebound_angle", "phi' [deg]", phi, r.rebound_angle_deg, 0.5));
    }
  }
  return out;
}

std::vector<CaseResult> chung_ooi_5(const ImpactRunner& run) {
  std::vector<CaseResult> out;
  const double vn = 5.0, mu = 0.3, R = 1e-5;
  for (const Mat& m : {steel, polyethylene}) {
    for (double vt : {15.0, 25.0, 40.0}) {  // vt/vn > 3.5 mu (1 + e) = 2.1: sliding
      ImpactSetup s = on_wall(m, R, Vec3(vt, 0, -vn), 1.0, mu);
      const ImpactResult r = run(s);
      const double Omega = R * r.rebound_spin.y() / (mu * vn);  // Chung & Ooi write -R w'/(mu vn) in their axes
      out.push_back(check_rel(std::string("chung_ooi_5/") + m.name + "/vt=" + std::to_string(int(vt)),
                              "R omega'/(mu vn) [-]", 5.0, Omega, 2e-2));
    }
  }
  return out;
}

std::vector<CaseResult> chung_ooi_6(const ImpactRunner& run) {
  std::vector<CaseResult> out;
  for (const Mat& m : {al_alloy_33, nylon}) {
    for (double w0 : {5.0, 10.0, 20.0, 50.0}) {
      ImpactSetup s = on_wall(m, 0.10, Vec3(0, 0, -0.2), 0.5, 0.4, Vec3(0, w0, 0));
      const ImpactResult r = run(s);
      out.push_back(check_abs(std::string("chung_ooi_6/") + m.name + "/w0=" + std::to_string(int(w0)),
                              "beta = -v_ct'/v_ct [-]", 4.2 / w0 - 1.0, r.restitution_contact_tangential, 0.02));
    }
  }
  return out;
}

std::vector<CaseResult> chung_ooi_7(const ImpactRunner& run) {
  std::vector<CaseResult> out;
  for (const Mat& m : {al_alloy_33, copper}) {
    for (double w0 : {1.0, 10.0}) {
      // Equal spheres spinning in opposite senses: their contact points move together, so no friction acts.
      ImpactSetup s = two_spheres(m, 0.10, Vec3(0, 0, -0.2), Vec3(0, w0, 0), m, 0.10, Vec3(0, 0, 0.2),
                                  Vec3(0, -w0, 0), 0.5, 0.4);
      const ImpactResult r = run(s);
      const std::string name = std::string("chung_ooi_7/") + m.name + "/w0=" + std::to_string(int(w0));
      out.push_back(check_rel(name + "/spin1", "omega_1' [rad/s]", w0, r.rebound_spin.y(), 1e-9));
      out.push_back(check_rel(name + "/spin2", "omega_2' [rad/s]", -w0, r.body2_rebound_spin.y(), 1e-9));
      const double vt = std::hypot(r.rebound_velocity.x(), r.rebound_velocity.y());
      out.push_back(check_abs(name + "/tangential_velocity", "|vt'| / 0.4 m/s [-]", 0.0, vt / 0.4, 1e-9));
    }
  }
  return out;
}

std::vector<CaseResult> chung_ooi_8(const ImpactRunner& run) {
  std::vector<CaseResult> out;
  for (const Mat& m : {al_alloy_33, nylon}) {
    for (double w0 : {5.0, 10.0, 20.0, 50.0}) {
      // A spinning R = 0.1 sphere onto a resting R = 0.5 sphere of the same material (125 times heavier).
      // For two free spheres the contact-point slip changes by 3.5 mu (1+e) vn, as on a wall: beta = X - 1.
      ImpactSetup s = two_spheres(m, 0.10, Vec3(0, 0, -0.2), Vec3(0, w0, 0), m, 0.50, Vec3::Zero(), Vec3::Zero(),
                                  0.5, 0.4);
      const ImpactResult r = run(s);
      out.push_back(check_abs(std::string("chung_ooi_8/") + m.name + "/w0=" + std::to_string(int(w0)),
                              "beta = -v_ct'/v_ct [-]", 4.2 / w0 - 1.0, r.restitution_contact_tangential, 0.02));
    }
  }
  return out;
}

// A group of two-body impacts: run by this code with the law given, or by any impact runner (a peer).
Group impact_group(std::string name, std::string description, std::vector<CaseResult> (*cases)(const ImpactRunner&)) {
  Group g;
  g.name = std::move(name);
  g.description = std::move(description);
  g.run = [cases](const AnyLaw& law) { return cases([&](const ImpactSetup& s) { return run_impact(s, law); }); };
  g.run_impacts = cases;
  return g;
}

}  // namespace

std::vector<Group> contact_groups() {
  return {
      {"hertz_static", "Hertz force and stiffnesses, E*/G* mixing, Rayleigh time (closed forms)", hertz_static},
      impact_group("chung_ooi_1", "C&O test 1: equal spheres head-on, elastic", chung_ooi_1),
      impact_group("chung_ooi_2", "C&O test 2: sphere on a rigid plane, elastic", chung_ooi_2),
      impact_group("chung_ooi_3", "C&O test 3: restitution sweep on a plane; clipped tensile damping", chung_ooi_3),
      impact_group("chung_ooi_4", "C&O test 4: oblique impact, sliding regime", chung_ooi_4),
      impact_group("chung_ooi_5", "C&O test 5: oblique impact, vt swept, sliding regime", chung_ooi_5),
      impact_group("chung_ooi_6", "C&O test 6: spinning sphere on a plane", chung_ooi_6),
      impact_group("chung_ooi_7", "C&O test 7: counter-spinning equal spheres", chung_ooi_7),
      impact_group("chung_ooi_8", "C&O test 8: spinning small sphere on a heavy large one", chung_ooi_8),
  };
}

}  // namespace dem::verification
