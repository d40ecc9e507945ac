#include "grainstorm/analysis/sweep_grid.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::analysis {

const char* rule_name(ChargeRule rule) {
  return rule == ChargeRule::share ? "share" : "erase";
}

const char* reentry_name(Reentry reentry) {
  return reentry == Reentry::immediate ? "immediate" : "wait";
}

const char* sides_name(Sides sides) {
  return sides == Sides::periodic ? "periodic" : "walls";
}

namespace {

template <class T>
std::vector<T> or_base(const std::vector<T>& axis, T base) {
  return axis.empty() ? std::vector<T>{base} : axis;
}

SweepPoint base_point(const Scene& s) {
  SweepPoint p;
  p.layers = derive(s).layers;
  p.levitation_charge = s.effects.field ? s.effects.field->levitation_charge : 0.0;
  p.rule = s.effects.charging ? s.effects.charging->rule : ChargeRule::share;
  p.reentry =
      s.effects.levitation_removal ? s.effects.levitation_removal->reentry : Reentry::immediate;
  p.box = s.box.x;
  p.sides = s.box.sides;
  return p;
}

// Only the axes the grid varies are written, so a base scene without a field stays without one.
nlohmann::json scene_doc(nlohmann::json doc, const SweepGrid& grid, const SweepPoint& p,
                         std::uint64_t seed) {
  if (!grid.layers.empty()) {
    doc["grains"].erase("count");
    doc["grains"].erase("initial");
    doc["grains"]["layers"] = p.layers;
  }
  if (!grid.levitation_charge.empty())
    doc["effects"]["field"]["levitation_charge"] = p.levitation_charge;
  if (!grid.rules.empty()) doc["effects"]["charging"]["rule"] = rule_name(p.rule);
  if (!grid.reentries.empty())
    doc["effects"]["levitation_removal"]["reentry"] = reentry_name(p.reentry);
  if (!grid.box.empty()) doc["box"]["x"] = doc["box"]["y"] = p.box;
  if (!grid.sides.empty()) doc["box"]["sides"] = sides_name(p.sides);
  if (grid.steps) doc["run"]["steps"] = *grid.steps;
  if (grid.warmup_steps) doc["run"]["warmup_steps"] = *grid.warmup_steps;
  if (grid.every) doc["output"]["every"] = *grid.every;
  if (grid.until_plateau) {
    Scene with;
    with.run.until_plateau = grid.until_plateau;
    doc["run"]["until"] = protocol::to_json(with)["run"]["until"];
  }
  doc["seed"] = seed;
  std::ostringstream name;
  name << doc.value("name", std::string("scene")) << "/L" << p.layers << "-Q" << p.levitation_charge
       << '-' << rule_name(p.rule) << '-' << reentry_name(p.reentry) << "-box" << p.box << '-'
       << sides_name(p.sides) << "-s" << seed;
  doc["name"] = name.str();
  return doc;
}

}  // namespace

SweepPlan expand(const nlohmann::json& base, const SweepGrid& grid) {
  const Scene base_scene = protocol::parse_scene(base);
  const SweepPoint b = base_point(base_scene);
  const nlohmann::json completed = protocol::to_json(base_scene);
  SweepPlan plan;
  for (Sides sides : or_base(grid.sides, b.sides))
    for (double box : or_base(grid.box, b.box))
      for (Reentry reentry : or_base(grid.reentries, b.reentry))
        for (ChargeRule rule : or_base(grid.rules, b.rule))
          for (double q : or_base(grid.levitation_charge, b.levitation_charge))
            for (double layers : or_base(grid.layers, b.layers))
              plan.points.push_back({layers, q, rule, reentry, box, sides});
  for (std::size_t pi = 0; pi < plan.points.size(); ++pi) {
    for (int k = 0; k < grid.seeds; ++k) {
      RunSpec run;
      run.index = static_cast<int>(plan.runs.size());
      run.point = static_cast<int>(pi);
      run.at = plan.points[pi];
      run.seed = grid.first_seed + static_cast<std::uint64_t>(k);
      const nlohmann::json doc = scene_doc(completed, grid, run.at, run.seed);
      try {
        run.scene = protocol::parse_scene(doc);
      } catch (const protocol::ValidationError& e) {
        throw protocol::ValidationError(
            e.path(), e.reason() + " (in " + doc["name"].get<std::string>() + ")");
      }
      plan.runs.push_back(std::move(run));
    }
  }
  return plan;
}

namespace {

// One number of a list, whole: "2abc", "", "inf" are refused with the token.
double list_number(const std::string& field, const std::string& item) {
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [stop, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc() || stop != end || !std::isfinite(value)) {
    throw std::invalid_argument("not a number: \"" + field + "\"" +
                                (field == item ? std::string() : " in " + item));
  }
  return value;
}

}  // namespace

std::vector<double> parse_number_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    std::vector<double> parts;
    std::stringstream fields(item);
    std::string field;
    while (std::getline(fields, field, ':')) parts.push_back(list_number(field, item));
    if (item.empty() || item.back() == ':') parts.push_back(list_number("", item));
    if (parts.size() == 1) {
      out.push_back(parts[0]);
    } else if (parts.size() != 3) {
      throw std::invalid_argument("expected a number or first:last:step, got " + item);
    } else if (parts[2] <= 0) {
      throw std::invalid_argument("the step of " + item + " must be > 0");
    } else if (parts[1] < parts[0]) {
      throw std::invalid_argument("a backwards range: " + item +
                                  " ends before it starts (first:last:step)");
    } else {
      // Counting steps, not accumulating them, so 0.1 steps land on their decimal values.
      const auto n = static_cast<long>(std::floor((parts[1] - parts[0]) / parts[2] + 1e-9));
      for (long i = 0; i <= n; ++i) out.push_back(parts[0] + static_cast<double>(i) * parts[2]);
    }
  }
  if (out.empty()) throw std::invalid_argument("empty list");
  return out;
}

}  // namespace grainstorm::analysis
