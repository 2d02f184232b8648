// `shearbox verify`: runs the verification catalogue (catalogue/report.hpp) for one contact law, or
// for all of them, and prints the report. Exit status 1 if any case fails. With --peer, the two-body
// groups run in a peer code instead (verification/peers), optionally against a stored expectation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "catalogue/catalogue.hpp"
#include "catalogue/report.hpp"
#include "commands/commands.hpp"
#include "core/text.hpp"
#include "peers/peers.hpp"
#include "plugins/plugin_loader.hpp"

namespace shearbox {

namespace {
struct VerifyOptions {
  std::string law = std::string(dem::reference_law_name);
  std::vector<std::string> groups;
  bool json = false, markdown = false, list_laws = false, list_groups = false, all_laws = false, describe_laws = false;
  std::string peer, expect, peer_dir, plugin;
  bool expectation = false;
};

void print(const std::string& text) {
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

// The expectation file of --expect: lines "CASE pass" or "CASE fail"; '#' starts a comment.
std::map<std::string, bool> read_expectation(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("--expect " + path + ": cannot read the file");
  std::map<std::string, bool> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream row(line);
    std::string name, verdict;
    if (!(row >> name)) continue;
    if (!(row >> verdict) || (verdict != "pass" && verdict != "fail"))
      throw std::runtime_error("--expect " + path + " line " + std::to_string(n) + ": \"" + line +
                               "\" is not \"CASE pass\" or \"CASE fail\"");
    out[name] = verdict == "pass";
  }
  return out;
}

int run_peer(const VerifyOptions& o) {
  using dem::formatted;
  using namespace dem::verification;
  namespace fs = std::filesystem;
  const auto& names = peers::peer_names();
  if (std::find(names.begin(), names.end(), o.peer) == names.end()) {
    std::cerr << "shearbox verify: --peer " << o.peer << " is not a known peer; allowed: liggghts, lammps\n";
    return 2;
  }
  const std::string exe = peers::find_executable(o.peer);
  if (exe.empty()) {
    std::cerr << "shearbox verify: --peer " << o.peer << ": its executable (" << (o.peer == "lammps" ? "lmp" : "liggghts")
              << ") is not on PATH; install Debian's package " << o.peer << " (bash scripts/setup.sh installs both)\n";
    return 2;
  }
  std::map<std::string, bool> expected;
  if (!o.expect.empty()) {
    try {
      expected = read_expectation(o.expect);
    } catch (const std::exception& e) {
      std::cerr << "shearbox verify: " << e.what() << "\n";
      return 2;
    }
  }
  const bool temporary = o.peer_dir.empty();
  const fs::path dir = temporary ? fs::temp_directory_path() / ("shearbox-peer-" + std::to_string(getpid())) : fs::path(o.peer_dir);
  fs::create_directories(dir);
  peers::PeerRunner runner(o.peer, exe, dir.string());
  const ImpactRunner run = [&runner](const dem::ImpactSetup& s) { return runner(s); };
  std::vector<std::pair<std::string, CaseResult>> rows;  // (group, case)
  for (const Group& g : catalogue()) {
    if (!g.run_impacts) continue;
    if (!o.groups.empty() && std::find(o.groups.begin(), o.groups.end(), g.name) == o.groups.end()) continue;
    for (const CaseResult& r : g.run_impacts(run)) rows.emplace_back(g.name, r);
  }
  if (temporary) fs::remove_all(dir);

  int failed = 0;
  for (const auto& [g, r] : rows) failed += !r.pass;
  if (o.expectation) {
    print("# shearbox verify --peer " + o.peer + " --expectation: which catalogue cases the peer passes\n");
    for (const auto& [g, r] : rows) print(r.name + (r.pass ? " pass\n" : " fail\n"));
  } else if (o.json) {
    nlohmann::json cases = nlohmann::json::array();
    for (const auto& [g, r] : rows)
      cases.push_back({{"name", r.name}, {"group", g}, {"quantity", r.quantity}, {"expected", r.expected},
                       {"measured", std::isfinite(r.measured) ? nlohmann::json(r.measured) : nlohmann::json()},
                       {"error", std::isfinite(r.error) ? nlohmann::json(r.error) : nlohmann::json()},
                       {"tolerance", r.tolerance}, {"pass", r.pass}, {"note", peers::design_note(o.peer, r.name)}});
    print(nlohmann::json{{"peer", o.peer}, {"executable", exe}, {"cases", cases}, {"passed", rows.size() - failed},
                         {"failed", failed}, {"errors", runner.errors()}}.dump(2) + "\n");
  } else {
    const bool md = o.markdown;
    print(md ? "| case | quantity | expected | " + o.peer + ": measured | error | tolerance | pass | note |\n|---|---|---|---|---|---|---|---|\n"
             : formatted("%-44s %-40s %13s %13s %10s %10s %-5s %s\n", "case", "quantity", "expected", "measured",
                         "error", "tolerance", "pass", "note"));
    for (const auto& [g, r] : rows) {
      const std::string note = r.pass ? "" : peers::design_note(o.peer, r.name);
      print(md ? formatted("| %s | %s | %.6g | %.6g | %.3g | %.3g | %s | %s |\n", r.name.c_str(), r.quantity.c_str(),
                           r.expected, r.measured, r.error, r.tolerance, r.pass ? "yes" : "**no**", note.c_str())
               : formatted("%-44s %-40s %13.6g %13.6g %10.3g %10.3g %-5s %s\n", r.name.c_str(),
                           r.quantity.substr(0, 40).c_str(), r.expected, r.measured, r.error, r.tolerance,
                           r.pass ? "yes" : "NO", note.c_str()));
    }
    print(formatted("\npeer %s (%s): %zu passed, %d failed\n", o.peer.c_str(), exe.c_str(), rows.size() - failed, failed));
    for (const std::string& e : runner.errors()) print("  not measured: " + e + "\n");
  }
  if (o.expect.empty()) return failed ? 1 : 0;
  // Against the stored expectation: any case whose verdict changed, or that appeared or went, is reported.
  int changed = 0;
  for (const auto& [g, r] : rows) {
    const auto it = expected.find(r.name);
    if (it == expected.end()) {
      std::cerr << "shearbox verify: " << r.name << ": not in " << o.expect << " (" << (r.pass ? "passes" : "fails") << ")\n";
      ++changed;
    } else if (it->second != r.pass) {
      std::cerr << "shearbox verify: " << r.name << ": " << o.expect << " says " << (it->second ? "pass" : "fail")
                << ", the peer now " << (r.pass ? "passes" : "fails") << " (" << r.quantity << ": expected " << r.expected
                << ", measured " << r.measured << ")\n";
      ++changed;
    }
    expected.erase(r.name);
  }
  for (const auto& [name, pass] : expected) {
    std::cerr << "shearbox verify: " << name << ": in " << o.expect << " but not run\n";
    ++changed;
  }
  if (changed) std::cerr << "shearbox verify: --peer " << o.peer << ": " << changed << " case(s) differ from " << o.expect << "\n";
  return changed ? 1 : 0;
}

int run_verify(const VerifyOptions& o) {
  using namespace dem::verification;
  if (!o.peer.empty()) return run_peer(o);
  if (o.list_laws) {
    for (const auto& n : dem::law_names()) std::cout << n << "\n";
    return 0;
  }
  if (o.describe_laws) {
    for (const auto& law : dem::describe_laws()) {
      std::cout << law.name << ": " << law.description << "\n";
      for (const auto& part : law.parts) {
        std::cout << "  " << part.role << ": " << part.name << " (history: " << part.history_doubles << " doubles)\n";
        for (const auto& p : part.parameters)
          std::cout << "    " << p.key << " [" << p.unit << "] in " << p.lo << " .. " << p.hi << ": " << p.meaning << "\n";
      }
    }
    return 0;
  }
  std::optional<dem::AnyLaw> plugin;
  if (!o.plugin.empty()) {
    if (!o.peer.empty()) {
      std::cerr << "shearbox verify: --plugin and --peer exclude each other (a plug-in is verified as a law)\n";
      return 2;
    }
    try {
      plugin = load_plugin_law(o.plugin);
    } catch (const std::exception& e) {
      std::cerr << "shearbox verify: " << e.what() << "\n";
      return 2;
    }
  }
  if (o.all_laws) {
    if (!o.markdown || o.json || !o.groups.empty()) {
      std::cerr << "shearbox verify: --all-laws goes with --markdown only (the whole catalogue, a column per law)\n";
      return 2;
    }
    return report_all_laws_markdown(print, plugin ? std::vector<dem::AnyLaw>{*plugin} : std::vector<dem::AnyLaw>{}) ? 1 : 0;
  }
  if (o.list_groups) {
    for (const Group& g : catalogue()) std::cout << g.name << "  " << g.description << "\n";
    return 0;
  }
  const auto law = plugin ? plugin : dem::make_law(o.law);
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
  return report_law(*law, std::string(dem::law_name(*law)), o.groups, format, print) ? 1 : 0;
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
  sub->add_flag("--describe-laws", o->describe_laws,
                "List each registered law's parts (normal, damping, tangential, rolling), with the configuration "
                "keys each reads");
  sub->add_flag("--list-groups", o->list_groups, "List the catalogue groups");
  sub->add_option("--peer", o->peer,
                  "Run the two-body groups (Chung & Ooi tests 1-8) in a peer code instead: liggghts or lammps "
                  "(docs/verification.md, peer codes)");
  sub->add_option("--expect", o->expect,
                  "With --peer: compare which cases pass with this file (lines \"CASE pass|fail\"); exit 1 on any change");
  sub->add_flag("--expectation", o->expectation, "With --peer: print which cases pass, in the --expect format");
  sub->add_option("--plugin", o->plugin,
                  "Verify the contact law of this plug-in (a shared library with the C ABI of model/contact/law_abi.h) "
                  "instead of --law; with --all-laws --markdown, add its column (docs/add-a-contact-law.md)");
  sub->add_option("--peer-dir", o->peer_dir, "With --peer: keep each impact's deck, data and trajectory here");
  return [sub, o] { return sub->parsed() ? run_verify(*o) : -1; };
}

}  // namespace shearbox
