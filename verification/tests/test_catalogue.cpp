// Every catalogue group, run for every registered contact law. Adding a law to AllLaws enrols it here.
#include <catch2/catch.hpp>

#include "catalogue/catalogue.hpp"

using namespace dem;
using namespace dem::verification;

namespace {
void run_group(const std::string& name, const AnyLaw& law) {
  for (const CaseResult& r : group(name).run(law)) {
    INFO(r.name << ": " << r.quantity << " expected " << r.expected << " measured " << r.measured << " error "
                 << r.error << " tolerance " << r.tolerance);
    CHECK(r.pass);
  }
}
}  // namespace

#define CATALOGUE_TEST(group_name)                                                       \
  TEMPLATE_LIST_TEST_CASE("catalogue: " group_name, "[verification][" group_name "]", AllLaws) { \
    run_group(group_name, AnyLaw{TestType{}});                                          \
  }

// Groups that cannot depend on the contact law run once, with the reference law.
#define LAW_INDEPENDENT_TEST(group_name)                                                      \
  TEST_CASE("catalogue: " group_name, "[verification][" group_name "]") {                     \
    REQUIRE(group(group_name).law_independent);                                                \
    run_group(group_name, *make_law(reference_law_name));                                      \
  }

CATALOGUE_TEST("hertz_static")
CATALOGUE_TEST("chung_ooi_1")
CATALOGUE_TEST("chung_ooi_2")
CATALOGUE_TEST("chung_ooi_3")
CATALOGUE_TEST("chung_ooi_4")
CATALOGUE_TEST("chung_ooi_5")
CATALOGUE_TEST("chung_ooi_6")
CATALOGUE_TEST("chung_ooi_7")
CATALOGUE_TEST("chung_ooi_8")
CATALOGUE_TEST("free_fall")
CATALOGUE_TEST("sliding_to_rolling")
CATALOGUE_TEST("energy")
CATALOGUE_TEST("convergence")
CATALOGUE_TEST("neighbours")
CATALOGUE_TEST("momentum")
CATALOGUE_TEST("symmetry")
CATALOGUE_TEST("frame_independence")
CATALOGUE_TEST("wall_limit")
LAW_INDEPENDENT_TEST("bond_stiffness")
LAW_INDEPENDENT_TEST("bond_strength")
LAW_INDEPENDENT_TEST("cantilever")
LAW_INDEPENDENT_TEST("objectivity")
LAW_INDEPENDENT_TEST("bond_energy")
LAW_INDEPENDENT_TEST("paper_bond")

TEST_CASE("every catalogue group has a test above", "[verification]") {
  const std::vector<std::string> listed = {
      "hertz_static", "chung_ooi_1", "chung_ooi_2", "chung_ooi_3", "chung_ooi_4", "chung_ooi_5",
      "chung_ooi_6", "chung_ooi_7", "chung_ooi_8", "free_fall", "sliding_to_rolling", "energy",
      "convergence", "neighbours", "momentum", "symmetry", "frame_independence", "wall_limit",
      "bond_stiffness", "bond_strength", "cantilever", "objectivity", "bond_energy", "paper_bond"};
  REQUIRE(catalogue().size() == listed.size());
  for (std::size_t k = 0; k < listed.size(); ++k) CHECK(catalogue()[k].name == listed[k]);
}
