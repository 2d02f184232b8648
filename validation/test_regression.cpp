// Regression: a short shear-box run against the stored golden time series (data/golden/).
// Tolerance: 1e-6 relative (+1e-9 absolute) on every recorded column; the run is deterministic, so
// the tolerance only absorbs printing precision (10 digits). After an intended physics change,
// regenerate with scripts/regenerate_golden.sh.
#include <catch2/catch.hpp>
#include <unistd.h>  // getpid: per-process temporary names, so that parallel test runs do not collide

#include <atomic>
#include <filesystem>
#include <fstream>

#include "csv.hpp"
#include "records.hpp"
#include "experiments/shear_box.hpp"
#include "io/shear_config.hpp"
#include "io/state_codec.hpp"
#include "io/toml_config.hpp"

TEST_CASE("golden shear-box time series", "[regression]") {
  const std::string dir = std::string(SHEARBOX_DATA_DIR) + "/golden/";
  const auto cfg = dem::io::read_series(dem::io::parse_toml(dir + "small.toml"));
  const dem::Sample s = dem::prepare_sample(cfg.box);
  const dem::ShearResult r = dem::run_shear_test(s, cfg.box, cfg.normal_loads.at(0));
  auto golden = validation::read_csv(dir + "small_100N.csv");
  REQUIRE(golden["time_s"].size() == r.records.size());
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::abs(b) + 1e-9; };
  for (std::size_t k = 0; k < r.records.size(); ++k) {
    const auto& q = r.records[k];
    INFO("record " << k);
    CHECK(close(q.shear_displacement_m, golden["shear_displacement_m"][k]));
    CHECK(close(q.shear_force_N, golden["shear_force_N"][k]));
    CHECK(close(q.normal_force_N, golden["normal_force_N"][k]));
    CHECK(close(q.dilation_m, golden["dilation_m"][k]));
    CHECK(q.intact_bonds == golden["intact_bonds"][k]);
  }

  // A saved and reloaded sample gives the same bits as the one kept in memory.
  const std::string file = (std::filesystem::temp_directory_path() / ("shearbox_regression." + std::to_string(getpid()) + ".sample")).string();
  dem::io::save_sample(file, s, dem::io::to_toml(cfg));
  std::string made_with;
  const dem::Sample reloaded = dem::io::load_sample(file, &made_with);
  CHECK(made_with == dem::io::to_toml(cfg));
  const dem::ShearResult again = dem::run_shear_test(reloaded, cfg.box, cfg.normal_loads.at(0));
  REQUIRE(again.records.size() == r.records.size());
  CHECK(validation::records_differing(again, r) == 0);
  // A damaged file is refused with a message, not a crash.
  {
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  CHECK_THROWS_WITH(dem::io::load_sample(file, nullptr), Catch::Contains("truncated") || Catch::Contains("corrupt"));
  std::filesystem::remove(file);
}

// The in-process half of the kill-and-resume test (label validation; the sanitizer run keeps to the
// golden run above): a test checkpointed at a step in each phase, saved, reloaded and continued gives
// the uninterrupted records bit for bit.
// Both disk faces: the disk of spheres is particles of the state, moved by the disk.
TEST_CASE("a checkpointed, reloaded and continued shear test gives the same bits", "[validation]") {
  const std::string dir = std::string(SHEARBOX_DATA_DIR) + "/golden/";
  auto cfg = dem::io::read_series(dem::io::parse_toml(dir + "small.toml"));
  const std::string face = GENERATE(as<std::string>{}, "plate", "spheres");
  INFO("geometry.disk_face = " << face);
  cfg.box.disk_face = face;
  cfg.box.disk_sphere_radius = cfg.box.radius_min;
  // A step that does not divide the record interval: the records after the resume fall where they
  // would have (kills a resume that recounts the record times from the restart).
  const double step_factor = GENERATE(1.0, 1.3);
  INFO("protocol.test_dt = " << step_factor << " x dt");
  if (step_factor != 1.0) cfg.box.test_dt = step_factor * cfg.box.dt;
  const dem::Sample s = dem::prepare_sample(cfg.box);
  const dem::ShearResult r = dem::run_shear_test(s, cfg.box, cfg.normal_loads.at(0));
  const std::string file = (std::filesystem::temp_directory_path() / ("shearbox_checkpoint." + std::to_string(getpid()) + ".state")).string();
  for (const std::uint64_t at : {std::uint64_t{1234}, std::uint64_t{9000}}) {
    dem::ShearTestState st = dem::start_shear_test(s, cfg.box, cfg.normal_loads.at(0));
    std::uint64_t calls = 0;
    bool saved = false;
    dem::ShearHooks hooks;
    hooks.checkpoint = [&](const dem::ShearTestState& state) {
      dem::io::save_shear_state(file, state, "cfg");
      saved = true;
    };
    std::atomic<bool> stop{false};
    hooks.stop = &stop;
    hooks.checkpoint_due = [&] {
      if (++calls == at) stop = true;  // ask to stop: the test checkpoints, then throws Interrupted
      return false;
    };
    CHECK_THROWS_AS(dem::continue_shear_test(st, cfg.box, hooks), dem::Interrupted);
    REQUIRE(saved);
    std::string text;
    dem::ShearTestState resumed = dem::io::load_shear_state(file, &text);
    CHECK(text == "cfg");
    CHECK(resumed.phase == (at < 5000 ? dem::ShearTestState::Phase::load : dem::ShearTestState::Phase::shear));
    CHECK(resumed.step > 1000);
    dem::continue_shear_test(resumed, cfg.box);
    REQUIRE(resumed.phase == dem::ShearTestState::Phase::done);
    CHECK(validation::records_differing(resumed.result, r) == 0);
    CHECK(resumed.result.breaks.size() == r.breaks.size());
    CHECK(resumed.result.mean_normal_force_N == r.mean_normal_force_N);
  }
  CHECK_THROWS_WITH(dem::io::load_shear_state(dir + "small.toml", nullptr), Catch::Contains("not a shearbox"));
  std::filesystem::remove(file);
}

TEST_CASE("guard: a particle outside the rig stops the test, naming the step, the particle and its position",
          "[validation]") {
  const std::string dir = std::string(SHEARBOX_DATA_DIR) + "/golden/";
  const auto cfg = dem::io::read_series(dem::io::parse_toml(dir + "small.toml"));
  dem::Sample s = dem::prepare_sample(cfg.box);
  s.system.particles.x[5] = dem::Vec3(0.5, 0.0, 0.004);  // far outside the rings
  s.system.particles.v[5] = dem::Vec3::Zero();
  std::string message;
  try {
    (void)dem::run_shear_test(s, cfg.box, 100.0);
  } catch (const dem::SimulationError& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Contains("step ") && Catch::Contains("particle 5, is at (0.") &&
                          Catch::Contains("outside the rig"));
}
