// The VTK writers produce well-formed pieces with one point per particle and the named arrays.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/vtk.hpp"
#include "walls/walls.hpp"

using namespace dem;

TEST_CASE("VTK: particles, bonds and walls", "[verification]") {
  System s;
  const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
  for (int k = 0; k < 3; ++k) s.particles.add(Vec3(0.01 * k, 0, 0), 0.004 + 0.001 * k, 2000.0, m, Vec3(0, 0, -1));
  add_bond(s.bonds, s.particles, 0, 1, {1e7, 1e7, 1e5, 1e5, 1e-3, false});
  s.walls.push_back(make_cylinder("ring", Vec3::Zero(), Vec3::UnitZ(), 0.03, 0.01, m));
  const auto dir = std::filesystem::temp_directory_path() / "shearbox_vtk_test";
  std::filesystem::create_directories(dir);
  io::write_particles_vtp((dir / "p.vtp").string(), s);
  io::write_bonds_vtp((dir / "b.vtp").string(), s);
  io::write_walls_vtp((dir / "w.vtp").string(), s);
  io::write_pvd((dir / "s.pvd").string(), {{0.0, "p.vtp"}, {0.5, "p.vtp"}});
  auto text = [&](const char* f) {
    std::ifstream in(dir / f);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string p = text("p.vtp");
  CHECK_THAT(p, Catch::Contains("NumberOfPoints=\"3\"") && Catch::Contains("Name=\"radius\"") &&
                    Catch::Contains("Name=\"diameter\"") && Catch::Contains("Name=\"velocity\"") &&
                    Catch::Contains("Name=\"force\"") && Catch::Contains("0.012"));  // diameter of particle 1
  CHECK_THAT(text("b.vtp"), Catch::Contains("NumberOfLines=\"1\"") && Catch::Contains("Name=\"intact\""));
  CHECK_THAT(text("w.vtp"), Catch::Contains("NumberOfPolys=\"48\""));
  CHECK_THAT(text("s.pvd"), Catch::Contains("timestep=\"0.5\""));
  std::filesystem::remove_all(dir);
}
