#include "catalogue/report.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>

#include <nlohmann/json.hpp>

#include "contact/registry.hpp"
#include "core/text.hpp"

namespace dem::verification {

namespace {
const char* short_kind(Tolerance k) {
  return k == Tolerance::relative ? "rel" : (k == Tolerance::absolute ? "abs" : "min");
}
const char* kind_name(Tolerance k) {
  switch (k) {
    case Tolerance::relative: return "relative";
    case Tolerance::absolute: return "absolute";
    case Tolerance::at_least: return "at_least";
  }
  return "?";
}
// A group's cases; a group that stops (a guard of the simulation, or any other error) reports one failed
// case "<group>/stopped" with the message, and the groups after it still run.
std::vector<CaseResult> run_group(const Group& g, const AnyLaw& law) {
  try {
    return g.run(law);
  } catch (const std::exception& e) {
    CaseResult r;
    r.name = g.name + "/stopped";
    r.quantity = std::string("the group ran to its end (stopped: ") + e.what() + ")";
    r.expected = 1.0;
    r.measured = 0.0;
    r.kind = Tolerance::absolute;
    r.error = 1.0;
    r.pass = false;
    return {r};
  }
}
std::string escaped(const std::string& text) {
  std::string q;
  for (char c : text) q += (c == '|') ? std::string("\\|") : std::string(1, c);
  return q;
}
}  // namespace

int report_law(const AnyLaw& law, const std::string& law_name, const std::vector<std::string>& groups,
               ReportFormat format, const std::function<void(const std::string&)>& write) {
  nlohmann::json cases = nlohmann::json::array();
  int failed = 0, total = 0;
  if (format == ReportFormat::markdown)
    write("| case | quantity | expected | measured | error | tolerance | pass |\n|---|---|---|---|---|---|---|\n");
  else if (format == ReportFormat::table)
    write(formatted("%-44s %-46s %13s %13s %10s %10s %-8s %s\n", "case", "quantity", "expected", "measured", "error",
                    "tolerance", "kind", "pass"));
  for (const Group& g : catalogue()) {
    if (!groups.empty() && std::find(groups.begin(), groups.end(), g.name) == groups.end()) continue;
    for (const CaseResult& r : run_group(g, law)) {
      ++total;
      failed += !r.pass;
      if (format == ReportFormat::json) {
        cases.push_back({{"name", r.name},
                         {"group", g.name},
                         {"quantity", r.quantity},
                         {"expected", r.expected},
                         {"measured", std::isfinite(r.measured) ? nlohmann::json(r.measured) : nlohmann::json()},
                         {"error", std::isfinite(r.error) ? nlohmann::json(r.error) : nlohmann::json()},
                         {"tolerance", r.tolerance},
                         {"tolerance_kind", kind_name(r.kind)},
                         {"pass", r.pass}});
      } else if (format == ReportFormat::markdown) {
        write(formatted("| %s | %s | %.6g | %.6g | %.3g | %.3g %s | %s |\n", r.name.c_str(), escaped(r.quantity).c_str(),
                        r.expected, r.measured, r.error, r.tolerance, short_kind(r.kind), r.pass ? "yes" : "**NO**"));
      } else {
        write(formatted("%-44s %-46s %13.6g %13.6g %10.3g %10.3g %-8s %s\n", r.name.c_str(),
                        r.quantity.substr(0, 46).c_str(), r.expected, r.measured, r.error, r.tolerance, kind_name(r.kind),
                        r.pass ? "yes" : "NO"));
        if (r.name == g.name + "/stopped") write("  " + r.quantity + "\n");
      }
    }
  }
  if (format == ReportFormat::json)
    write(nlohmann::json{{"law", law_name}, {"cases", cases}, {"passed", total - failed}, {"failed", failed}}.dump(2) + "\n");
  else
    write(formatted("\nlaw %s: %d passed, %d failed\n", law_name.c_str(), total - failed, failed));
  return failed;
}

int report_all_laws_markdown(const std::function<void(const std::string&)>& write, const std::vector<AnyLaw>& extra) {
  std::vector<AnyLaw> laws;
  for (const auto& n : law_names()) laws.push_back(*make_law(n));
  laws.insert(laws.end(), extra.begin(), extra.end());
  std::vector<std::string> names;
  for (const AnyLaw& l : laws) names.emplace_back(law_name(l));
  // Per law, its results by case name; the rows are the cases in catalogue order, group by group, each
  // group's cases as any law reported them (a group that stopped for one law has only GROUP/stopped there).
  std::vector<std::map<std::string, CaseResult>> per_law(names.size());
  std::vector<const CaseResult*> rows;  // the first law's result that names each row
  std::vector<int> failed(names.size(), 0);
  std::vector<std::size_t> counted(names.size(), 0);
  for (const Group& g : catalogue()) {
    std::vector<std::vector<CaseResult>> results;
    for (std::size_t l = 0; l < names.size(); ++l) results.push_back(run_group(g, laws[l]));
    for (std::size_t l = 0; l < names.size(); ++l)
      for (CaseResult& r : results[l]) {
        failed[l] += !r.pass;
        ++counted[l];
        const auto [it, fresh] = per_law[l].emplace(r.name, std::move(r));
        const bool new_row = std::none_of(rows.begin(), rows.end(), [&](const CaseResult* q) { return q->name == it->first; });
        if (fresh && new_row) rows.push_back(&it->second);
      }
  }
  std::string t = "| case | quantity | expected | tolerance |";
  for (const auto& n : names) t += " `" + n + "`: measured (error) |";
  t += "\n|---|---|---|---|";
  for (std::size_t l = 0; l < names.size(); ++l) t += "---|";
  t += "\n";
  for (const CaseResult* row : rows) {
    const CaseResult& r = *row;
    t += formatted("| %s | %s | %.6g | %.3g %s |", r.name.c_str(), escaped(r.quantity).c_str(), r.expected, r.tolerance,
                   short_kind(r.kind));
    for (std::size_t l = 0; l < names.size(); ++l) {
      const auto it = per_law[l].find(r.name);
      if (it == per_law[l].end()) {
        t += " (not run) |";
        continue;
      }
      const CaseResult& m = it->second;
      // A law-specific case holds each law to its own closed form: say so where it differs from the row's.
      const std::string own = m.expected == r.expected ? "" : formatted("; expected %.6g for this law", m.expected);
      t += formatted(" %.6g (%.3g%s)%s |", m.measured, m.error, own.c_str(), m.pass ? "" : " **FAIL**");
    }
    t += "\n";
  }
  t += "\n";
  int any = 0;
  for (std::size_t l = 0; l < names.size(); ++l) {
    t += formatted("%slaw `%s`: %zu passed, %d failed", l ? "; " : "", names[l].c_str(), counted[l] - failed[l],
                   failed[l]);
    any += failed[l];
  }
  write(t + "\n");
  return any;
}

}  // namespace dem::verification
