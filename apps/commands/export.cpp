// `shearbox export`: a saved sample or a shear-test checkpoint as a LAMMPS/LIGGGHTS data file and a CSV
// (runs/export.hpp).
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "io/toml_config.hpp"
#include "runs/export.hpp"

namespace shearbox {

Runner add_export(CLI::App& app) {
  auto o = std::make_shared<dem::runs::ExportOptions>();
  CLI::App* sub = app.add_subcommand("export", "Write a saved sample or checkpoint as a LAMMPS/LIGGGHTS data file and CSV");
  sub->add_option("input", o->input, "RUNDIR/samples/seed_<s>.sample or RUNDIR/<load>/checkpoint.state")->required();
  sub->add_option("--lammps", o->lammps, "LAMMPS data file to write (atom_style sphere; LIGGGHTS: granular)");
  sub->add_option("--csv", o->csv, "CSV of the particles to write");
  return [sub, o] {
    if (!sub->parsed()) return -1;
    try {
      std::cout << dem::runs::export_packing(*o) << "\n";
      return 0;
    } catch (const dem::io::ConfigError& e) {
      std::cerr << "shearbox export: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "shearbox export: " << e.what() << "\n";
      return 1;
    }
  };
}

}  // namespace shearbox
