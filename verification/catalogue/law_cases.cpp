// Law-level checks: what a law's tangential history holds decides how its tangential force answers
// a change of the overlap while the contact sticks (contact_law.hpp, TangentialSpring). Each law is
// held to the closed form of its own kind, so the two Hertz-Mindlin laws pass different numbers here;
// the cases and the Mindlin-Deresiewicz reference are in docs/verification.md, law-specific cases.
// Each case runs on the law directly and again through a System (between two spheres, at a wall), the
// path a simulation takes: the closed forms hold the SIMD contact kernels as well as the law's parts.
#include <cmath>
#include <stdexcept>
#include <string>

#include "catalogue/catalogue.hpp"
#include "contact/registry.hpp"
#include "integrate/system.hpp"
#include "materials/materials.hpp"
#include "walls/walls.hpp"

namespace dem::verification {

namespace {

// One contact between aluminium spheres, evaluated along one of three paths:
//   direct:  the law's evaluate with a ContactState the case sets field by field;
//   pair:    two spheres of a System whose positions, velocities and spins the case prescribes each step
//            (both Motion::fixed), so the state reaches the law as in a simulation: the SIMD contact
//            kernels of the Hertz-Mindlin laws, the scalar pass of any other law;
//   wall:    one sphere against a plane wall of a System (the wall pass).
// On the system paths sphere i carries the whole relative motion (v_i = vrel - w_i x (R_i - overlap/2) n,
// w_i = wrel), placed so that the step's drift x += dt v lands it on the geometry the case asks for; the
// overlap and normal the system evaluated are written back into s (round-off of the positions), and the
// loads are read from the sphere's force and torque. A system cannot tell the half-step velocity from the
// predicted one of a prescribed sphere, so these paths need vrel == vrel_damping.
// The normal starts along z; the pair material defaults to elastic (e = 1, beta = 0) and non-sliding.
enum class Path { direct, pair, wall };
const char* path_prefix(Path path) { return path == Path::direct ? "" : path == Path::pair ? "in_pair/" : "at_wall/"; }

class Contact {
 public:
  PairParams p;
  ContactState s;

  Contact(const AnyLaw& law, Path path, PairMaterial pm = {1.0, 1e9, 0.0}) : law_(law), path_(path) {
    sys_.law = law;
    const int m = sys_.materials.add({"al", 7.0e10, 0.3, 2700});
    sys_.materials.set_pair_material(m, m, pm);
    const double r = path == Path::wall ? 0.005 : 0.01;  // R* = 0.005 m on every path
    sys_.particles.add(Vec3::Zero(), r, 2700.0, m);
    if (path == Path::wall)
      sys_.walls.push_back(make_plane("ceiling", Vec3(0, 0, 0.1), -Vec3::UnitZ(), m));  // apart until evaluated
    else
      sys_.particles.add(Vec3(0, 0, 0.1), r, 2700.0, m);
    for (Motion& q : sys_.particles.motion) q = Motion::fixed;
    sys_.settings.dt = 1e-7;
    sys_.initialise();
    p = path == Path::wall ? sys_.materials.wall_pair(m, m) : sys_.materials.pair(m, m);
    const Particles& q = sys_.particles;
    s.Rstar = path == Path::wall ? r : 1.0 / (1.0 / r + 1.0 / r);
    s.mstar = path == Path::wall ? q.mass[0] : 1.0 / (q.inv_mass[0] + q.inv_mass[1]);
    s.dt = sys_.settings.dt;
    s.n = Vec3::UnitZ();
  }
  Path path() const { return path_; }
  std::string name(const std::string& group, const std::string& what) const { return group + "/" + path_prefix(path_) + what; }
  // St = 8 G* sqrt(R* dn), from the catalogue's own formula (not the law's).
  double St(double overlap) const { return 8.0 * p.Gstar * std::sqrt(s.Rstar * overlap); }
  // Hertz: Fn = 4/3 E* sqrt(R*) dn^1.5.
  double hertz(double overlap) const { return 4.0 / 3.0 * p.Estar * std::sqrt(s.Rstar) * std::pow(overlap, 1.5); }

