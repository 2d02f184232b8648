#include "peers/peers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/text.hpp"
#include "materials/materials.hpp"

namespace dem::verification::peers {

namespace fs = std::filesystem;

namespace {

std::string num(double v) { return formatted("%.17g", v); }

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Both bodies of a catalogue impact are of one material (checked); the peers get its constants.
struct Constants {
  double E, nu, e, mu;
};
Constants constants(const ImpactSetup& s) {
  const ImpactBody& a = s.body1;
  if (!s.wall && (s.body2.young_modulus != a.young_modulus || s.body2.poisson_ratio != a.poisson_ratio))
    throw std::invalid_argument("peer decks take one material; the two bodies differ");
  return {a.young_modulus, a.poisson_ratio, s.restitution, s.friction};
}

// The data file (LAMMPS format, read by both peers): atom type 1 the bodies, type 2 the wall's material.
std::string data_file(const ImpactSetup& s, double half_box) {
  const int n = s.wall ? 1 : 2;
  std::ostringstream o;
  o << "two-body impact of the shearbox verification catalogue\n\n" << n << " atoms\n2 atom types\n\n";
  for (const char* axis : {"x", "y", "z"})
    o << num(-half_box) << " " << num(half_box) << " " << axis << "lo " << axis << "hi\n";
  o << "\nAtoms # sphere\n\n";
  auto atom = [&](int id, const ImpactBody& b) {
    o << id << " 1 " << num(2.0 * b.radius) << " " << num(b.density) << " " << num(b.position.x()) << " "
      << num(b.position.y()) << " " << num(b.position.z()) << "\n";
  };
  atom(1, s.body1);
  if (!s.wall) atom(2, s.body2);
  o << "\nVelocities\n\n";
  auto velocity = [&](int id, const ImpactBody& b) {
    o << id << " " << num(b.velocity.x()) << " " << num(b.velocity.y()) << " " << num(b.velocity.z()) << " "
      << num(b.spin.x()) << " " << num(b.spin.y()) << " " << num(b.spin.z()) << "\n";
  };
  velocity(1, s.body1);
  if (!s.wall) velocity(2, s.body2);
  return o.str();
}

const char* dump_columns = "id x y z vx vy vz omegax omegay omegaz fx fy fz";

// LAMMPS (pair_style granular): Hertz with material constants, Mindlin no-slip tangential stiffness
// (kt = 8 G* a from E and nu), Tsuji damping (LAMMPS takes e and maps it through Tsuji's fit alpha(e)),
// tangential damping xgammat = sqrt(4 G*/E*) times the normal one (EDEM's ratio sqrt(St/Sn)).
// A wall: LAMMPS mixes E* = E_wall / (2 (1 - nu)) for a wall (measured, docs/verification.md), so the wall
// gets E_wall = 2 (1 - nu) E / (1 - nu^2), which makes its E* the rigid-wall value E / (1 - nu^2).
std::string lammps_deck(const ImpactSetup& s, double dt, std::uint64_t steps, double skin) {
  const Constants c = constants(s);
  const double xgammat = std::sqrt(4.0 * (1.0 - c.nu * c.nu) / (2.0 * (1.0 + c.nu) * (2.0 - c.nu)));
  const std::string clip = s.tensile == TensileDamping::clip ? " limit_damping" : "";
  auto model = [&](double E) {
    return "hertz/material " + num(E) + " " + num(c.e) + " " + num(c.nu) + " tangential mindlin NULL " + num(xgammat) +
           " " + num(c.mu) + " damping tsuji" + clip;
  };
  std::ostringstream o;
  o << "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
    << "read_data impact.data\npair_style granular\npair_coeff * * " << model(c.E) << "\n";
  if (s.wall)
    o << "fix wall all wall/gran granular " << model(2.0 * (1.0 - c.nu) * c.E / (1.0 - c.nu * c.nu))
      << " zplane 0.0 NULL\n";
  o << "fix integrate all nve/sphere\ntimestep " << num(dt) << "\nneighbor " << num(skin) << " bin\n"
    << "neigh_modify delay 0 every 1 check yes\ndump d all custom 1 trajectory.txt " << dump_columns << "\n"
    << "dump_modify d sort id format float %.17g\nrun " << steps << "\n";
  return o.str();
}

// LIGGGHTS (pair_style gran model hertz tangential history): the EDEM Hertz-Mindlin form with
// restitution, friction and the material constants per atom type. A wall is a mesh-free primitive of
// atom type 2 whose Young's modulus is 1e9 times the body's (rigid to 1e-9).
std::string liggghts_deck(const ImpactSetup& s, double dt, std::uint64_t steps, double skin) {
  const Constants c = constants(s);
  std::ostringstream o;
  o << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
    << "units si\nhard_particles yes\nread_data impact.data\nneighbor " << num(skin) << " bin\nneigh_modify delay 0\n"
    << "fix m1 all property/global youngsModulus peratomtype " << num(c.E) << " " << num(1e9 * c.E) << "\n"
    << "fix m2 all property/global poissonsRatio peratomtype " << num(c.nu) << " " << num(c.nu) << "\n"
    << "fix m3 all property/global coefficientRestitution peratomtypepair 2 " << num(c.e) << " " << num(c.e) << " "
    << num(c.e) << " " << num(c.e) << "\n"
    << "fix m4 all property/global coefficientFriction peratomtypepair 2 " << num(c.mu) << " " << num(c.mu) << " "
    << num(c.mu) << " " << num(c.mu) << "\n"
    << "pair_style gran model hertz tangential history\npair_coeff * *\ntimestep " << num(dt) << "\n";
  if (s.wall) o << "fix wall all wall/gran model hertz tangential history primitive type 2 zplane 0.0\n";
  std::string format = "%d";
  for (int k = 0; k < 12; ++k) format += " %.17g";
  o << "fix integrate all nve/sphere\ndump d all custom 1 trajectory.txt " << dump_columns << "\n"
    << "dump_modify d sort id format \"" << format << "\"\nrun " << steps << "\n";
  return o.str();
}

// The frames of a dump with the columns above, one per step (time = step * dt).
std::vector<ImpactFrame> read_dump(const fs::path& path, double dt, bool wall) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("no trajectory " + path.string());
  std::vector<ImpactFrame> frames;
  std::string line;
  long step = -1;
  std::size_t atoms = 0;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      std::getline(in, line);
      step = std::stol(line);
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      std::getline(in, line);
      atoms = std::stoul(line);
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      ImpactFrame f;
      f.time = static_cast<double>(step) * dt;
      for (std::size_t a = 0; a < atoms && std::getline(in, line); ++a) {
        std::istringstream row(line);
        int id = 0;
        double v[12];
        row >> id;
        for (double& x : v) row >> x;
        if (!row) throw std::runtime_error("unreadable trajectory line: " + line);
        const Vec3 x(v[0], v[1], v[2]), vel(v[3], v[4], v[5]), w(v[6], v[7], v[8]), force(v[9], v[10], v[11]);
        if (id == 1) {
          f.x1 = x, f.v1 = vel, f.w1 = w, f.force1 = force;
        } else if (id == 2 && !wall) {
          f.x2 = x, f.v2 = vel, f.w2 = w;
        }
      }
      frames.push_back(f);
    }
  }
  return frames;
}

