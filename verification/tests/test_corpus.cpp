// The malformed-input corpus (docs/reliability.md): every file under verification/corpus is given to the reader it
// targets; corpus/expected.txt says, per file, "OK" (accepted) or a fragment the rejection message must
// contain (the line or key and the problem). A crash, a hang or an unexpected exception fails the test,
// and so does a corpus file without an expectation. The fuzz targets (scripts/fuzz.sh) use the same
// entry points and start from these files.
#include <catch2/catch.hpp>
#include <unistd.h>  // getpid: per-process temporary names, so that parallel test runs do not collide

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "fuzz/input_entries.hpp"

namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("malformed-input corpus: every file is accepted or rejected with the expected message", "[verification]") {
  const fs::path root = SHEARBOX_CORPUS_DIR;
  std::map<std::string, std::string> expected;
  std::istringstream manifest(slurp(root / "expected.txt"));
  for (std::string line; std::getline(manifest, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto bar = line.find(" | ");
    REQUIRE(bar != std::string::npos);
    expected[line.substr(0, bar)] = line.substr(bar + 3);
  }
  std::size_t seen = 0;
  for (const char* kind : {"config", "measured"})
    for (const auto& entry : fs::directory_iterator(root / kind)) {
      const std::string name = std::string(kind) + "/" + entry.path().filename().string();
      INFO(name);
      const auto it = expected.find(name);
      REQUIRE(it != expected.end());  // every corpus file states what must happen
      const std::string text = slurp(entry.path());
      const std::string message =
          std::string(kind) == "config" ? dem::fuzz::consume_config(text) : dem::fuzz::consume_measured(text);
      INFO("message: " << message);
      if (it->second == "OK")
        CHECK(message.empty());
      else
        CHECK_THAT(message, Catch::Contains(it->second));
      ++seen;
    }
  CHECK(seen == expected.size());  // and every expectation has its file
}

TEST_CASE("measured data: a curve file gives its loads, curves and peaks", "[verification]") {
  const auto d = dem::io::parse_measured(
      "normal_load_N,displacement_m,shear_force_N,dilation_m\n200,0,0,0\n200,1e-3,80,-1e-5\n200,2e-3,75,-2e-5\n"
      "400,0,0,0\n400,1e-3,150,1e-5\n400,2e-3,200,2e-5\n",
      "t.csv");
  REQUIRE(d.has_curves);
  REQUIRE(d.has_dilation);
  REQUIRE(d.curves.size() == 2);
  CHECK(d.normal_loads_N == std::vector<double>{200.0, 400.0});
  CHECK(d.peak_shear_force_N == std::vector<double>{80.0, 200.0});
  CHECK(d.curves[0].dilation_m[2] == -2e-5);
  CHECK(d.curves[1].displacement_m[1] == 1e-3);
}

TEST_CASE("measured data: held-out data may have a single load, fitted data may not", "[verification]") {
  const std::string one = "normal_load_N,displacement_m,shear_force_N\n200,0,0\n200,0.001,80\n200,0.002,75\n";
  CHECK_THROWS_WITH(dem::io::parse_measured(one, "t.csv"), Catch::Contains("1 normal load(s)"));
  const auto d = dem::io::parse_measured(one, "t.csv", 1);
  REQUIRE(d.curves.size() == 1);
  CHECK(d.peak_shear_force_N == std::vector<double>{80.0});
}

TEST_CASE("measured data in laboratory units: kPa and mm become N and m with the box's area, any column order",
          "[verification]") {
  const double area = 0.06 * 0.06;  // a 60 mm x 60 mm box
  const auto d = dem::io::parse_measured(
      "# lab export\nshear_stress_kPa,normal_stress_kPa,vertical_displacement_mm,displacement_mm\n"
      "0,55.5,0,0\n20,55.5,-0.01,0.5\n28,55.5,0.02,1.0\n0,111,0,0\n35,111,-0.02,0.5\n51,111,-0.01,1.0\n",
      "lab.csv", 2, area);
  REQUIRE(d.has_curves);
  REQUIRE(d.has_dilation);
  CHECK(d.normal_loads_N[0] == Approx(55.5e3 * area).epsilon(1e-15));  // 199.8 N
  CHECK(d.normal_loads_N[1] == Approx(111e3 * area).epsilon(1e-15));
  CHECK(d.peak_shear_force_N[1] == Approx(51e3 * area).epsilon(1e-15));
  CHECK(d.curves[0].displacement_m[2] == Approx(1e-3).epsilon(1e-15));
  CHECK(d.curves[0].dilation_m[1] == Approx(-1e-5).epsilon(1e-15));
  // kN and the same data in N give the same forces; a stress without an area is refused by name.
  const auto kn = dem::io::parse_measured("normal_load_kN,peak_shear_force_kN\n0.2,0.179\n0.4,0.25\n", "kn.csv");
  CHECK(kn.normal_loads_N == std::vector<double>{200.0, 400.0});
  CHECK(kn.peak_shear_force_N[0] == Approx(179.0).epsilon(1e-15));
  CHECK_THROWS_WITH(dem::io::parse_measured("normal_stress_kPa,peak_shear_stress_kPa\n55,30\n111,50\n", "s.csv"),
                    Catch::Contains("s.csv:1: column normal_stress_kPa is a stress; its force needs the shear area"));
}

TEST_CASE("measured data in several files: one file per load makes one data set, in load order", "[verification]") {
  const fs::path dir = fs::temp_directory_path() / ("shearbox_measured_files." + std::to_string(getpid()));
  fs::create_directories(dir);
  auto write = [&](const char* name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  };
  const double area = 0.06 * 0.06;
  // Given out of load order, in different units: the set is sorted by load and each curve kept whole
  // (a merge that sorted the loads but not their curves would pair 111 kPa with the 55.5 kPa curve).
  const auto high = write("high.csv", "# stage 2\nnormal_stress_kPa,displacement_mm,shear_stress_kPa\n"
                                      "111,0,0\n111,0.5,35\n111,1.0,51\n");
  const auto low = write("low.csv", "normal_load_N,displacement_m,shear_force_N\n199.8,0,0\n199.8,5e-4,72\n199.8,1e-3,101\n");
  const auto d = dem::io::read_measured(std::vector<std::string>{high, low}, 2, area);
  REQUIRE(d.curves.size() == 2);
  CHECK(d.normal_loads_N[0] == 199.8);
  CHECK(d.normal_loads_N[1] == Approx(111e3 * area).epsilon(1e-15));
  CHECK(d.curves[0].normal_load_N == 199.8);
  CHECK(d.curves[0].shear_force_N[2] == 101.0);
  CHECK(d.peak_shear_force_N[1] == Approx(51e3 * area).epsilon(1e-15));
  // One file alone is one load: too few to fit, enough to hold out.
  CHECK_THROWS_WITH(dem::io::read_measured(std::vector<std::string>{low}, 2, area), Catch::Contains("1 normal load(s)"));
  CHECK(dem::io::read_measured(std::vector<std::string>{low}, 1, area).curves.size() == 1);
  // The same load in two files, peaks beside curves, and a file of dilation beside one without: refused by name.
  const auto again = write("again.csv", "normal_load_N,displacement_m,shear_force_N\n199.8,0,0\n199.8,5e-4,70\n199.8,1e-3,99\n");
  CHECK_THROWS_WITH(dem::io::read_measured(std::vector<std::string>{low, again}, 2, area),
                    Catch::Contains("normal load 199.8 N is in " + low + " and in " + again));
  const auto peaks = write("peaks.csv", "normal_load_N,peak_shear_force_N\n400,200\n");
  CHECK_THROWS_WITH(dem::io::read_measured(std::vector<std::string>{low, peaks}, 2, area),
                    Catch::Contains(peaks + " holds peaks, " + low + " curves"));
  const auto dil = write("dil.csv", "normal_load_N,displacement_m,shear_force_N,dilation_m\n400,0,0,0\n400,5e-4,90,0\n400,1e-3,120,1e-5\n");
  CHECK_THROWS_WITH(dem::io::read_measured(std::vector<std::string>{low, dil}, 2, area),
                    Catch::Contains("the same columns"));
  // An error inside one file still names that file and its line.
  const auto bad = write("bad.csv", "normal_load_N,displacement_m,shear_force_N\n400,0,0\n400,x,1\n400,1e-3,2\n");
  CHECK_THROWS_WITH(dem::io::read_measured(std::vector<std::string>{low, bad}, 2, area), Catch::Contains(bad + ":3"));
  fs::remove_all(dir);
}
