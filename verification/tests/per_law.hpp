#pragma once
// Catch2 test cases enrolled once per registered contact law (contact/registry.hpp), named
// "NAME (law LAW)" and tagged [LAW], so that a failing CTest test names its law; a law added to the
// registry enrols itself in every such case.
#include <catch2/catch.hpp>

#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "contact/registry.hpp"

namespace dem::testing {

using LawCase = std::function<void(const AnyLaw& law, const std::string& law_name)>;

namespace detail {
struct Enrolled {
  LawCase body;
  std::string law;
};
inline std::map<std::string, Enrolled>& enrolled() {
  static std::map<std::string, Enrolled> cases;  // by full test name
  return cases;
}
inline std::deque<std::string>& kept_strings() {  // Catch keeps references to names and tags
  static std::deque<std::string> strings;
  return strings;
}
inline void run_enrolled() {
  const auto& e = enrolled().at(Catch::getResultCapture().getCurrentTestName());
  const auto law = make_law(e.law);
  REQUIRE(law);
  e.body(*law, e.law);
}
}  // namespace detail

constexpr const char* law_separator = " (law ";  // no comma: Catch reads one as "or" in a test spec

// Enrols `body` once for each of `laws` (every registered law by default); returns the test names.
inline std::vector<std::string> enrol_per_law(const std::string& name, const std::string& tags, LawCase body,
                                              const std::vector<std::string>& laws = law_names()) {
  std::vector<std::string> names;
  for (const std::string& law : laws) {
    auto& strings = detail::kept_strings();
    strings.push_back(name + law_separator + law + ")");
    const std::string& full = strings.back();
    strings.push_back(tags + "[" + law + "]");
    detail::enrolled().emplace(full, detail::Enrolled{body, law});
    Catch::AutoReg(Catch::makeTestInvoker(&detail::run_enrolled), CATCH_INTERNAL_LINEINFO, Catch::StringRef(),
                   Catch::NameAndTags{full, strings.back()});
    names.push_back(full);
  }
  return names;
}

}  // namespace dem::testing