ImpactResult not_measured() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ImpactResult r;
  r.contact_duration_s = r.max_overlap_m = r.max_normal_force_N = r.restitution_normal = nan;
  r.restitution_tangential = r.restitution_contact_tangential = r.rebound_angle_deg = r.steps_per_contact = nan;
  r.rebound_spin = r.body2_rebound_spin = r.rebound_velocity = Vec3::Constant(nan);
  r.energy_before_J = r.energy_after_J = nan;
  return r;
}

}  // namespace

const std::vector<std::string>& peer_names() {
  static const std::vector<std::string> names{"liggghts", "lammps"};
  return names;
}

std::string find_executable(const std::string& peer) {
  const std::string exe = peer == "lammps" ? "lmp" : peer;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / exe;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  return {};
}

PeerRunner::PeerRunner(std::string peer, std::string exe, std::string workdir)
    : peer_(std::move(peer)), exe_(std::move(exe)), workdir_(std::move(workdir)) {}

ImpactResult PeerRunner::operator()(const ImpactSetup& s) {
  const fs::path dir = fs::path(workdir_) / formatted("impact-%03d", ++count_);
  try {
    const ImpactResult plan = plan_impact(s);
    // Steps: the flight to contact and four Hertz contact times (a damped contact lasts a little longer).
    const Vec3 v = s.wall ? s.body1.velocity : Vec3(s.body1.velocity - s.body2.velocity);
    const double gap = s.wall ? s.body1.position.z() - s.body1.radius
                              : (s.body2.position - s.body1.position).norm() - s.body1.radius - s.body2.radius;
    const double speed = v.norm();
    const auto steps = static_cast<std::uint64_t>(std::ceil((gap / speed + 4.0 * plan.hertz_duration_s) / plan.dt)) + 100;
    const double rmax = s.wall ? s.body1.radius : std::max(s.body1.radius, s.body2.radius);
    double reach = s.body1.position.cwiseAbs().maxCoeff() + s.body1.radius;
    if (!s.wall) reach = std::max(reach, s.body2.position.cwiseAbs().maxCoeff() + s.body2.radius);
    const double vmax = std::max(s.body1.velocity.norm(), s.wall ? 0.0 : s.body2.velocity.norm());
    const double half_box = 1.5 * (reach + vmax * steps * plan.dt + rmax);
    const double skin = 0.5 * (s.wall ? s.body1.radius : std::min(s.body1.radius, s.body2.radius));
    fs::create_directories(dir);
    std::ofstream(dir / "impact.data") << data_file(s, half_box);
    std::ofstream(dir / "in.deck") << (peer_ == "lammps" ? lammps_deck(s, plan.dt, steps, skin)
                                                          : liggghts_deck(s, plan.dt, steps, skin));
    const std::string cmd = "cd " + shell_quoted(dir.string()) + " && OMP_NUM_THREADS=1 " + shell_quoted(exe_) +
                            " -in in.deck -log none -echo none > output.txt 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      std::ifstream out(dir / "output.txt");
      std::string last, line;
      while (std::getline(out, line))
        if (!line.empty()) last = line;
      throw std::runtime_error(peer_ + " failed: " + last);
    }
    const std::vector<ImpactFrame> frames = read_dump(dir / "trajectory.txt", plan.dt, s.wall);
    if (frames.empty()) throw std::runtime_error("the trajectory has no frames");
    ImpactMeter meter(s, plan, impact_inertia(s), frames.front());
    for (std::size_t k = 1; k < frames.size(); ++k)
      if (meter.add(frames[k])) break;
    return meter.result();
  } catch (const std::exception& e) {
    errors_.push_back(dir.filename().string() + ": " + e.what());
    return not_measured();
  }
}

