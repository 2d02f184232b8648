// `shearbox impact`: one two-body impact from a TOML file and/or --set overrides; prints JSON.
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "io/impact_config.hpp"
#include "io/toml_config.hpp"

namespace shearbox {

namespace {
struct ImpactOptions {
  std::string config;
  std::vector<std::string> sets;
  bool dump = false;
};

int run(const ImpactOptions& o) {
  if (o.dump) {
    std::cout << dem::io::default_impact_toml();
    return 0;
  }
  try {
    toml::table t = o.config.empty() ? dem::io::parse_toml(dem::io::default_impact_toml(), true)
                                     : dem::io::parse_toml(o.config);
    dem::io::apply_overrides(t, o.sets);
    const dem::ImpactSetup s = dem::io::read_impact(t);
    const dem::ImpactResult r = dem::run_impact(s);
    std::cout << dem::io::impact_json(s, r).dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "shearbox impact: " << e.what() << "\n";
    return 2;
  }
}
}  // namespace

Runner add_impact(CLI::App& app) {
  auto o = std::make_shared<ImpactOptions>();
  CLI::App* sub = app.add_subcommand("impact", "Run one sphere-sphere or sphere-wall impact and print JSON");
  sub->add_option("--config", o->config, "TOML file with an [impact] table (see --dump)");
  sub->add_option("--set", o->sets, "Override a key, e.g. --set impact.body1.radius=0.005 (repeatable)");
  sub->add_flag("--dump", o->dump, "Print the default [impact] TOML with every key and unit");
  return [sub, o] { return sub->parsed() ? run(*o) : -1; };
}

}  // namespace shearbox
