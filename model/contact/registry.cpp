#include "contact/registry.hpp"

namespace dem {

namespace {
template <std::size_t I = 0>
std::optional<AnyLaw> find_law(std::string_view name, TensileDamping tensile) {
  if constexpr (I == std::tuple_size_v<AllLaws>) {
    return std::nullopt;
  } else {
    using L = std::tuple_element_t<I, AllLaws>;
    if (L::name == name) {
      L law;
      law.tensile = tensile;
      return AnyLaw{law};
    }
    return find_law<I + 1>(name, tensile);
  }
}
template <class Part>
PartDescription describe_part(std::string_view role) {
  return {role, Part::name, Part::history_doubles,
          std::vector<PartParameter>(Part::parameters.begin(), Part::parameters.end())};
}
}  // namespace

template <class L>
LawDescription describe_law() {
  LawDescription d{L::name, L::description, {}};
  if constexpr (requires { typename L::normal_part; })  // a composed law; any other has no parts to list
    d.parts = {describe_part<typename L::normal_part>("normal"), describe_part<typename L::damping_part>("damping"),
               describe_part<typename L::tangential_part>("tangential"),
               describe_part<typename L::rolling_part>("rolling")};
  return d;
}

std::vector<LawDescription> describe_laws() {
  std::vector<LawDescription> out;
  std::apply([&](auto... law) { (out.push_back(describe_law<decltype(law)>()), ...); }, AllLaws{});
  return out;
}

std::vector<std::string> law_names() {
  std::vector<std::string> out;
  std::apply([&](auto... law) { (out.emplace_back(decltype(law)::name), ...); }, AllLaws{});
  return out;
}

std::optional<AnyLaw> make_law(std::string_view name, TensileDamping tensile) { return find_law(name, tensile); }

std::string_view law_name(const AnyLaw& law) {
  return std::visit(
      [](const auto& l) {
        if constexpr (std::is_same_v<std::decay_t<decltype(l)>, PluginLaw>) return l.name();
        else return std::string_view(std::decay_t<decltype(l)>::name);
      },
      law);
}

TangentialSpring tangential_spring(const AnyLaw& law) {
  return std::visit(
      [](const auto& l) {
        if constexpr (std::is_same_v<std::decay_t<decltype(l)>, PluginLaw>) return l.spring();
        else return std::decay_t<decltype(l)>::spring;
      },
      law);
}

AnyLaw with_tensile(AnyLaw law, TensileDamping tensile) {
  std::visit([&](auto& l) { l.tensile = tensile; }, law);
  return law;
}

}  // namespace dem
