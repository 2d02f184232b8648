// `shearbox verify`: runs the verification catalogue for one contact law and prints a table
// (or JSON with --json). Exit status 1 if any case fails.
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "catalogue/catalogue.hpp"
#include "commands/commands.hpp"

namespace shearbox {

namespace {
struct VerifyOptions {
  std::string law = std::string(dem::reference_law_name);
  std::vector<std::string> groups;
  bool json = false, markdown = false, list_laws = false, list_groups = false;
};

const char* kind_name(dem::verification::Tolerance k) {
  switch (k) {
    case dem::verification::Tolerance::relative: return "relative";
    case dem::verification::Tolerance::absolute: return "absolute";
    case dem::verification::Tolerance::at_least: return "at_least";
  }
  return "?";
}

int run_verify(const VerifyOptions& o) {
  using namespace dem::verification;
  if (o.list_laws) {
    for (const auto& n : dem::law_names()) std::cout << n << "\n";
    return 0;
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
  nlohmann::json cases = nlohmann::json::array();
  int failed = 0, total = 0;
  if (o.markdown)
    std::printf("| case | quantity | expected | measured | error | tolerance | pass |\n|---|---|---|---|---|---|---|\n");
  else if (!o.json)
    std::printf("%-44s %-46s %13s %13s %10s %10s %-8s %s\n", "case", "quantity", "expected", "measured", "error",
                "tolerance", "kind", "pass");
  for (const Group& g : catalogue()) {
    if (!o.groups.empty() && std::find(o.groups.begin(), o.groups.end(), g.name) == o.groups.end()) continue;
    for (const CaseResult& r : g.run(*law)) {
      ++total;
      failed += !r.pass;
      if (o.json) {
        cases.push_back({{"name", r.name},
                         {"group", g.name},
                         {"quantity", r.quantity},
                         {"expected", r.expected},
                         {"measured", std::isfinite(r.measured) ? nlohmann::json(r.measured) : nlohmann::json()},
                         {"error", std::isfinite(r.error) ? nlohmann::json(r.error) : nlohmann::json()},
                         {"tolerance", r.tolerance},
                         {"tolerance_kind", kind_name(r.kind)},
                         {"pass", r.pass}});
      } else if (o.markdown) {
        std::string q;
        for (char c : r.quantity) q += (c == '|') ? std::string("\\|") : std::string(1, c);
        std::printf("| %s | %s | %.6g | %.6g | %.3g | %.3g %s | %s |\n", r.name.c_str(), q.c_str(), r.expected,
                    r.measured, r.error, r.tolerance, r.kind == Tolerance::relative ? "rel" : (r.kind == Tolerance::absolute ? "abs" : "min"),
                    r.pass ? "yes" : "**NO**");
      } else {
        std::printf("%-44s %-46s %13.6g %13.6g %10.3g %10.3g %-8s %s\n", r.name.c_str(), r.quantity.substr(0, 46).c_str(),
                    r.expected, r.measured, r.error, r.tolerance, kind_name(r.kind), r.pass ? "yes" : "NO");
        std::fflush(stdout);
      }
    }
  }
  if (o.json) {
    std::cout << nlohmann::json{{"law", o.law}, {"cases", cases}, {"passed", total - failed}, {"failed", failed}}.dump(2)
              << "\n";
  } else {
    std::printf("\nlaw %s: %d passed, %d failed\n", o.law.c_str(), total - failed, failed);
  }
  return failed ? 1 : 0;
}
}  // namespace

Runner add_verify(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* sub = app.add_subcommand("verify", "Run the verification catalogue (closed forms, Chung & Ooi 2011, bonds)");
  sub->add_option("--law", o->law, "Contact law to verify")->capture_default_str();
  sub->add_option("--group", o->groups, "Only these catalogue groups (repeatable)");
  sub->add_flag("--json", o->json, "Print JSON: {law, cases: [{name, quantity, expected, measured, tolerance, pass}]}");
  sub->add_flag("--markdown", o->markdown, "Print the table as Markdown (for the README)");
  sub->add_flag("--list-laws", o->list_laws, "List the registered contact laws");
  sub->add_flag("--list-groups", o->list_groups, "List the catalogue groups");
  return [sub, o] { return sub->parsed() ? run_verify(*o) : -1; };
}

}  // namespace shearbox
