#pragma once
// Figures: a gnuplot script written into a folder (atomically) and run there, so that the script
// stays beside its PNGs for a user to edit and rerun. No gnuplot, or gnuplot failing, is a warning on
// stderr (prefixed by `who`), never an error: the numbers are already written.
#include <filesystem>
#include <string>

namespace dem::runs {
// Returns whether gnuplot ran and succeeded.
bool plot_with_gnuplot(const std::filesystem::path& dir, const std::string& script_name, const std::string& script,
                       const std::string& who);
}  // namespace dem::runs
