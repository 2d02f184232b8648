// What the MPI backend (cluster/mpi_backend.hpp) relies on, tested without MPI: a configuration, a
// settled sample and a shear test in progress go to bytes and back bit for bit, and the test runner
// prepares and shears through whichever backend is set (docs/cluster.md).
#include <catch2/catch.hpp>

#include <atomic>
#include <cstring>
#include <optional>

#include "records.hpp"
#include "experiments/shear_box.hpp"
#include "io/parameters.hpp"
#include "io/shear_config.hpp"
#include "io/state_codec.hpp"
#include "io/toml_config.hpp"
#include "runner/test_runner.hpp"

namespace {
using dem::io::Kind;
using dem::io::Value;

// A value of p other than its default that the table allows (nullopt: none found).
std::optional<Value> another_value(const dem::io::Parameter& p, const Value& now) {
  std::vector<Value> tries;
  switch (p.kind) {
    case Kind::boolean: tries = {Value(!std::get<bool>(now))}; break;
    case Kind::choice:
      for (const auto& c : p.choices) tries.emplace_back(c);
      break;
    case Kind::integer: tries = {Value(std::get<double>(now) + 1.0), Value(std::get<double>(now) - 1.0)}; break;
    case Kind::number: {
      const double v = std::get<double>(now);
      tries = {Value(v * 1.0625 + 1e-7), Value(v * 0.9375), Value(0.5 * (p.lo + p.hi)), Value(p.lo + 0.3 * (p.hi - p.lo))};
      break;
    }
    case Kind::number_list: return std::nullopt;
  }
  for (const auto& t : tries)
    if (t != now && p.refuse(t).empty()) return t;
  return std::nullopt;
}

dem::ShearBoxConfig round_trip(const dem::ShearBoxConfig& c) {
  return dem::io::decode_config(dem::io::encode_config(c), "the test");
}
}  // namespace

TEST_CASE("a shear box's configuration goes to bytes and back with every key of the table", "[integrity]") {
  const dem::io::SeriesConfig defaults;
  int box_keys = 0;
  for (const auto& p : dem::io::parameters()) {
    dem::io::SeriesConfig a = defaults;
    const auto v = another_value(p, p.get(a));
    if (!v) continue;
    p.set(a, *v);
    dem::io::SeriesConfig b = a;
    b.box = round_trip(a.box);
    if (p.get(b) != p.get(a)) FAIL(p.name() + " is lost by encode_config");
    dem::io::SeriesConfig only_box = defaults;  // a key of the box: changes the box
    only_box.box = a.box;
    if (p.get(only_box) != p.get(defaults)) ++box_keys;
  }
  CHECK(box_keys >= 45);  // the table's sample and test keys (the series keys are not the box's)
}

TEST_CASE("the configuration's numbers come back bit for bit, E included (which the TOML gives through G)", "[integrity]") {
  dem::ShearBoxConfig c;
  c.soil.young_modulus = 7.4880000000000013e6;  // E = 2 G (1 + nu) does not give these bits back from G
  c.settle_shear_modulus = 1.234567890123e6;
  c.extensions.rolling_resistance = 0.1 + 0.2;
  c.extensions.wall_rolling_resistance = 0.7 / 3.0;
  c.law = "hertz_mindlin_incremental";
  c.tensile = dem::TensileDamping::clip;
  c.seed = 4000000000u;
  const auto d = round_trip(c);
  CHECK(std::memcmp(&d.soil.young_modulus, &c.soil.young_modulus, sizeof(double)) == 0);
  CHECK(d.settle_shear_modulus == c.settle_shear_modulus);
  CHECK(d.extensions.rolling_resistance == c.extensions.rolling_resistance);
  CHECK(d.extensions.wall_rolling_resistance == c.extensions.wall_rolling_resistance);
  CHECK(d.law == c.law);
  CHECK(d.tensile == c.tensile);
  CHECK(d.seed == c.seed);
  CHECK(dem::io::encode_config(d) == dem::io::encode_config(c));
  CHECK_THROWS_WITH(dem::io::decode_config(dem::io::encode_config(c) + "x", "a message"),
                    Catch::Contains("a message: trailing bytes"));
  CHECK_THROWS_WITH(dem::io::decode_config(dem::io::encode_config(c).substr(0, 40), "a message"),
                    Catch::Contains("a message: truncated"));
}

