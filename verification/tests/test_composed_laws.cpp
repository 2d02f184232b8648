// The composed laws (model/contact/composed_law.hpp): what the parts declare holds, and each part is
// the one that acts. The catalogue checks the laws' physics; these check the composition.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "contact/registry.hpp"
#include "io/parameters.hpp"

using namespace dem;

TEST_CASE("every configuration key a law's parts declare is in the parameter table, with its unit and range",
          "[verification]") {
  // Kills a part that names a key the configuration does not have, or states another unit or range.
  int checked = 0;
  for (const LawDescription& law : describe_laws())
    for (const PartDescription& part : law.parts)
      for (const PartParameter& p : part.parameters) {
        INFO(law.name << " / " << part.role << " part " << part.name << ": " << p.key);
        const io::Parameter* t = io::find_parameter(std::string(p.key));
        REQUIRE(t != nullptr);
        CHECK(t->unit == p.unit);
        CHECK(t->lo == p.lo);
        CHECK(t->hi == p.hi);
        ++checked;
      }
  CHECK(checked >= 2 * 7);  // the two Hertz-Mindlin laws: 2 normal, 1 damping, 2 tangential, 2 rolling keys
}

TEST_CASE("the two Hertz-Mindlin laws share their normal, damping and rolling parts and differ in the tangential one",
          "[verification]") {
  const auto laws = describe_laws();
  auto find = [&](std::string_view name) {
    const auto it = std::find_if(laws.begin(), laws.end(), [&](const LawDescription& d) { return d.name == name; });
    REQUIRE(it != laws.end());
    REQUIRE(it->parts.size() == 4);
    return *it;
  };
  const LawDescription total = find(HertzMindlinEDEM::name), incremental = find(HertzMindlinIncremental::name);
  for (std::size_t k = 0; k < 4; ++k) {
    INFO("part " << total.parts[k].role);
    CHECK((total.parts[k].name == incremental.parts[k].name) == (total.parts[k].role != "tangential"));
  }
  std::size_t history = 0;
  for (const auto& part : total.parts) history += part.history_doubles;
  CHECK(history == HertzMindlinEDEM::history_doubles);
  CHECK(history <= ContactHistory::capacity_doubles);
}

TEST_CASE("the rolling part is the one that makes the rolling moment: none without it, mu_r R* Fn with it",
          "[verification]") {
  // A law composed without rolling resistance ignores mu_r; the registered laws apply it. Same normal
  // force from both, so only the rolling part differs.
  using NoRollingLaw = ComposedLaw<HertzNormal, EdemDamping, MindlinTotalDisplacement, NoRolling>;
  PairParams p = PairParams::make(3e7, 1.2e7, 0.0, 0.5, 1.0, 0.2);
  ContactState s;
  s.overlap = 1e-5;
  s.Rstar = 0.004;
  s.mstar = 1e-3;
  s.dt = 1e-7;
  s.wrel_damping = Vec3(0, 4.0, 3.0);  // rolling about y, twist about n = z
  ContactHistory h1, h2;
  const ContactForce with = HertzMindlinEDEM{}.evaluate(p, s, h1), without = NoRollingLaw{}.evaluate(p, s, h2);
  CHECK(with.normal == without.normal);
  CHECK(without.rolling.norm() == 0.0);
  CHECK(with.rolling.y() == Approx(-0.2 * s.Rstar * with.normal).epsilon(1e-14));
  CHECK(with.rolling.x() == 0.0);
  CHECK(with.rolling.z() == 0.0);
  p.mu_r = 0.0;  // the paper's model
  CHECK(HertzMindlinEDEM{}.evaluate(p, s, h1).rolling.norm() == 0.0);
}
