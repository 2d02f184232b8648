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

std::vector<LawDescription> describe_laws() {
  std::vector<LawDescription> out;
  std::apply(
      [&](auto... law) {
        (out.push_back({decltype(law)::name, decltype(law)::description,
                        {describe_part<typename decltype(law)::normal_part>("normal"),
                         describe_part<typename decltype(law)::damping_part>("damping"),
                         describe_part<typename decltype(law)::tangential_part>("tangential"),
                         describe_part<typename decltype(law)::rolling_part>("rolling")}}),
         ...);
      },
      AllLaws{});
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
