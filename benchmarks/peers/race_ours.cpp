// Our side of the peer race (benchmarks/peers/race.sh):
//   race_ours export A|C N FILE.data   writes a workload's packing as a LAMMPS data file (atom_style
//                                      sphere; LIGGGHTS reads the same layout), 2 atom types (2 = walls)
//   race_ours run A|C FILE.data STEPS  reads that file back, builds the same physics as the peers'
//                                      inputs, runs STEPS steps on one thread and prints one JSON line:
//                                      particle-steps/s of the stepping loop, sphere-sphere contacts and
//                                      kinetic energy (translational, rotational) at the end.
// Every code starts from the same file, so none has tangential history at the start.
// Workload A: the paper's settled sample (seed 1) in the shear box without bonds: base plane z = 0
// and the ring wall r = 32 mm (the rims and the disk are not touched by the settled bed), gravity.
// Workload C: the dense packing of N spheres of the benchmarks in its box of six planes, no gravity.
// Beside FILE.data, export writes FILE.json: the walls, skin, dt, gravity and material the inputs use.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "experiments/workloads.hpp"
#include "integrate/system.hpp"

namespace {

constexpr double young = 2.0 * 2.88e6 * 1.3, poisson = 0.3, density = 1800.0;
constexpr double restitution = 0.5, mu_particle = 0.6, mu_wall = 0.5, dt = 1e-5;
constexpr double box_radius = 0.032, rig_height = 0.0127 + 0.08;

void write_data(const dem::System& s, const std::string& path, bool rig) {
  const auto& p = s.particles;
  dem::Vec3 lo = p.x[0], hi = p.x[0];
  for (const auto& x : p.x) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double margin = 0.01;
  if (rig) {
    lo = dem::Vec3(-box_radius, -box_radius, 0.0);
    hi = dem::Vec3(box_radius, box_radius, rig_height);
  }
  std::ostringstream o;
  o.precision(17);
  o << "# shearbox peer race: workload " << (rig ? "A" : "C") << ", " << p.size() << " spheres (SI units)\n\n"
    << p.size() << " atoms\n2 atom types\n\n"
    << lo.x() - margin << ' ' << hi.x() + margin << " xlo xhi\n"
    << lo.y() - margin << ' ' << hi.y() + margin << " ylo yhi\n"
    << lo.z() - margin << ' ' << hi.z() + margin << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    o << i + 1 << " 1 " << 2.0 * p.radius[i] << ' ' << density << ' ' << p.x[i].x() << ' ' << p.x[i].y() << ' '
      << p.x[i].z() << "\n";
  o << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    o << i + 1 << ' ' << p.v[i].x() << ' ' << p.v[i].y() << ' ' << p.v[i].z() << ' ' << p.w[i].x() << ' '
      << p.w[i].y() << ' ' << p.w[i].z() << "\n";
  std::ofstream(path) << o.str();

  double rmin = 1.0;
  for (double r : p.radius) rmin = std::min(rmin, r);
  nlohmann::json side = {{"workload", rig ? "A" : "C"},
                         {"particles", p.size()},
                         {"dt", dt},
                         {"skin", rig ? 0.25 * rmin : 0.0005},
                         {"gravity", rig ? 9.81 : 0.0},
                         {"young_modulus", young},
                         {"poisson_ratio", poisson},
                         {"restitution", restitution},
                         {"friction_particle", mu_particle},
                         {"friction_wall", mu_wall}};
  if (rig) {
    side["cylinder_radius"] = box_radius;
    side["cylinder_height"] = rig_height;
  } else {
    nlohmann::json planes = nlohmann::json::array();
    for (const auto& w : s.walls) planes.push_back(w.origin.dot(w.axis.cwiseAbs()));
    side["box_planes"] = planes;  // x lo, x hi, y lo, y hi, z lo, z hi
  }
  std::ofstream(path.substr(0, path.rfind('.')) + ".json") << side.dump(2) << "\n";
}

dem::System read_data(const std::string& path, bool rig) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  dem::System s;
  const int soil = s.materials.add({"soil", young, poisson, density});
  const int wall = s.materials.add({"wall", young, poisson, density});
  s.materials.set_pair_material(soil, soil, {restitution, mu_particle});
  s.materials.set_pair_material(soil, wall, {restitution, mu_wall});
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line) && line.rfind("Atoms", 0) != 0)
    if (line.find(" atoms") != std::string::npos) n = std::stoul(line);
  std::getline(in, line);
  for (std::size_t k = 0; k < n; ++k) {
    std::getline(in, line);
    std::istringstream f(line);
    std::size_t id;
    int type;
    double d, rho, x, y, z;
    f >> id >> type >> d >> rho >> x >> y >> z;
    s.particles.add(dem::Vec3(x, y, z), 0.5 * d, rho, soil);
  }
  while (std::getline(in, line) && line.rfind("Velocities", 0) != 0) {
  }
  std::getline(in, line);
  for (std::size_t k = 0; k < n; ++k) {
    std::getline(in, line);
    std::istringstream f(line);
    std::size_t id;
    double v[6];
    f >> id >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5];
    s.particles.v[id - 1] = dem::Vec3(v[0], v[1], v[2]);
    s.particles.w[id - 1] = dem::Vec3(v[3], v[4], v[5]);
  }
  double rmin = 1.0;
  for (double r : s.particles.radius) rmin = std::min(rmin, r);
  s.settings.dt = dt;
  if (rig) {
    s.walls.push_back(dem::make_plane("base", dem::Vec3::Zero(), dem::Vec3::UnitZ(), wall));
    s.walls.push_back(dem::make_cylinder("ring", dem::Vec3::Zero(), dem::Vec3::UnitZ(), box_radius, rig_height, wall));
    s.settings.gravity = dem::Vec3(0, 0, -9.81);
    s.settings.skin = 0.25 * rmin;
  } else {
    std::ifstream js(path.substr(0, path.rfind('.')) + ".json");
    const auto side = nlohmann::json::parse(js);
    const auto planes = side.at("box_planes").get<std::vector<double>>();
    for (int d = 0; d < 3; ++d) {
      dem::Vec3 nrm = dem::Vec3::Zero(), lo = dem::Vec3::Zero(), hi = dem::Vec3::Zero();
      nrm[d] = 1.0;
      lo[d] = planes[2 * d];
      hi[d] = planes[2 * d + 1];
      s.walls.push_back(dem::make_plane("lo", lo, nrm, wall));
      s.walls.push_back(dem::make_plane("hi", hi, -nrm, wall));
    }
    s.settings.skin = 0.0005;
  }
  return s;
}

