// The VTK writers produce well-formed pieces with one point per particle and the named arrays, in
// binary appended zlib-compressed blocks that decode to the values written (a real VTK reader reads
// the files of a series in apps/tests/vtk_reader_test.py).
#include <catch2/catch.hpp>
#include <unistd.h>  // getpid: per-process temporary names, so that parallel test runs do not collide
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/vtk.hpp"
#include "walls/walls.hpp"

using namespace dem;

namespace {
// The values of the appended array `name` of a VTK XML file (header_type UInt64, zlib blocks).
template <class T>
std::vector<T> appended_array(const std::string& file, const std::string& name) {
  const auto at = file.find("Name=\"" + name + "\"");
  REQUIRE(at != std::string::npos);
  const auto off_at = file.find("offset=\"", at) + 8;
  const std::size_t offset = std::stoul(file.substr(off_at, file.find('"', off_at) - off_at));
  const std::string mark = "<AppendedData encoding=\"raw\">\n_";
  const std::size_t data = file.find(mark) + mark.size() + offset;
  auto u64 = [&](std::size_t k) {
    std::uint64_t v;
    std::memcpy(&v, file.data() + data + 8 * k, 8);
    return v;
  };
  const std::uint64_t blocks = u64(0), block = u64(1), last = u64(2);
  std::string raw;
  std::size_t pos = data + 8 * (3 + blocks);
  for (std::uint64_t b = 0; b < blocks; ++b) {
    uLongf size = (b + 1 == blocks && last) ? last : block;
    std::string out(size, '\0');
    REQUIRE(uncompress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(file.data() + pos),
                       u64(3 + b)) == Z_OK);
    raw.append(out.data(), size);
    pos += u64(3 + b);
  }
  std::vector<T> v(raw.size() / sizeof(T));
  std::memcpy(v.data(), raw.data(), raw.size());
  return v;
}
}  // namespace

TEST_CASE("VTK: particles, bonds and walls", "[verification]") {
  System s;
  const int m = s.materials.add({"a", 1e7, 0.3, 2000.0});
  for (int k = 0; k < 3; ++k) s.particles.add(Vec3(0.01 * k, 0, 0), 0.004 + 0.001 * k, 2000.0, m, Vec3(0, 0, -1));
  add_bond(s.bonds, s.particles, 0, 1, {1e7, 1e7, 1e5, 1e5, 1e-3, false});
  s.walls.push_back(make_cylinder("ring", Vec3::Zero(), Vec3::UnitZ(), 0.03, 0.01, m));
  const auto dir = std::filesystem::temp_directory_path() / ("shearbox_vtk_test." + std::to_string(getpid()));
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
                    Catch::Contains("Name=\"force\"") && Catch::Contains("compressor=\"vtkZLibDataCompressor\""));
  const auto d = appended_array<double>(p, "diameter");
  REQUIRE(d.size() == 3);
  for (int k = 0; k < 3; ++k) CHECK(d[k] == 2.0 * (0.004 + 0.001 * k));
  CHECK(appended_array<std::int64_t>(p, "id") == std::vector<std::int64_t>{0, 1, 2});
  const auto x = appended_array<double>(p, "Points");
  REQUIRE(x.size() == 9);
  CHECK(x[3] == 0.01);
  const std::string b = text("b.vtp");
  CHECK_THAT(b, Catch::Contains("NumberOfLines=\"1\"") && Catch::Contains("Name=\"intact\""));
  CHECK(appended_array<std::int64_t>(b, "connectivity") == std::vector<std::int64_t>{0, 1});
  CHECK(appended_array<std::int32_t>(b, "intact") == std::vector<std::int32_t>{1});
  const std::string w = text("w.vtp");
  CHECK_THAT(w, Catch::Contains("NumberOfPolys=\"48\""));
  CHECK(appended_array<std::int64_t>(w, "offsets").back() == 4 * 48);
  CHECK_THAT(text("s.pvd"), Catch::Contains("timestep=\"0.5\""));
  std::filesystem::remove_all(dir);
}
