// The JSON spelling of the scene's enums, shared by reading and writing so they cannot drift apart.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "grainstorm/scene.hpp"
#include "json_reader.hpp"

namespace grainstorm::protocol {

template <class E, std::size_t N = 2>
using NameTable = std::array<std::pair<std::string_view, E>, N>;

inline constexpr NameTable<Sides> kSidesNames{
    {{"periodic", Sides::periodic}, {"walls", Sides::walls}}};
inline constexpr NameTable<ContactModel> kContactModelNames{
    {{"walton-braun", ContactModel::walton_braun},
     {"spring-dashpot", ContactModel::spring_dashpot}}};
inline constexpr NameTable<ChargeRule> kChargeRuleNames{
    {{"share", ChargeRule::share}, {"erase", ChargeRule::erase}}};
inline constexpr NameTable<Reentry> kReentryNames{
    {{"immediate", Reentry::immediate}, {"wait", Reentry::wait}}};
inline constexpr NameTable<TrajectoryFormat> kTrajectoryFormatNames{
    {{"gsd", TrajectoryFormat::gsd}, {"lammps", TrajectoryFormat::lammps}}};
inline constexpr NameTable<PlateauMetric, 4> kPlateauMetricNames{
    {{"mean_abs_charge", PlateauMetric::mean_abs_charge},
     {"levitated", PlateauMetric::levitated},
     {"bed_height", PlateauMetric::bed_height},
     {"kinetic_energy", PlateauMetric::kinetic_energy}}};

// "must be "a" or "b"", or "must be one of "a", "b", "c"".
template <class E, std::size_t N>
std::string spellings(const NameTable<E, N>& table) {
  if (N == 2) {
    return "must be \"" + std::string(table[0].first) + "\" or \"" + std::string(table[1].first) +
           "\"";
  }
  std::string text = "must be one of";
  for (std::size_t k = 0; k < N; ++k) {
    text += (k == 0 ? " \"" : ", \"") + std::string(table[k].first) + "\"";
  }
  return text;
}

template <class E, std::size_t N>
E from_name(const Value& v, const NameTable<E, N>& table) {
  const std::string name = v.string();
  for (const auto& [spelling, value] : table) {
    if (name == spelling) return value;
  }
  v.fail(spellings(table));
}

template <class E, std::size_t N>
std::string to_name(E value, const NameTable<E, N>& table) {
  for (const auto& [spelling, e] : table) {
    if (e == value) return std::string(spelling);
  }
  return {};
}

}  // namespace grainstorm::protocol
