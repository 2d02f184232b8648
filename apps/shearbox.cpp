// shearbox: the command-line tool over the model library. Thin: parsing and printing only.
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"shearbox: bonded-sphere DEM of the soil direct shear test (Kotrocz & Kerenyi 2016)"};
  app.require_subcommand(0, 1);
  std::vector<shearbox::Runner> runners = {shearbox::add_verify(app), shearbox::add_impact(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  for (const auto& r : runners)
    if (int code = r(); code >= 0) return code;
  // No subcommand: until the shear-box series exists (issue 4), the main job is the verification run.
  std::cout << "shearbox: no subcommand given; running `shearbox verify` (the shear-box series is not built yet)\n";
  char verify[] = "verify";
  char* args[] = {argv[0], verify};
  CLI::App again{app.get_description()};
  auto v = shearbox::add_verify(again);
  again.parse(2, args);
  return v();
}
