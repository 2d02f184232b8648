// The parameter table (model/io/parameters.hpp) is the one declaration of every configuration key:
// the reference lists each, the dumped defaults read back to the defaults, and a value changed in any
// key survives to_toml -> read bit for bit (the numbers are written in their shortest exact form).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "io/parameters.hpp"
#include "io/shear_config.hpp"
#include "io/toml_config.hpp"

namespace {
dem::io::SeriesConfig reread(const std::string& toml) { return dem::io::read_series(dem::io::parse_toml(toml, true)); }

// A value of p other than its default, inside its range and the cross-key rules.
dem::io::Value other_value(const dem::io::Parameter& p, const dem::io::Value& v) {
  using K = dem::io::Kind;
  switch (p.kind) {
    case K::number: {
      const double x = std::get<double>(v);
      return x == 0.0 ? p.lo + 1e-3 * (std::min(p.hi, 1.0) - p.lo) : x * (1.0 - 1.0 / 3.0 * 1e-6);
    }
    case K::integer: return std::get<double>(v) + 1.0;
    case K::boolean: return !std::get<bool>(v);
    case K::choice: return p.choices.back() == std::get<std::string>(v) ? p.choices.front() : p.choices.back();
    case K::number_list: return std::vector<double>{150.0 / 7.0, 250.0};
  }
  return v;
}
}  // namespace

TEST_CASE("configuration table: every key is in the reference, and the dumped defaults read back to the defaults",
          "[verification]") {
  const std::string ref = dem::io::parameters_markdown();
  for (const auto& p : dem::io::parameters()) {
    INFO(p.name());
    CHECK(ref.find("| `" + p.key + "` |") != std::string::npos);
    CHECK(ref.find("## [" + p.section + "]") != std::string::npos);
    CHECK(!p.doc.empty());
    CHECK(!p.unit.empty());
  }
  const dem::io::SeriesConfig defaults;
  const auto dumped = reread(dem::io::default_shear_toml());
  CHECK(dem::io::differing_keys(defaults, dumped).empty());
  CHECK(dem::io::to_toml(dumped) == dem::io::to_toml(defaults));
}

TEST_CASE("configuration table: a changed value of any key round-trips through to_toml and read bit for bit",
          "[verification]") {
  for (const auto& p : dem::io::parameters()) {
    INFO(p.name());
    if (p.name() == "series.normal_stresses") continue;  // read into the loads (its own test below)
    dem::io::SeriesConfig c;
    // A cross-key rule: the test's step within 0.2 x the Rayleigh time (1e-3 of its range is beyond it).
    const auto v = p.name() == "protocol.test_dt" ? dem::io::Value(2e-5) : other_value(p, p.get(c));
    REQUIRE(p.refuse(v).empty());
    p.set(c, v);
    // A cross-key rule of the rig: a disk held in x must be a plate (the default disk is of spheres).
    if (p.name() == "protocol.disk_moves_with_ring") c.box.disk_face = "plate";
    dem::io::SeriesConfig back;
    REQUIRE_NOTHROW(back = reread(dem::io::to_toml(c)));
    CHECK(dem::io::format_value(p, p.get(back)) == dem::io::format_value(p, v));
    const auto diff = dem::io::differing_keys(c, back);
    CHECK(diff.empty());
    if (p.kind == dem::io::Kind::number) CHECK(std::get<double>(p.get(back)) == std::get<double>(v));
  }
}

TEST_CASE("configuration table: numbers are written in their shortest form that reads back exactly", "[verification]") {
  CHECK(dem::io::format_number(0.032) == "0.032");
  CHECK(dem::io::format_number(1800.0) == "1800.0");
  CHECK(dem::io::format_number(1e-5) == "1e-05");
  for (double x : {0.1 + 0.2, 1.0 / 3.0, 2.88e6 * 2.6 / 2.6, 6.02214076e23, 5e-324})
    CHECK(std::strtod(dem::io::format_number(x).c_str(), nullptr) == x);
}

