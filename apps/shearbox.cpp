// shearbox: the command-line tool over the model library. Thin: parsing and printing only.
// Plain `shearbox` runs the paper's direct shear series into a new folder under runs/.
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"shearbox: bonded-sphere DEM of the soil direct shear test (Kotrocz & Kerenyi 2016)"};
  app.require_subcommand(0, 1);
  bool as_default = false;
  std::vector<shearbox::Runner> runners = {shearbox::add_series(app, &as_default), shearbox::add_verify(app),
                                           shearbox::add_impact(app), shearbox::add_config(app),
                                           shearbox::add_check(app), shearbox::add_calibrate(app),
                                           shearbox::add_synth(app), shearbox::add_diagnose(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  as_default = app.get_subcommands().empty();
  for (const auto& r : runners)
    if (int code = r(); code >= 0) return code;
  return 0;
}
