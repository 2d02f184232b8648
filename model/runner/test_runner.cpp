#include "runner/test_runner.hpp"

#include <chrono>
#include <mutex>
#include <sstream>

#include "core/parallel.hpp"
#include "core/text.hpp"
#include "experiments/load_train.hpp"

namespace dem::runner {

namespace {
LocalBackend local_backend;
Backend* chosen_backend = &local_backend;
}  // namespace
Backend& default_backend() { return *chosen_backend; }
void set_default_backend(Backend* backend) { chosen_backend = backend ? backend : &local_backend; }

namespace {
// Runs the jobs on the project's thread pool; rethrows the first error (no job starts after it).
void pool(int threads, std::size_t n, const std::function<void(std::size_t)>& job) {
  for (const auto& e : run_jobs(threads, n, job, true))
    if (e) std::rethrow_exception(e);
}

// What the settled, unbonded sample depends on (ShearBoxConfig::settle_shear_modulus: the probes of a
// calibration settle at the base stiffness).
std::string settle_key(const ShearBoxConfig& c) {
  std::ostringstream o;
  o.precision(17);
  const double settle_E = c.settle_shear_modulus > 0.0 ? 2.0 * c.settle_shear_modulus * (1.0 + c.soil.poisson_ratio)
                                                        : c.soil.young_modulus;
  o << c.seed << '|' << settle_E << '|' << c.soil.poisson_ratio << '|' << c.contact_radius_factor << '|'
    << c.friction_particle << '|' << c.friction_wall << '|' << c.extensions.rolling_resistance << '|'
    << c.extensions.wall_rolling_resistance;
  return o.str();
}
}  // namespace

const Sample& TestRunner::settled(const ShearBoxConfig& c) {
  const std::string key = settle_key(c);
  for (const auto& [k, s] : cache_)
    if (k == key) return s;
  ShearBoxConfig u = c;
  u.bonds_enabled = false;
  cache_.emplace_back(key, backend_->prepare(u, stop_, {}, 0.0));
  return cache_.back().second;
}

Sample TestRunner::sample(const ShearBoxConfig& c) {
  Sample s = settled(c);
  if (c.bonds_enabled && c.bond_stage == "after_settling")
    s.report.bonds_formed = form_bonds(s.system.bonds, s.system.particles, c.bond);
  return s;
}

void TestRunner::settle_missing(const std::vector<ShearBoxConfig>& packings, const std::vector<bool>& needed) {
  std::vector<std::size_t> missing;
  for (std::size_t p = 0; p < packings.size(); ++p) {
    bool have = false;
    for (const auto& [k, s] : cache_) have = have || k == settle_key(packings[p]);
    for (std::size_t q : missing) have = have || settle_key(packings[q]) == settle_key(packings[p]);
    if (needed[p] && !have) missing.push_back(p);
  }
  std::vector<Sample> fresh(missing.size());
  pool(side_by_side(), missing.size(), [&](std::size_t k) {
    ShearBoxConfig u = packings[missing[k]];
    u.bonds_enabled = false;
    fresh[k] = backend_->prepare(u, stop_, {}, 0.0);
  });
  for (std::size_t k = 0; k < missing.size(); ++k) cache_.emplace_back(settle_key(packings[missing[k]]), std::move(fresh[k]));
}

std::vector<std::exception_ptr> TestRunner::for_each(std::size_t n, const std::function<void(std::size_t)>& job) const {
  return run_jobs(side_by_side(), n, job);
}

std::vector<std::vector<Curve>> TestRunner::shear(const std::vector<ShearBoxConfig>& packings,
                                                  const std::vector<double>& loads) {
  // The tests the store does not have; the packings they need, settled once each (in parallel) if not
  // seen before; then those tests, in parallel, each kept as it finishes.
  std::vector<std::vector<Curve>> out(packings.size(), std::vector<Curve>(loads.size()));
  std::vector<std::pair<std::size_t, std::size_t>> todo;
  for (std::size_t p = 0; p < packings.size(); ++p)
    for (std::size_t l = 0; l < loads.size(); ++l) {
      if (store_.recall && store_.recall(packings[p], loads[l], out[p][l])) ++recalled_;
      else todo.emplace_back(p, l);
    }
  if (todo.empty()) return out;
  std::vector<bool> needed(packings.size(), false);
  for (const auto& t : todo) needed[t.first] = true;
  settle_missing(packings, needed);
  std::vector<Sample> samples(packings.size());
  for (std::size_t p = 0; p < packings.size(); ++p)
    if (needed[p]) samples[p] = sample(packings[p]);
  std::mutex keeping;
  std::atomic<std::size_t> done{0};
  const auto batch_start = std::chrono::steady_clock::now();
  try {
    pool(side_by_side(), todo.size(), [&](std::size_t job) {
      const auto [p, l] = todo[job];
      ShearTestState st = start_shear_test(samples[p], packings[p], loads[l]);
      ShearHooks hooks;
      hooks.stop = stop_;
      try {
        backend_->run(st, packings[p], hooks, 0.0);
      } catch (const SimulationError& e) {  // say which test of the batch it was
        const auto& c = packings[p];
        throw SimulationError("shear test of packing " + std::to_string(c.seed) + " at " + short_number(loads[l]) +
                              " N (G " + short_number(c.soil.shear_modulus()) + " Pa, R_B " +
                              short_number(c.bond.radius) + " m, friction " + short_number(c.friction_particle) +
                              "): " + e.what());
      }
      std::vector<double> x, f, dz;
      for (const auto& q : st.result.records) {
        x.push_back(q.shear_displacement_m);
        f.push_back(q.shear_force_N);
        dz.push_back(q.dilation_m);
      }
      RecordedCurve rec = record_through_load_train(packings[p].extensions, loads[l], x, f, dz);
      out[p][l] = {std::move(rec.displacement_m), std::move(rec.shear_force_N), std::move(rec.dilation_m)};
      const std::lock_guard<std::mutex> lock(keeping);
      ++done;
      if (store_.keep) store_.keep(packings[p], loads[l], out[p][l]);
      if (progress_)
        progress_(done, todo.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count(), tests_);
    });
  } catch (...) {
    tests_ += done;
    throw;
  }
  tests_ += done;
  return out;
}

}  // namespace dem::runner
