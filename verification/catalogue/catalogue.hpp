#pragma once
// The verification catalogue: every closed-form or published check the project holds itself to.
// `shearbox verify` prints it; the Catch2 tests in verification/tests run the same cases and fail on
// any case that does not pass. Each case names its source in the group's file.
#include <functional>
#include <string>
#include <vector>

#include "contact/registry.hpp"
#include "experiments/impact.hpp"

namespace dem::verification {

// relative: |m - e| / |e| <= tol; absolute: |m - e| <= tol; at_least: m >= e (a precondition of a case,
// e.g. that a run really had collisions, reported so that a vacuous pass is visible).
enum class Tolerance { relative, absolute, at_least };

struct CaseResult {
  std::string name;      // e.g. "chung_ooi_1/glass"
  std::string quantity;  // what was measured, with unit
  double expected = 0.0, measured = 0.0, tolerance = 0.0;
  Tolerance kind = Tolerance::relative;
  double error = 0.0;
  bool pass = false;
};

CaseResult check(std::string name, std::string quantity, double expected, double measured, double tolerance,
                 Tolerance kind);
inline CaseResult check_rel(std::string name, std::string quantity, double expected, double measured, double tol) {
  return check(std::move(name), std::move(quantity), expected, measured, tol, Tolerance::relative);
}
inline CaseResult check_abs(std::string name, std::string quantity, double expected, double measured, double tol) {
  return check(std::move(name), std::move(quantity), expected, measured, tol, Tolerance::absolute);
}

CaseResult at_least(std::string name, std::string quantity, double minimum, double measured);

// A two-body impact, run by this code with a registered law or by a peer code (verification/peers).
using ImpactRunner = std::function<ImpactResult(const ImpactSetup&)>;

struct Group {
  std::string name, description;
  std::function<std::vector<CaseResult>(const AnyLaw&)> run;
  bool law_independent = false;  // its result cannot depend on the contact law (bond-only cases)
  // Groups of two-body impacts: the same cases through any impact runner (empty for other groups).
  std::function<std::vector<CaseResult>(const ImpactRunner&)> run_impacts = {};
};

// Groups in the order they are reported.
const std::vector<Group>& catalogue();  // the verification catalogue: every group of checks
const Group& group(const std::string& name);

// Group factories, one per file.
std::vector<Group> contact_groups();
std::vector<Group> integrator_groups();
std::vector<Group> system_groups();
std::vector<Group> bond_groups();
std::vector<Group> law_groups();

// The law-specific cases of `law` against the closed form of the history kind `assumed` (law_cases.cpp).
// The catalogue runs them with the law's own kind; the tests also run them with the other kind, which
// must fail, so that the cases really tell the laws apart.
std::vector<CaseResult> tangential_history_cases(const AnyLaw& law, TangentialSpring assumed);

}  // namespace dem::verification
