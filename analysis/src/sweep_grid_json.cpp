#include "grainstorm/analysis/sweep_grid_json.hpp"

#include <set>

#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::analysis {
namespace {

using nlohmann::json;
using protocol::ValidationError;

std::vector<double> numbers(const json& value, const std::string& path) {
  if (!value.is_array() || value.empty())
    throw ValidationError(path, "expected a non-empty array of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_number())
      throw ValidationError(path + "/" + std::to_string(i), "expected a number");
    out.push_back(value[i].get<double>());
  }
  return out;
}

template <class T>
std::vector<T> names(const json& value, const std::string& path, const char* first_name, T first,
                     const char* second_name, T second) {
  if (!value.is_array() || value.empty())
    throw ValidationError(path, "expected a non-empty array of names");
  std::vector<T> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string at = path + "/" + std::to_string(i);
    if (value[i] == first_name) {
      out.push_back(first);
    } else if (value[i] == second_name) {
      out.push_back(second);
    } else {
      throw ValidationError(
          at, std::string("expected \"") + first_name + "\" or \"" + second_name + "\"");
    }
  }
  return out;
}

std::int64_t positive(const json& value, const std::string& path, std::int64_t least) {
  if (!value.is_number_integer() || value.get<std::int64_t>() < least)
    throw ValidationError(path, "expected an integer of at least " + std::to_string(least));
  return value.get<std::int64_t>();
}

}  // namespace

SweepGrid grid_from_json(const json& grid, const std::string& where) {
  if (!grid.is_object()) throw ValidationError(where, "expected an object");
  static const std::set<std::string> known{"layers", "qstar",        "rule",  "reentry",
                                           "box",    "sides",        "seeds", "first_seed",
                                           "steps",  "warmup_steps", "every", "until_plateau"};
  SweepGrid g;
  for (const auto& [key, value] : grid.items()) {
    const std::string path = where + "/" + key;
    if (!known.contains(key)) throw ValidationError(path, "unknown member");
    if (key == "layers") g.layers = numbers(value, path);
    if (key == "qstar") g.levitation_charge = numbers(value, path);
    if (key == "box") g.box = numbers(value, path);
    if (key == "rule")
      g.rules = names(value, path, "share", ChargeRule::share, "erase", ChargeRule::erase);
    if (key == "reentry")
      g.reentries = names(value, path, "immediate", Reentry::immediate, "wait", Reentry::wait);
    if (key == "sides")
      g.sides = names(value, path, "periodic", Sides::periodic, "walls", Sides::walls);
    if (key == "seeds") g.seeds = static_cast<int>(positive(value, path, 1));
    if (key == "first_seed") g.first_seed = static_cast<std::uint64_t>(positive(value, path, 0));
    if (key == "steps") g.steps = positive(value, path, 1);
    if (key == "warmup_steps") g.warmup_steps = positive(value, path, 0);
    if (key == "every") g.every = positive(value, path, 1);
    if (key == "until_plateau") {
      if (!value.is_number() || value.get<double>() <= 0.0)
        throw ValidationError(path, "expected a positive relative tolerance");
      g.until_plateau = Plateau{};
      g.until_plateau->tolerance = value.get<double>();
    }
  }
  if (g.seeds > 100000) throw ValidationError(where + "/seeds", "at most 100000 seeds a point");
  return g;
}

json to_json(const SweepGrid& g) {
  json j = json::object();
  const auto list = [&](const char* key, const auto& values, auto name) {
    if (values.empty()) return;
    json a = json::array();
    for (const auto& v : values) a.push_back(name(v));
    j[key] = a;
  };
  const auto same = [](double v) { return v; };
  list("layers", g.layers, same);
  list("qstar", g.levitation_charge, same);
  list("box", g.box, same);
  list("rule", g.rules, rule_name);
  list("reentry", g.reentries, reentry_name);
  list("sides", g.sides, sides_name);
  j["seeds"] = g.seeds;
  j["first_seed"] = g.first_seed;
  if (g.steps) j["steps"] = *g.steps;
  if (g.warmup_steps) j["warmup_steps"] = *g.warmup_steps;
  if (g.every) j["every"] = *g.every;
  if (g.until_plateau) j["until_plateau"] = g.until_plateau->tolerance;
  return j;
}

}  // namespace grainstorm::analysis
