// Corrupt checkpoints and saved samples are detected (docs/reliability.md): a single bit flipped
// anywhere in the file (every header byte, and offsets spread over the whole payload) is either
// refused with a message naming the file, or -- should a flip ever pass the checks -- the reloaded
// test must continue to exactly the uninterrupted records. Never a crash, never a silently different
// result. The small rig of the golden run, stopped mid-shear.
#include <catch2/catch.hpp>
#include <unistd.h>  // getpid: per-process temporary names, so that parallel test runs do not collide

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "records.hpp"
#include "experiments/shear_box.hpp"
#include "io/shear_config.hpp"
#include "io/state_codec.hpp"
#include "io/toml_config.hpp"

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
// The offsets a sweep flips: every byte of the header (magic, version, size, CRCs: 36 bytes) and
// `spread` offsets evenly over the rest, the last byte included.
std::vector<std::size_t> sweep_offsets(std::size_t size, std::size_t spread) {
  std::vector<std::size_t> at;
  for (std::size_t k = 0; k < std::min<std::size_t>(36, size); ++k) at.push_back(k);
  for (std::size_t k = 0; k < spread; ++k) at.push_back(36 + (size - 37) * k / (spread - 1));
  return at;
}
}  // namespace

TEST_CASE("a bit flipped anywhere in a checkpoint or a saved sample is refused, never a crash or a different result",
          "[integrity]") {
  const std::string dir = std::string(SHEARBOX_DATA_DIR) + "/golden/";
  auto cfg = dem::io::read_series(dem::io::parse_toml(dir + "small.toml"));
  cfg.box.shear_distance = 2e-4;
  const std::string config_text = dem::io::to_toml(cfg);
  const dem::Sample sample = dem::prepare_sample(cfg.box);
  const dem::ShearResult straight = dem::run_shear_test(sample, cfg.box, cfg.normal_loads.at(0));

  // A checkpoint in the shear phase.
  const auto tmp = std::filesystem::temp_directory_path();
  const std::string ckpt = (tmp / ("shearbox_integrity." + std::to_string(getpid()) + ".state")).string();
  {
    dem::ShearTestState st = dem::start_shear_test(sample, cfg.box, cfg.normal_loads.at(0));
    std::atomic<bool> stop{false};
    std::uint64_t calls = 0;
    dem::ShearHooks hooks;
    hooks.stop = &stop;
    hooks.checkpoint_due = [&] {
      if (++calls == 9000) stop = true;
      return false;
    };
    hooks.checkpoint = [&](const dem::ShearTestState& s) { dem::io::save_shear_state(ckpt, s, config_text); };
    REQUIRE_THROWS_AS(dem::continue_shear_test(st, cfg.box, hooks), dem::Interrupted);
  }
  const std::string good = slurp(ckpt);
  {  // the intact file resumes to the same bits
    dem::ShearTestState st = dem::io::load_shear_state(ckpt, nullptr);
    REQUIRE(st.phase == dem::ShearTestState::Phase::shear);
    dem::continue_shear_test(st, cfg.box);
    REQUIRE(st.result.records.size() == straight.records.size());
    REQUIRE(validation::records_differing(st.result, straight) == 0);
  }
  std::size_t refused = 0, identical = 0, differing = 0;
  const auto offsets = sweep_offsets(good.size(), 400);
  for (const std::size_t at : offsets) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ (1 << (at % 8)));
    spit(ckpt, bad);
    dem::ShearTestState st;
    try {
      st = dem::io::load_shear_state(ckpt, nullptr);
    } catch (const std::runtime_error& e) {
      INFO("offset " << at << ": " << e.what());
      CHECK_THAT(std::string(e.what()), Catch::Contains(ckpt));
      ++refused;
      continue;
    }
    dem::continue_shear_test(st, cfg.box);  // accepted: it must be the uninterrupted test exactly
    const bool same = st.result.records.size() == straight.records.size() &&
                      validation::records_differing(st.result, straight) == 0;
    (same ? identical : differing) += 1;
    INFO("offset " << at << " was accepted");
    CHECK(same);
  }
  INFO("checkpoint of " << good.size() << " bytes: " << offsets.size() << " flips, " << refused << " refused, "
                        << identical << " accepted and identical, " << differing << " accepted and different");
  CHECK(differing == 0);
  CHECK(refused + identical == offsets.size());
  // A truncated file and trailing bytes are refused too.
  spit(ckpt, good.substr(0, good.size() - 1));
  CHECK_THROWS_WITH(dem::io::load_shear_state(ckpt, nullptr), Catch::Contains("truncated or damaged"));
  spit(ckpt, good + "x");
  CHECK_THROWS_WITH(dem::io::load_shear_state(ckpt, nullptr), Catch::Contains("corrupt"));

  // The saved sample: every flip is refused (a sample that loads is used for new tests, so any
  // accepted change would be a silently different result).
  const std::string file = (tmp / "shearbox_integrity.sample").string();
  dem::io::save_sample(file, sample, config_text);
  const std::string sample_bytes = slurp(file);
  std::size_t sample_refused = 0;
  const auto sample_offsets = sweep_offsets(sample_bytes.size(), 400);
  for (const std::size_t at : sample_offsets) {
    std::string bad = sample_bytes;
    bad[at] = static_cast<char>(bad[at] ^ (1 << (at % 8)));
    spit(file, bad);
    try {
      (void)dem::io::load_sample(file, nullptr);
    } catch (const std::runtime_error&) {
      ++sample_refused;
    }
  }
  CHECK(sample_refused == sample_offsets.size());
  std::filesystem::remove(ckpt);
  std::filesystem::remove(file);
}

TEST_CASE("a saved sample keeps the rolling resistance it was made with", "[integrity]") {
  const std::string dir = std::string(SHEARBOX_DATA_DIR) + "/golden/";
  auto cfg = dem::io::read_series(dem::io::parse_toml(dir + "small.toml"));
  cfg.box.shear_distance = 2e-4;
  cfg.box.extensions.rolling_resistance = 0.3;
  cfg.box.extensions.wall_rolling_resistance = 0.2;
  const dem::Sample sample = dem::prepare_sample(cfg.box);
  const std::string file = (std::filesystem::temp_directory_path() / ("shearbox_rolling." + std::to_string(getpid()) + ".sample")).string();
  dem::io::save_sample(file, sample, dem::io::to_toml(cfg));
  const dem::Sample reloaded = dem::io::load_sample(file, nullptr);
  const auto& mats = reloaded.system.materials;
  CHECK(mats.pair(0, 0).mu_r == 0.3);       // soil-soil
  CHECK(mats.wall_pair(0, 1).mu_r == 0.2);  // soil-steel
  const auto a = dem::run_shear_test(sample, cfg.box, 100.0), b = dem::run_shear_test(reloaded, cfg.box, 100.0);
  REQUIRE(a.records.size() == b.records.size());
  CHECK(validation::records_differing(a, b) == 0);
  std::filesystem::remove(file);
}
