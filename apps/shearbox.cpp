// shearbox: the command-line tool over the model library. Thin: parsing and printing only.
// Plain `shearbox` runs the paper's direct shear series into a new folder under runs/.
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "commands/commands.hpp"
#include "version.hpp"
#ifdef SHEARBOX_HAVE_MPI
#include "cluster/mpi_backend.hpp"
#endif

namespace shearbox {
namespace {
std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) { stop_requested.store(true); }
}  // namespace
const std::atomic<bool>* stop_on_signals() {
  stop_requested.store(false);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  return &stop_requested;
}
}  // namespace shearbox

namespace {
int run_command(int argc, char** argv) {
  CLI::App app{"shearbox: bonded-sphere DEM of the soil direct shear test (Kotrocz & Kerenyi 2016)"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("shearbox ") + dem::build::version + " (commit " + dem::build::commit + ")");
  app.footer("Exit status: 0 done; 1 the computation or a write failed (a guard stopped a test, a disk was full: the\n"
             "message says which; results already written are kept); 2 refused before any work (a bad option, key,\n"
             "value or file, an output folder in use or not empty, a run beyond the size guard); 130 interrupted\n"
             "(SIGINT/SIGTERM: checkpoints written, continue with --resume). See docs/user-guide.md.");
  // A file-size limit (ulimit -f) then fails the write with a message instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  bool as_default = false;
  std::vector<shearbox::Runner> runners = {shearbox::add_series(app, &as_default), shearbox::add_verify(app),
                                           shearbox::add_impact(app), shearbox::add_config(app),
                                           shearbox::add_check(app), shearbox::add_calibrate(app),
                                           shearbox::add_synth(app), shearbox::add_diagnose(app),
                                           shearbox::add_export(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  as_default = app.get_subcommands().empty();
  try {
    for (const auto& r : runners)
      if (int code = r(); code >= 0) return code;
  } catch (const std::exception& e) {  // the last net: every command catches what it expects itself
    std::cerr << "shearbox: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
#ifdef SHEARBOX_HAVE_MPI
  // Under mpirun (docs/cluster.md): rank 0 runs the command, the other ranks run its shear tests.
  dem::cluster::Session mpi(argc, argv);
  if (mpi.rank() > 0) return mpi.serve(shearbox::stop_on_signals());
  std::optional<dem::cluster::MpiBackend> ranks;
  if (mpi.size() > 1) {
    ranks.emplace(mpi.size());
    dem::runner::set_default_backend(&*ranks);
  }
  const int code = run_command(argc, argv);
  if (ranks && ranks->traffic().jobs > 0) {
    const auto t = ranks->traffic();
    std::printf("shearbox: MPI, %d ranks: %llu jobs on ranks 1-%d, %llu messages, %.3g MB (%.3g MB and %.1f messages a "
                "job), %.1f s of jobs seen from rank 0, %.3g ms of rank 0's work a job\n",
                mpi.size(), static_cast<unsigned long long>(t.jobs), mpi.size() - 1,
                static_cast<unsigned long long>(t.messages), double(t.bytes) / 1e6, double(t.bytes) / 1e6 / double(t.jobs),
                double(t.messages) / double(t.jobs), t.wait_s, 1e3 * t.handling_s / double(t.jobs));
    std::fflush(stdout);
  }
  return code;
#else
  return run_command(argc, argv);
#endif
}
