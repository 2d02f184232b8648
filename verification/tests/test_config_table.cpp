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
