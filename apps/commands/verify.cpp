// `shearbox verify`: runs the verification catalogue (catalogue/report.hpp) for one contact law, or
// for all of them, and prints the report. Exit status 1 if any case fails.
#include <cstdio>
#include <iostream>
#include <memory>

#include "catalogue/catalogue.hpp"
#include "catalogue/report.hpp"
#include "commands/commands.hpp"

namespace shearbox {

namespace {
struct VerifyOptions {
  std::string law = std::string(dem::reference_law_name);
  std::vector<std::string> groups;
  bool json = false, markdown = false, list_laws = false, list_groups = false, all_laws = false;
};

void print(const std::string& text) {
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

int run_verify(const VerifyOptions& o) {
  using namespace dem::verification;
  if (o.list_laws) {
    for (const auto& n : dem::law_names()) std::cout << n << "\n";
    return 0;
  }
  if (o.all_laws) {
    if (!o.markdown || o.json || !o.groups.empty()) {
      std::cerr << "shearbox verify: --all-laws goes with --markdown only (the whole catalogue, a column per law)\n";
      return 2;
    }
    return report_all_laws_markdown(print) ? 1 : 0;
  }
  if (o.list_groups) {
    for (const Group& g : catalogue()) std::cout << g.name << "  " << g.description << "\n";
    return 0;
  }
  const auto law = dem::make_law(o.law);
  if (!law) {
    std::string names;
    for (const auto& n : dem::law_names()) names += (names.empty() ? "" : ", ") + n;
    std::cerr << "shearbox verify: --law " << o.law << " is not a registered law; allowed: " << names << "\n";
    return 2;
  }
  for (const auto& g : o.groups) {
    bool known = false;
    for (const Group& c : catalogue()) known = known || c.name == g;
    if (!known) {
      std::cerr << "shearbox verify: --group " << g << " is not a catalogue group (see --list-groups)\n";
      return 2;
    }
  }
  const auto format = o.json ? ReportFormat::json : o.markdown ? ReportFormat::markdown : ReportFormat::table;
  return report_law(*law, o.law, o.groups, format, print) ? 1 : 0;
}
}  // namespace

Runner add_verify(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* sub = app.add_subcommand("verify", "Run the verification catalogue (closed forms, Chung & Ooi 2011, bonds)");
  sub->add_option("--law", o->law, "Contact law to verify")->capture_default_str();
  sub->add_option("--group", o->groups, "Only these catalogue groups (repeatable)");
  sub->add_flag("--json", o->json, "Print JSON: {law, cases: [{name, quantity, expected, measured, tolerance, pass}]}");
  sub->add_flag("--markdown", o->markdown, "Print the table as Markdown");
  sub->add_flag("--all-laws", o->all_laws,
                "With --markdown: one table of the whole catalogue, a column per registered law (docs/verification.md)");
  sub->add_flag("--list-laws", o->list_laws, "List the registered contact laws");
  sub->add_flag("--list-groups", o->list_groups, "List the catalogue groups");
  return [sub, o] { return sub->parsed() ? run_verify(*o) : -1; };
}

}  // namespace shearbox
