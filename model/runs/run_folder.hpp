#pragma once
// The output folder of a run (series --out, calibrate --out, diagnose --work), guarded so that no run
// merges into or overwrites another's results without a word:
// - one run at a time: an exclusive lock (flock on DIR/.shearbox.lock, released by the kernel if the
//   process dies); a second run into the same folder is refused at once, naming the first one's pid;
// - a fresh run into a folder that already holds files is refused unless it is that folder's own
//   continuation (--resume, or the same command again where the command says so) or --overwrite;
// - with --overwrite the new run works in a staging folder beside it (DIR.staging) and replaces DIR
//   only when it has finished (commit), so a failed or interrupted run leaves the old results whole;
// - temporary files left by a killed write (*.tmp) are removed when a run continues a folder.
#include <filesystem>
#include <string>

namespace dem::runs {

class RunFolder {
 public:
  // fresh: a new run (the folder must be empty or absent, or overwrite); resume: the folder's own run
  // continues; cache: a folder of reusable results keyed by their inputs (diagnose's probe journal),
  // created when absent and shared by every run that asks for it, one at a time.
  enum class Mode { fresh, resume, cache };
  // Throws dem::io::ConfigError (exit 2: refused before any work) naming the folder and the problem.
  // `option` names the flag in messages ("--out", "--work").
  RunFolder(const std::filesystem::path& dir, Mode mode, bool overwrite, const std::string& option);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  // Where the run writes: the folder itself, or its staging folder when it replaces old results.
  const std::filesystem::path& path() const { return work_; }
  bool staging() const { return work_ != dir_; }
  // After the run's last write: with staging, the old folder is replaced by the new one.
  void commit();

  // True when dir holds anything but a lock file.
  static bool has_files(const std::filesystem::path& dir);

 private:
  std::filesystem::path dir_, work_;
  int lock_fd_ = -1;
};

}  // namespace dem::runs
