#pragma once
// The subcommands of `shearbox`. Each registers its options on the CLI11 app and returns the
// function that runs it (exit status).
#include <atomic>
#include <functional>

#include <CLI/CLI.hpp>

namespace shearbox {
using Runner = std::function<int()>;
// From this call on, SIGINT and SIGTERM set the returned flag instead of killing the process: the
// running tests then write their checkpoints and stop (a lock-free atomic is safe to set from a
// signal handler). The flag starts false.
const std::atomic<bool>* stop_on_signals();
Runner add_verify(CLI::App& app);
Runner add_impact(CLI::App& app);
// as_default: set when no subcommand was given (plain `shearbox` runs the series).
Runner add_series(CLI::App& app, bool* as_default);
Runner add_config(CLI::App& app);
Runner add_check(CLI::App& app);
Runner add_calibrate(CLI::App& app);
Runner add_synth(CLI::App& app);
Runner add_diagnose(CLI::App& app);
Runner add_export(CLI::App& app);
}  // namespace shearbox
