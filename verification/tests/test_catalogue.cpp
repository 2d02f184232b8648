// Every catalogue group, run for every registered contact law: one test case per (group, law), named
// "catalogue: GROUP (law LAW)" so that a failing CTest test names both. The cases are enrolled from the
// catalogue and the law registry themselves, so a new group or a law added to AllLaws enrols itself;
// groups that cannot depend on the law (bond-only) run once, with the reference law.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <cmath>

#include "catalogue/catalogue.hpp"
#include "catalogue/report.hpp"
#include "per_law.hpp"

using namespace dem;
using namespace dem::verification;

namespace {
// One case per (group, law), enrolled from the catalogue and the registry (per_law.hpp).
struct Enrol {
  std::vector<std::string> names;
  Enrol() {
    for (const Group& g : catalogue()) {
      const std::vector<std::string> laws =
          g.law_independent ? std::vector<std::string>{std::string(reference_law_name)} : law_names();
      const std::string group_name = g.name;
      const auto enrolled = dem::testing::enrol_per_law(
          "catalogue: " + g.name, "[verification][" + g.name + "]",
          [group_name](const AnyLaw& law, const std::string&) {
            for (const CaseResult& r : group(group_name).run(law)) {
              INFO(r.name << ": " << r.quantity << " expected " << r.expected << " measured " << r.measured
                          << " error " << r.error << " tolerance " << r.tolerance);
              CHECK(r.pass);
            }
          },
          laws);
      names.insert(names.end(), enrolled.begin(), enrolled.end());
    }
  }
};
const Enrol enrol;
}  // namespace

TEST_CASE("the catalogue's cases are enrolled once per law, and once for the law-independent groups", "[verification]") {
  std::size_t expected = 0;
  for (const Group& g : catalogue()) expected += g.law_independent ? 1 : law_names().size();
  CHECK(enrol.names.size() == expected);
  CHECK(law_names().size() >= 2);  // the law-agnostic groups really run more than one law
}

TEST_CASE("the law-specific cases tell the Hertz-Mindlin laws apart: each passes its own kind, fails the other",
          "[verification][tangential_history]") {
  for (const std::string& name : law_names()) {
    const AnyLaw law = *make_law(name);
    for (TangentialSpring kind : {TangentialSpring::total_displacement, TangentialSpring::incremental_force}) {
      const bool own = kind == tangential_spring(law);
      for (const CaseResult& r : tangential_history_cases(law, kind)) {
        INFO(name << " against the " << (kind == TangentialSpring::total_displacement ? "total" : "incremental")
                  << " closed form, " << r.name << ": expected " << r.expected << " measured " << r.measured);
        // The first case of each path (sticking at one overlap) is the same for both kinds; the others differ.
        if (own || r.name.ends_with("/stick"))
          CHECK(r.pass);
        else
          CHECK_FALSE(r.pass);
      }
    }
  }
  // Both kinds are registered, so the separation above is exercised in both directions.
  bool total = false, incremental = false;
  for (const std::string& name : law_names()) {
    const TangentialSpring k = tangential_spring(*make_law(name));
    total |= k == TangentialSpring::total_displacement;
    incremental |= k == TangentialSpring::incremental_force;
  }
  CHECK(total);
  CHECK(incremental);
}

namespace {
// A law whose force is not a number: every simulation with it trips the guard on non-finite loads.
void nan_force(const shearbox_pair_params*, const shearbox_contact_state*, shearbox_history*, int, shearbox_force* f) {
  f->normal = std::nan("");
  for (int k = 0; k < 3; ++k) f->tangential[k] = f->rolling[k] = 0.0;
}
double no_energy(const shearbox_pair_params*, const shearbox_contact_state*, const shearbox_history*) { return 0.0; }
const shearbox_law nan_law = {SHEARBOX_LAW_ABI_VERSION, "nan_law", "a force that is not a number",
                              SHEARBOX_TOTAL_DISPLACEMENT, nan_force, no_energy};
}  // namespace

TEST_CASE("a catalogue group whose simulation stops reports GROUP/stopped, and the groups after it still run",
          "[verification]") {
  dem::PluginLaw law;
  law.api = &nan_law;
  std::string out;
  const int failed = dem::verification::report_law(law, "nan_law", {"momentum", "symmetry"},
                                                   dem::verification::ReportFormat::json,
                                                   [&](const std::string& s) { out += s; });
  CHECK(failed > 1);
  CHECK(out.find("\"momentum/stopped\"") != std::string::npos);  // the 600-sphere cloud's guard, as one failed case
  CHECK(out.find("non-finite") != std::string::npos);             // with the guard's message
  CHECK(out.find("\"group\": \"symmetry\"") != std::string::npos);  // the next group ran
}
