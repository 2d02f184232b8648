#include "catalogue/catalogue.hpp"

#include <cmath>
#include <stdexcept>

namespace dem::verification {

CaseResult check(std::string name, std::string quantity, double expected, double measured, double tolerance,
                 Tolerance kind) {
  CaseResult r{std::move(name), std::move(quantity), expected, measured, tolerance, kind, 0.0, false};
  const double diff = std::abs(measured - expected);
  r.error = kind == Tolerance::relative ? diff / std::abs(expected) : diff;
  r.pass = std::isfinite(r.error) && r.error <= tolerance;  // NaN never passes
  return r;
}

CaseResult at_least(std::string name, std::string quantity, double minimum, double measured) {
  CaseResult r{std::move(name), std::move(quantity), minimum, measured, 0.0, Tolerance::at_least, 0.0, false};
  r.error = measured >= minimum ? 0.0 : minimum - measured;
  r.pass = measured >= minimum;
  return r;
}

const std::vector<Group>& catalogue() {
  static const std::vector<Group> all = [] {
    std::vector<Group> g;
    for (auto part : {contact_groups(), law_groups(), integrator_groups(), system_groups(), bond_groups()})
      g.insert(g.end(), part.begin(), part.end());
    return g;
  }();
  return all;
}

const Group& group(const std::string& name) {
  for (const Group& g : catalogue())
    if (g.name == name) return g;
  throw std::out_of_range("no verification group named " + name);
}

}  // namespace dem::verification