  // The law at state s, with the law of the constructor or `other` (e.g. another tensile option).
  ContactForce evaluate() { return evaluate(law_); }
  ContactForce evaluate(const AnyLaw& other) {
    if (path_ == Path::direct) return std::visit([&](const auto& l) { return l.evaluate(p, s, h_); }, other);
    if (s.vrel != s.vrel_damping)
      throw std::logic_error("a case on a system path asks for vrel != vrel_damping, which prescribed spheres cannot give");
    if (path_ == Path::wall && s.n != -sys_.walls[0].axis)
      throw std::logic_error("a case on the wall path turns the normal, which a plane wall cannot");
    sys_.law = other;
    Particles& q = sys_.particles;
    const double reach = path_ == Path::wall ? q.radius[0] : q.radius[0] + q.radius[1];
    if (path_ == Path::wall)
      sys_.walls[0].origin = (reach - s.overlap) * s.n;  // a plane through the touching point, facing -n
    else
      q.x[1] = (reach - s.overlap) * s.n;
    q.w[0] = s.wrel_damping;
    q.v[0] = s.vrel - s.wrel_damping.cross((q.radius[0] - 0.5 * s.overlap) * s.n);
    q.x[0] = -(s.dt * q.v[0]);  // the step's drift brings it back to the origin exactly
    sys_.step();
    if (path_ == Path::wall) {
      WallTouch t;
      touch(sys_.walls[0], q.x[0], q.radius[0], t);
      s.overlap = t.overlap;
      s.n = t.n;
    } else {
      const Vec3 d = q.x[1] - q.x[0];
      s.overlap = reach - d.norm();
      s.n = d / d.norm();
    }
    ContactForce f;
    f.normal = -q.f[0].dot(s.n);
    f.tangential = q.f[0] + f.normal * s.n;
    f.rolling = q.t[0] - ((q.radius[0] - 0.5 * s.overlap) * s.n).cross(f.tangential);
    return f;
  }

  // `steps` steps with tangential velocity vt along x while the overlap goes linearly to `overlap`.
  ContactForce move(int steps, double vt, double overlap) {
    const double vn = (overlap - s.overlap) / (steps * s.dt);  // > 0 approaching
    const double start = s.overlap;
    ContactForce f;
    for (int k = 1; k <= steps; ++k) {
      s.overlap = start + (overlap - start) * k / steps;
      s.vrel = s.vrel_damping = Vec3(vt, 0, 0) + vn * s.n;
      f = evaluate();
    }
    return f;
  }
  double stored_energy() const {
    return std::visit([&](const auto& l) { return l.stored_energy(p, s, h_); }, law_);
  }