int usage() {
  std::cerr << "usage: race_ours export A|C N FILE.data | race_ours run A|C FILE.data STEPS\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) return usage();
  const std::string cmd = argv[1], workload = argv[2];
  if (workload != "A" && workload != "C") return usage();
  const bool rig = workload == "A";
  try {
    if (cmd == "export") {
      const std::size_t n = std::stoul(argv[3]);
      if (rig) write_data(dem::workloads::shear_box_sample(false).system, argv[4], true);
      else write_data(dem::workloads::dense_packing(n), argv[4], false);
      return 0;
    }
    if (cmd != "run") return usage();
    omp_set_num_threads(1);
    dem::System s = read_data(argv[3], rig);
    const std::uint64_t steps = std::stoull(argv[4]), check = std::min<std::uint64_t>(100, steps);
    s.initialise();
    // The physics check is taken after the first 100 steps (while the packing still moves), like the
    // peers' thermo line at step 100; the timing covers all steps.
    const auto t0 = std::chrono::steady_clock::now();
    s.run(check);
    const std::size_t contacts = s.contact_count();
    double ke_t = 0.0, ke_r = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      ke_t += 0.5 * s.particles.mass[i] * s.particles.v[i].squaredNorm();
      ke_r += 0.5 / s.particles.inv_inertia[i] * s.particles.w[i].squaredNorm();
    }
    s.run(steps - check);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("{\"code\": \"ours\", \"particles\": %zu, \"steps\": %llu, \"loop_s\": %.6g, "
                "\"particle_steps_per_s\": %.6g, \"contacts_at_100\": %zu, \"ke_translational_at_100_J\": %.9g, "
                "\"ke_rotational_at_100_J\": %.9g}\n",
                s.particles.size(), static_cast<unsigned long long>(steps), sec,
                double(s.particles.size()) * double(steps) / sec, contacts, ke_t, ke_r);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "race_ours: " << e.what() << "\n";
    return 1;
  }
}