TEST_CASE("configuration table: each refusal names the key, the value and what is allowed", "[verification]") {
  auto refusal = [](const std::string& set) {
    try {
      (void)dem::io::load_series("", {set});
    } catch (const dem::io::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(refusal("protocol.load_ramp_time=-1") ==
        "protocol.load_ramp_time = -1.0 is not allowed: must be a finite number in [0.0, 100.0] [s]");
  CHECK(refusal("series.seeds=0") == "series.seeds = 0 is not allowed: must be a whole number in [1, 100]");
  CHECK(refusal("contact.law=\"nope\"").find("contact.law = \"nope\" is not allowed: must be one of: hertz_mindlin") == 0);
  CHECK(refusal("bonds.enabled=1") == "bonds.enabled = 1 is not allowed: expected true or false");
  CHECK(refusal("geometry.box_radius=\"wide\"").find("geometry.box_radius = 'wide' is not allowed: expected a number") == 0);
}

TEST_CASE("configuration table: normal stresses [kPa] become loads on the shear area; stresses and loads together are refused",
          "[verification]") {
  const double pi = std::acos(-1.0);
  // The paper's cylinder on its stated 64 mm area and on the 60 mm one, and a 60 x 60 mm square on its
  // section: a wrong area, or a Pa/kPa slip, changes every load.
  const auto d64 = dem::io::load_series("", {"series.normal_stresses=[50.0, 100.0]"});
  REQUIRE(d64.normal_loads.size() == 2);
  CHECK(d64.normal_loads[0] == Approx(50e3 * pi * 0.032 * 0.032).epsilon(1e-12));
  CHECK(d64.normal_loads[1] == Approx(100e3 * pi * 0.032 * 0.032).epsilon(1e-12));
  CHECK(d64.normal_stresses.empty());
  const auto d60 = dem::io::load_series("", {"series.area=\"d60\"", "series.normal_stresses=[50.0]"});
  REQUIRE(d60.normal_loads.size() == 1);
  CHECK(d60.normal_loads[0] == Approx(50e3 * pi * 0.030 * 0.030).epsilon(1e-12));
  const auto square =
      dem::io::load_series("", {"geometry.shape=\"square\"", "geometry.box_length=0.06", "series.normal_stresses=[55.5]"});
  REQUIRE(square.normal_loads.size() == 1);
  CHECK(square.normal_loads[0] == Approx(55.5e3 * 0.06 * 0.06).epsilon(1e-12));
  // The resolved configuration keeps the loads, so it reads back to the same run.
  const auto back = reread(dem::io::to_toml(d64));
  CHECK(back.normal_loads == d64.normal_loads);
  CHECK(dem::io::differing_keys(d64, back).empty());
  // Stresses and loads in one file: the reader cannot tell which is meant.
  std::string both = dem::io::default_shear_toml();
  const auto at = both.find("normal_stresses = []");
  REQUIRE(at != std::string::npos);
  both.replace(at, 20, "normal_stresses = [50.0]");
  CHECK_THROWS_WITH(reread(both), "series.normal_stresses = [50.0] and series.normal_loads = [200.0, 400.0, 600.0] are both "
                                  "given: give the normal loads [N] or the normal stresses [kPa], not both");
  // On the command line, stresses replace the file's loads, unless loads are set there too.
  CHECK_THROWS_WITH(dem::io::load_series("", {"series.normal_stresses=[50.0]", "series.normal_loads=[100.0]"}),
                    Catch::Contains("are both given"));
  // A stress whose load the disk cannot apply is refused under its own key.
  CHECK_THROWS_WITH(dem::io::load_series("", {"series.normal_stresses=[50000.0]"}),
                    Catch::StartsWith("series.normal_stresses (as loads on 0.0032169908772759") &&
                        Catch::Contains("N is more than the disk can apply"));
  CHECK_THROWS_WITH(dem::io::load_series("", {"series.normal_stresses=[-5.0]"}),
                    "series.normal_stresses = [-5.0] is not allowed: entry -5.0 must be an array (empty: not used) of "
                    "distinct finite numbers in (0.0, 1e+05] [kPa]");
}
