// Every catalogue group, run for every registered contact law: one test case per (group, law), named
// "catalogue: GROUP (law LAW)" so that a failing CTest test names both. The cases are enrolled from the
// catalogue and the law registry themselves, so a new group or a law added to AllLaws enrols itself;
// groups that cannot depend on the law (bond-only) run once, with the reference law.
#include <catch2/catch.hpp>

#include <deque>
#include <string>

#include "catalogue/catalogue.hpp"

using namespace dem;
using namespace dem::verification;

namespace {
constexpr const char* prefix = "catalogue: ";
constexpr const char* separator = " (law ";  // no comma: Catch reads one as "or" in a test spec

// The body of every enrolled case: its own name says which group and which law.
void run_named_case() {
  const std::string name = Catch::getResultCapture().getCurrentTestName();
  const auto cut = name.find(separator);
  REQUIRE(cut != std::string::npos);
  const std::string group_name = name.substr(std::string(prefix).size(), cut - std::string(prefix).size());
  const std::string law_name = name.substr(cut + std::string(separator).size());
  const auto law = make_law(law_name.substr(0, law_name.size() - 1));  // without the closing parenthesis
  REQUIRE(law);
  for (const CaseResult& r : group(group_name).run(*law)) {
    INFO(r.name << ": " << r.quantity << " expected " << r.expected << " measured " << r.measured << " error "
                 << r.error << " tolerance " << r.tolerance);
    CHECK(r.pass);
  }
}

struct Enrol {
  std::deque<std::string> names, tags;  // Catch keeps references to them
  Enrol() {
    for (const Group& g : catalogue()) {
      const std::vector<std::string> laws =
          g.law_independent ? std::vector<std::string>{std::string(reference_law_name)} : law_names();
      for (const std::string& law : laws) {
        names.push_back(prefix + g.name + separator + law + ")");
        tags.push_back("[verification][" + g.name + "][" + law + "]");
        Catch::AutoReg(Catch::makeTestInvoker(&run_named_case), CATCH_INTERNAL_LINEINFO, Catch::StringRef(),
                       Catch::NameAndTags{names.back(), tags.back()});
      }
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
