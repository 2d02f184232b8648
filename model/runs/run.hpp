#pragma once
// What every run of a workflow shares: how it reports progress and how it ends. A run ends in one of
// three ways besides success, which the commands map to their exit status (docs/user-guide.md):
// io::ConfigError, refused before any work (2); RunFailed, a test or a write failed, what was written
// is kept (1); Interrupted, a stop was requested and the running tests wrote their checkpoints (130).
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

#include "io/toml_config.hpp"

namespace dem::runs {

struct RunFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs the checks of a run before its work: whatever fails there is a refusal (io::ConfigError with the
// same message), whatever its kind (a malformed data file, a folder that cannot be created).
template <class Checks>
decltype(auto) before_any_work(Checks&& checks) {
  try {
    return std::forward<Checks>(checks)();
  } catch (const io::ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw io::ConfigError(e.what());
  }
}

// Lines of progress for the console (one call per line, from one thread at a time).
using Say = std::function<void(const std::string&)>;

}  // namespace dem::runs
