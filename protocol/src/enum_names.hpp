// The JSON spelling of the scene's enums, shared by reading and writing so they cannot drift apart.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "grainstorm/scene.hpp"
#include "json_reader.hpp"

namespace grainstorm::protocol {

template <class E>
using NameTable = std::array<std::pair<std::string_view, E>, 2>;

inline constexpr NameTable<Sides> kSidesNames{
    {{"periodic", Sides::periodic}, {"walls", Sides::walls}}};
inline constexpr NameTable<ContactModel> kContactModelNames{
    {{"walton-braun", ContactModel::walton_braun},
     {"spring-dashpot", ContactModel::spring_dashpot}}};
inline constexpr NameTable<ChargeRule> kChargeRuleNames{
    {{"share", ChargeRule::share}, {"erase", ChargeRule::erase}}};
inline constexpr NameTable<Reentry> kReentryNames{
    {{"immediate", Reentry::immediate}, {"wait", Reentry::wait}}};

template <class E>
E from_name(const Value& v, const NameTable<E>& table) {
  const std::string name = v.string();
  for (const auto& [spelling, value] : table) {
    if (name == spelling) return value;
  }
  v.fail("must be \"" + std::string(table[0].first) + "\" or \"" + std::string(table[1].first) +
         "\"");
}

template <class E>
std::string to_name(E value, const NameTable<E>& table) {
  for (const auto& [spelling, e] : table) {
    if (e == value) return std::string(spelling);
  }
  return {};
}

}  // namespace grainstorm::protocol