TEST_CASE("a sample and a test in progress sent as bytes continue to the records of the original", "[integrity]") {
  auto cfg = dem::io::read_series(dem::io::parse_toml(std::string(SHEARBOX_DATA_DIR) + "/golden/small.toml"));
  cfg.box.shear_distance = 2e-4;
  const dem::Sample sample = dem::prepare_sample(cfg.box);
  const double load = cfg.normal_loads.at(0);
  const dem::ShearResult straight = dem::run_shear_test(sample, cfg.box, load);

  const std::string bytes = dem::io::encode_sample(sample, "");
  const dem::Sample sent = dem::io::decode_sample(bytes, "a message", nullptr);
  CHECK(dem::io::encode_sample(sent, "") == bytes);
  dem::ShearTestState st = dem::start_shear_test(sent, cfg.box, load);
  // Half way through the load, sent again, then continued to the end.
  std::atomic<bool> stop{false};
  std::uint64_t calls = 0;
  dem::ShearHooks hooks;
  hooks.stop = &stop;
  hooks.checkpoint_due = [&] { return ++calls == 3000 && (stop = true); };
  std::string in_progress;
  hooks.checkpoint = [&](const dem::ShearTestState& s) { in_progress = dem::io::encode_shear_state(s, ""); };
  REQUIRE_THROWS_AS(dem::continue_shear_test(st, cfg.box, hooks), dem::Interrupted);
  dem::ShearTestState resumed = dem::io::decode_shear_state(in_progress, "a message", nullptr);
  dem::continue_shear_test(resumed, cfg.box);
  REQUIRE(resumed.result.records.size() == straight.records.size());
  CHECK(validation::records_differing(resumed.result, straight) == 0);
  CHECK_THROWS_WITH(dem::io::decode_shear_state(in_progress.substr(0, in_progress.size() - 1), "a message from rank 2", nullptr),
                    Catch::Contains("a message from rank 2"));
}

namespace {
// A backend that counts what it is given and runs it here: the runner must go through it.
struct CountingBackend final : dem::runner::Backend {
  std::atomic<int> prepared{0}, tests{0};
  int slots() const override { return 3; }
  dem::Sample prepare(const dem::ShearBoxConfig& c, const std::atomic<bool>* stop, const dem::SnapshotFn& f,
                      double interval) override {
    ++prepared;
    return dem::prepare_sample(c, stop, f, interval);
  }
  void run(dem::ShearTestState& st, const dem::ShearBoxConfig& c, const dem::ShearHooks& h, double) override {
    ++tests;
    dem::continue_shear_test(st, c, h);
  }
};
}  // namespace

TEST_CASE("the test runner prepares and shears through the backend that is set, as many at once as it has slots",
          "[integrity]") {
  auto cfg = dem::io::read_series(dem::io::parse_toml(std::string(SHEARBOX_DATA_DIR) + "/golden/small.toml"));
  cfg.box.shear_distance = 2e-4;
  std::vector<dem::ShearBoxConfig> packings{cfg.box, cfg.box};
  packings[1].seed += 1;
  const std::vector<double> loads{100.0, 200.0};
  const auto here = dem::runner::TestRunner(1).shear(packings, loads);
  CountingBackend counting;
  dem::runner::set_default_backend(&counting);
  dem::runner::TestRunner through(1);
  const auto there = through.shear(packings, loads);
  dem::runner::set_default_backend(nullptr);
  CHECK(through.side_by_side() == 3);
  CHECK(counting.prepared == 2);
  CHECK(counting.tests == 4);
  for (std::size_t p = 0; p < 2; ++p)
    for (std::size_t l = 0; l < 2; ++l) {
      CHECK(there[p][l].shear_force_N == here[p][l].shear_force_N);
      CHECK(there[p][l].dilation_m == here[p][l].dilation_m);
    }
  CHECK(dem::runner::TestRunner(2).side_by_side() == 2);  // the local backend again
}