// The differences by design, by case-name prefix (the first match wins), with what was measured to
// establish them (docs/verification.md, peer codes).
std::string design_note(const std::string& peer, const std::string& case_name) {
  struct Note {
    const char *peer, *prefix, *text;
  };
  static const Note notes[] = {
      {"lammps", "chung_ooi_3/",
       "damping tsuji maps e to alpha by Tsuji's polynomial (alpha(0.2) = 0.720) and damps with alpha sqrt(m* 4/3 E* a); "
       "the EDEM form needs alpha = sqrt(5)|beta(e)| (1.019 at e = 0.2), so LAMMPS damps less and rebounds higher"},
      {"lammps", "chung_ooi_6/",
       "caps Ft by mu |Fn + Fn damping| and, while sliding, resets the spring to the cap minus the tangential damping "
       "(src/GRANULAR/pair_granular.cpp): both changes in this code's law give beta = -0.250, -0.604, -0.796 at "
       "w0 = 5, 10, 20 (al alloy) against LAMMPS's -0.291, -0.605, -0.792; either alone passes or fails otherwise"},
      {"lammps", "chung_ooi_8/", "as chung_ooi_6: the Coulomb cap on the damped normal force and the sliding reset"},
      {"liggghts", "chung_ooi_3/clipped/",
       "the deck cannot ask the LIGGGHTS hertz model to clip the total normal force at zero: it keeps the tensile "
       "damping and returns e"},
      {"liggghts", "chung_ooi_3/",
       "damping from the half-step velocity of velocity Verlet, half a step late: at 81 steps per contact e = 0.2 "
       "gives 0.1965, at 4 x the steps 0.1994"},
      {"liggghts", "chung_ooi_6/",
       "caps the spring force alone, by mu times the total normal force, and adds the tangential damping uncapped "
       "while sticking (src/tangential_model_history.h): differs where sliding turns to sticking (w0 <= 20), agrees "
       "at w0 = 50"},
      {"liggghts", "chung_ooi_8/", "as chung_ooi_6: the Coulomb cap and the tangential damping while sticking"},
  };
  for (const Note& n : notes)
    if (peer == n.peer && case_name.rfind(n.prefix, 0) == 0) return n.text;
  return {};
}

}  // namespace dem::verification::peers
