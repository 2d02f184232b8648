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
  bool json = false, markdown = false, list_laws = false, list_groups = false, all_laws = false;
};

const char* short_kind(dem::verification::Tolerance k) {
  return k == dem::verification::Tolerance::relative ? "rel" : (k == dem::verification::Tolerance::absolute ? "abs" : "min");
}
std::string escaped(const std::string& text) {
  std::string q;
  for (char c : text) q += (c == '|') ? std::string("\\|") : std::string(1, c);
  return q;
}

// One Markdown table of the whole catalogue with a column per registered law: each cell the measured
// value and its error, or FAIL. Exit status 1 if any law fails any case.
int markdown_all_laws() {
  using namespace dem::verification;
  const auto names = dem::law_names();
  std::vector<std::vector<std::pair<std::string, CaseResult>>> per_law;  // (group, result) per law
  std::vector<int> failed(names.size(), 0);
  for (std::size_t l = 0; l < names.size(); ++l) {
    const auto law = dem::make_law(names[l]);
    per_law.emplace_back();
    for (const Group& g : catalogue())
      for (const CaseResult& r : g.run(*law)) {
        per_law.back().emplace_back(g.name, r);
        failed[l] += !r.pass;
      }
  }
  std::printf("| case | quantity | expected | tolerance |");
  for (const auto& n : names) std::printf(" `%s`: measured (error) |", n.c_str());
  std::printf("\n|---|---|---|---|");
  for (std::size_t l = 0; l < names.size(); ++l) std::printf("---|");
  std::printf("\n");
  const auto& first = per_law.front();
  for (std::size_t k = 0; k < first.size(); ++k) {
    const CaseResult& r = first[k].second;
    std::printf("| %s | %s | %.6g | %.3g %s |", r.name.c_str(), escaped(r.quantity).c_str(), r.expected, r.tolerance,
                short_kind(r.kind));
    for (std::size_t l = 0; l < names.size(); ++l) {
      const bool same = k < per_law[l].size() && per_law[l][k].second.name == r.name;
      if (!same) {
        std::printf(" (not run) |");
        continue;
      }
      const CaseResult& m = per_law[l][k].second;
      std::printf(" %.6g (%.3g)%s |", m.measured, m.error, m.pass ? "" : " **FAIL**");
    }
    std::printf("\n");
  }
  std::printf("\n");
  bool any = false;
  for (std::size_t l = 0; l < names.size(); ++l) {
    std::printf("%slaw `%s`: %zu passed, %d failed", l ? "; " : "", names[l].c_str(), per_law[l].size() - failed[l], failed[l]);
    any = any || failed[l] > 0;
  }
  std::printf("\n");
  return any ? 1 : 0;
}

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
  if (o.all_laws) {
    if (!o.markdown || o.json || !o.groups.empty()) {
      std::cerr << "shearbox verify: --all-laws goes with --markdown only (the whole catalogue, a column per law)\n";
      return 2;
    }
    return markdown_all_laws();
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
        std::printf("| %s | %s | %.6g | %.6g | %.3g | %.3g %s | %s |\n", r.name.c_str(), escaped(r.quantity).c_str(),
                    r.expected, r.measured, r.error, r.tolerance, short_kind(r.kind), r.pass ? "yes" : "**NO**");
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
  sub->add_flag("--markdown", o->markdown, "Print the table as Markdown");
  sub->add_flag("--all-laws", o->all_laws,
                "With --markdown: one table of the whole catalogue, a column per registered law (docs/verification.md)");
  sub->add_flag("--list-laws", o->list_laws, "List the registered contact laws");
  sub->add_flag("--list-groups", o->list_groups, "List the catalogue groups");
  return [sub, o] { return sub->parsed() ? run_verify(*o) : -1; };
}

}  // namespace shearbox