 private:
  AnyLaw law_;
  Path path_;
  ContactHistory h_;  // the direct path's history (the system paths keep theirs in the system)
  System sys_;
};

constexpr Path all_paths[] = {Path::direct, Path::pair, Path::wall};

}  // namespace

// Stick at overlap d1 with tangential displacement xi, then, at fixed xi, load to d2 = 2.5 d1, unload to
// d3 = 0.4 d1, and take xi back to zero at d3. Forces in units of F1 = St(d1) xi:
//   total displacement:  sqrt(d2/d1), sqrt(d3/d1), 0        (Ft = St(dn) xi, path independent)
//   incremental force:   1,           1,           1 - sqrt(d3/d1)   (Ft keeps the St it was built with)
// On every path: evaluated directly, between two spheres of a system and at a wall.
std::vector<CaseResult> tangential_history_cases(const AnyLaw& law, TangentialSpring assumed) {
  std::vector<CaseResult> out;
  const bool total = assumed == TangentialSpring::total_displacement;
  const double d1 = 1.0e-5, d2 = 2.5e-5, d3 = 0.4e-5, vt = 0.01;
  const int n = 10;
  for (Path path : all_paths) {
    Contact c(law, path);
    c.s.overlap = d1;
    const double xi = n * vt * c.s.dt;
    const ContactForce f1 = c.move(n, vt, d1);
    const double F1 = c.St(d1) * xi;
    out.push_back(check_rel(c.name("tangential_history", "stick"), "Ft [N] = St(d1) xi", F1, -f1.tangential.x(), 1e-9));
    const ContactForce f2 = c.move(n, 0.0, d2);
    out.push_back(check_abs(c.name("tangential_history", "load_fixed_xi"), "Ft / (St(d1) xi) [-]",
                            total ? std::sqrt(d2 / d1) : 1.0, -f2.tangential.x() / F1, 1e-9));
    const ContactForce f3 = c.move(n, 0.0, d3);
    out.push_back(check_abs(c.name("tangential_history", "unload_fixed_xi"), "Ft / (St(d1) xi) [-]",
                            total ? std::sqrt(d3 / d1) : 1.0, -f3.tangential.x() / F1, 1e-9));
    const ContactForce f4 = c.move(n, -vt, d3);
    out.push_back(check_abs(c.name("tangential_history", "xi_back_to_zero"), "Ft / (St(d1) xi) [-]",
                            total ? 0.0 : 1.0 - std::sqrt(d3 / d1), -f4.tangential.x() / F1, 1e-9));
  }
  return out;
}

namespace {

std::vector<CaseResult> tangential_history(const AnyLaw& law) {
  return tangential_history_cases(law, tangential_spring(law));
}

// A stuck contact whose normal turns by 90 degrees about y in 1000 steps with no relative motion of the
// contact points (the pair turning as a rigid body): any law's tangential force must turn with the pair,
// keeping its magnitude and staying in the tangent plane. Directly and between two spheres of a system
// (a plane wall does not turn).
std::vector<CaseResult> turning_pair(const AnyLaw& law) {
  std::vector<CaseResult> out;
  for (Path path : {Path::direct, Path::pair}) {
    Contact c(law, path);
    c.s.overlap = 1.0e-5;
    const ContactForce f0 = c.move(10, 0.01, 1.0e-5);  // Ft along -x, normal along z
    const int steps = 1000;
    const double turn = 0.5 * pi;
    ContactForce f = f0;
    for (int k = 1; k <= steps; ++k) {
      const double a = turn * k / steps;
      c.s.n = Vec3(std::sin(a), 0, std::cos(a));  // z turned about y by a: x goes to (cos a, 0, -sin a)
      c.s.vrel = c.s.vrel_damping = Vec3::Zero();
      f = c.evaluate();
    }
    const Vec3 expected_dir = -Vec3(std::cos(turn), 0, -std::sin(turn));  // -x turned with the pair
    const double mag0 = f0.tangential.norm(), mag = f.tangential.norm();
    out.push_back(check_rel(c.name("turning_pair", "magnitude"), "|Ft| after the turn / before [-]", 1.0, mag / mag0, 1e-9));
    out.push_back(check_abs(c.name("turning_pair", "in_tangent_plane"), "|Ft . n| / |Ft| [-]", 0.0,
                            std::abs(f.tangential.dot(c.s.n)) / mag, 1e-9));
    out.push_back(check_abs(c.name("turning_pair", "direction"), "angle between Ft and the turned Ft [rad]", 0.0,
                            std::acos(std::min(1.0, f.tangential.dot(expected_dir) / mag)), 1e-6));
  }
  return out;
}

// The Coulomb limit of any law in this catalogue (docs/theory.md, the contact model): |Ft| <= mu Fn_elastic,
// the cap taken on the elastic normal force, whatever the normal damping adds or removes; and a contact
// that slid unloads elastically when the motion reverses (the history is reset to the capped force).
// On every path.
std::vector<CaseResult> coulomb(const AnyLaw& law) {
  std::vector<CaseResult> out;
  for (Path path : all_paths) {
    for (double vn : {0.05, -0.05}) {  // approaching: the damping adds to Fn; separating: it removes
      Contact c(law, path, {0.5, 0.3, 0.0});
      c.s.overlap = 1.0e-5;
      c.s.vrel = c.s.vrel_damping = Vec3(2.0, 0, 0) + vn * c.s.n;
      const ContactForce f = c.evaluate();
      out.push_back(check_rel(c.name("coulomb", std::string("cap_on_elastic_force/") + (vn > 0 ? "approaching" : "separating")),
                              "|Ft| / (mu Fn_elastic) [-] while sliding", 1.0,
                              f.tangential.norm() / (c.p.mu * c.hertz(c.s.overlap)), 1e-12));
    }
    // Slide along +x by three times the elastic limit, then move back by one and by a half limit.
    Contact c(law, path, {1.0, 0.3, 0.0});
    c.s.overlap = 1.0e-5;
    const double cap = c.p.mu * c.hertz(c.s.overlap);
    const int m = 10;
    const double v = cap / (c.St(c.s.overlap) * m * c.s.dt);  // m steps at v span the elastic limit
    c.move(3 * m, v, c.s.overlap);
    const ContactForce half = c.move(m / 2, -v, c.s.overlap);
    const ContactForce back = c.move(m - m / 2, -v, c.s.overlap);
    out.push_back(check_abs(c.name("coulomb", "unload_after_sliding/half"),
                            "Ft_x / (mu Fn) after half the elastic range back [-]", -0.5, half.tangential.x() / cap, 1e-9));
    out.push_back(check_abs(c.name("coulomb", "unload_after_sliding/full"), "Ft_x / (mu Fn) after the elastic range back [-]",
                            0.0, back.tangential.x() / cap, 1e-9));
  }
  return out;
}

// The energy the law says a contact stores (ContactLaw::stored_energy, which the energy audit adds up)
// equals the work done on the contact along a reversible path: elastic (beta = 0) and sticking, the
// overlap loaded from 0 to d at zero tangential displacement, then, at fixed d, the displacement pushed
// from 0 to X. The work is the trapezoid sum of the law's own forces, so an energy that does not belong
// to the law's forces (a missing tangential term, a wrong factor) fails whatever the law.
std::vector<CaseResult> stored_energy(const AnyLaw& law) {
  Contact c(law, Path::direct);
  const double d = 2.0e-5, vt = 0.01;
  const int n = 4000, m = 100;
  c.s.vrel = c.s.vrel_damping = Vec3::Zero();
  double normal_work = 0.0, before = 0.0;
  for (int k = 1; k <= n; ++k) {
    c.s.overlap = d * k / n;
    const double fn = c.evaluate().normal;
    normal_work += 0.5 * (before + fn) * (d / n);
    before = fn;
  }
  const double normal_energy = c.stored_energy();
  double tangential_work = 0.0, ft_before = 0.0;
  c.s.vrel = c.s.vrel_damping = Vec3(vt, 0, 0);
  for (int k = 1; k <= m; ++k) {
    const double ft = c.evaluate().tangential.x();  // on i, which moves by +vt dt against j
    tangential_work -= 0.5 * (ft_before + ft) * vt * c.s.dt;
    ft_before = ft;
  }
  const double total = c.stored_energy();
  return {check_rel("stored_energy/normal", "stored energy / work of Fn from 0 to d [-]", 1.0,
                    normal_energy / normal_work, 1e-6),
          check_rel("stored_energy/tangential", "(stored energy - normal part) / work of Ft at fixed d [-]", 1.0,
                    (total - normal_energy) / tangential_work, 1e-9)};
}

// What a law takes from each field of the contact state (contact_law.hpp, ContactState), against the
// catalogue's own closed forms (docs/theory.md, the contact model): the damping from the predicted
// end-of-step velocity vrel_damping and not from the half-step vrel that moves the spring (evaluated
// directly, with the two set apart; on the system paths, where they are one velocity, the first step of a
// fresh contact: the damping plus one step of the spring, -St vt dt); a separating contact whose damping
// outweighs the elastic force keeps its tensile total normal force unless the law is told to clip it; the
// rolling moment from the relative spin without its twisting part along n.
std::vector<CaseResult> contact_state(const AnyLaw& law) {
  std::vector<CaseResult> out;
  const double c56 = 2.0 * std::sqrt(5.0 / 6.0);
  for (Path path : all_paths) {
    {  // approaching along n and sliding along x; directly, vrel = 0 (the spring does not move)
      Contact c(law, path, {0.5, 1e9, 0.0});
      c.s.overlap = 1.0e-5;
      const double vn = 0.05, vt = 0.02;
      c.s.vrel_damping = Vec3(vt, 0, 0) + vn * c.s.n;
      c.s.vrel = path == Path::direct ? Vec3::Zero() : c.s.vrel_damping;
      const ContactForce f = c.evaluate();
      const double a = std::sqrt(c.s.Rstar * c.s.overlap);
      const double Sn = 2.0 * c.p.Estar * a, St = 8.0 * c.p.Gstar * a, beta = c.p.beta;
      const double spring = path == Path::direct ? 0.0 : -St * vt * c.s.dt;
      const bool direct = path == Path::direct;
      out.push_back(check_rel(c.name("contact_state", direct ? "normal_damping_from_predicted_velocity" : "normal_damping"),
                              "Fn [N] = Fn_elastic - 2 sqrt(5/6) beta sqrt(Sn m*) vn_damping",
                              c.hertz(c.s.overlap) - c56 * beta * std::sqrt(Sn * c.s.mstar) * vn, f.normal, 1e-12));
      out.push_back(check_rel(c.name("contact_state", direct ? "tangential_damping_from_predicted_velocity"
                                                             : "tangential_damping_and_first_spring_step"),
                              direct ? "Ft_x [N] = 2 sqrt(5/6) beta sqrt(St m*) vt_damping (no spring: vrel = 0)"
                                     : "Ft_x [N] = -St vt dt + 2 sqrt(5/6) beta sqrt(St m*) vt (a fresh contact)",
                              spring + c56 * beta * std::sqrt(St * c.s.mstar) * vt, f.tangential.x(), 1e-12));
    }
    // A barely touching contact separating fast: the damping outweighs the elastic force.
    for (TensileDamping option : {TensileDamping::keep, TensileDamping::clip}) {
      const double vn = -0.5;
      Contact c(law, path, {0.5, 1e9, 0.0});
      c.s.overlap = 1.0e-8;
      c.s.vrel = c.s.vrel_damping = vn * c.s.n;
      const ContactForce f = c.evaluate(with_tensile(law, option));
      const double a = std::sqrt(c.s.Rstar * c.s.overlap);
      const double total = c.hertz(c.s.overlap) - c56 * c.p.beta * std::sqrt(2.0 * c.p.Estar * a * c.s.mstar) * vn;
      const bool keep = option == TensileDamping::keep;
      out.push_back(keep ? check_rel(c.name("contact_state", "tensile_kept"), "Fn [N] = Fn_elastic + damping < 0 (tensile keep)",
                                     total, f.normal, 1e-12)
                         : check_abs(c.name("contact_state", "tensile_clipped"),
                                     "Fn [N] = max(0, Fn_elastic + damping) (tensile clip)", 0.0, f.normal, 1e-30));
    }
    {  // relative spin (3, 0, 5) rad/s with n along z: rolling (3, 0, 0), twisting 5 about n
      Contact c(law, path, {1.0, 1e9, 0.1});
      c.s.overlap = 1.0e-5;
      c.s.vrel = c.s.vrel_damping = Vec3::Zero();
      c.s.wrel_damping = Vec3(3.0, 0.0, 5.0);
      const ContactForce f = c.evaluate();
      const double M = c.p.mu_r * c.s.Rstar * c.hertz(c.s.overlap);
      out.push_back(check_rel(c.name("contact_state", "rolling_moment"), "M_x [N m] = -mu_r R* Fn (against the rolling along x)",
                              -M, f.rolling.x(), 1e-12));
      out.push_back(check_abs(c.name("contact_state", "rolling_without_twist"),
                              "M_z / (mu_r R* Fn) [-] (the twist is not resisted)", 0.0, f.rolling.z() / M, 1e-12));
    }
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
