#include "runs/gnuplot.hpp"

#include <cstdlib>
#include <iostream>

#include "io/shear_config.hpp"

namespace dem::runs {

bool plot_with_gnuplot(const std::filesystem::path& dir, const std::string& script_name, const std::string& script,
                       const std::string& who) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    std::cerr << who << ": gnuplot not found; no PNG plots written\n";
    return false;
  }
  const auto file = dir / script_name;
  io::write_atomic(file.string(), script);
  if (std::system(("cd '" + dir.string() + "' && gnuplot '" + script_name + "' 2> /dev/null").c_str()) != 0) {
    std::cerr << who << ": gnuplot failed; see " << file.string() << "\n";
    return false;
  }
  return true;
}

}  // namespace dem::runs
