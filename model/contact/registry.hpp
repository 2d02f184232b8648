#pragma once
// The registry of contact laws. `AllLaws` is the one list: the simulation's law variant, the
// command-line names and the law-agnostic tests (verification/tests/per_law.hpp) all follow it.
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <variant>
#include <vector>

#include "contact/hertz_mindlin.hpp"
#include "contact/plugin_law.hpp"

namespace dem {

using AllLaws = std::tuple<HertzMindlinEDEM, HertzMindlinIncremental>;

template <class Tuple>
struct variant_of;
template <class... L>
struct variant_of<std::tuple<L...>> {
  static_assert((ContactLaw<L> && ...), "every registered law must satisfy ContactLaw");
  using type = std::variant<L..., PluginLaw>;  // and a law from a plug-in (plugin_law.hpp), never by name
};
using AnyLaw = variant_of<AllLaws>::type;

inline constexpr std::string_view reference_law_name = HertzMindlinEDEM::name;

std::vector<std::string> law_names();
// The law with that name and the given tensile-damping option, or nullopt if no law has the name.
std::optional<AnyLaw> make_law(std::string_view name, TensileDamping tensile = TensileDamping::keep);
std::string_view law_name(const AnyLaw& law);
TangentialSpring tangential_spring(const AnyLaw& law);
// The same law with the tensile-damping option set (every law has one).
AnyLaw with_tensile(AnyLaw law, TensileDamping tensile);

// What a registered law is composed of (composed_law.hpp): its parts in the order normal, damping,
// tangential, rolling, each with its name, history size and the configuration keys it reads (none
// for a law that is not a composition).
struct PartDescription {
  std::string_view role, name;
  std::size_t history_doubles;
  std::vector<PartParameter> parameters;
};
struct LawDescription {
  std::string_view name, description;
  std::vector<PartDescription> parts;
};
std::vector<LawDescription> describe_laws();

}  // namespace dem
