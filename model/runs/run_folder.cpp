#include "runs/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "io/toml_config.hpp"

namespace fs = std::filesystem;

namespace dem::runs {

namespace {
const char* lock_name = ".shearbox.lock";

// Creates dir (and its parents); a refusal that names the folder and the cause otherwise.
void make_folder(const fs::path& dir, const std::string& option) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw dem::io::ConfigError(option + " " + dir.string() + " is a file, not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw dem::io::ConfigError(option + " " + dir.string() + ": cannot create the folder (" + ec.message() + ")");
  const fs::path probe = dir / ".shearbox.write-test";
  {
    std::ofstream out(probe);
    if (!out) throw dem::io::ConfigError(option + " " + dir.string() + ": the folder is not writable");
  }
  fs::remove(probe, ec);
}

void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec) && it->path().extension() == ".tmp") fs::remove(it->path(), ec);
}
}  // namespace

bool RunFolder::has_files(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename() != lock_name) return true;
  return false;
}

RunFolder::RunFolder(const fs::path& dir, Mode mode, bool overwrite, const std::string& option) : dir_(dir), work_(dir) {
  std::error_code ec;
  if (mode == Mode::resume && !fs::is_directory(dir, ec))
    throw dem::io::ConfigError(option + " " + dir.string() + ": no such run folder");
  make_folder(dir, option);
  lock_fd_ = ::open((dir / lock_name).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw dem::io::ConfigError(option + " " + dir.string() + ": cannot create its lock file (" + std::strerror(errno) + ")");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(lock_fd_, pid, sizeof pid - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw dem::io::ConfigError(option + " " + dir.string() + ": another shearbox run" +
                               (n > 0 ? " (pid " + std::string(pid, static_cast<std::size_t>(n)) + ")" : std::string()) +
                               " is writing into this folder; wait for it to finish or choose another folder");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(lock_fd_, 0) == 0 && ::pwrite(lock_fd_, me.data(), me.size(), 0) < 0) {
    // The pid is only for the message of a refused second run; the lock itself holds.
  }
  if (mode != Mode::fresh) {
    remove_stale_temporaries(dir);
    return;
  }
  if (!has_files(dir)) return;
  if (!overwrite)
    throw dem::io::ConfigError(option + " " + dir.string() +
                               " already holds files of another run; continue that run with --resume, replace it with "
                               "--overwrite (the old files stay until the new run has finished), or choose an empty folder");
  work_ = dir.string() + ".staging";
  fs::remove_all(work_, ec);
  make_folder(work_, option);
}

void RunFolder::commit() {
  if (!staging()) return;
  const fs::path old = dir_.string() + ".replaced";
  std::error_code ec;
  fs::remove_all(old, ec);
  fs::rename(dir_, old);
  fs::rename(work_, dir_);
  fs::remove_all(old, ec);
  work_ = dir_;
}

RunFolder::~RunFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

}  // namespace dem::runs
