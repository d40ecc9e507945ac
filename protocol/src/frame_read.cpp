#include "grainstorm/protocol/frame_read.hpp"

namespace grainstorm::protocol {

namespace {

using nlohmann::json;

Estimate estimate_from_json(const json& j) {
  return {j.at("mean").get<double>(), j.at("stderr").get<double>(),
          j.at("samples").get<std::int64_t>()};
}

std::optional<Estimate> optional_estimate(const json& averages, const char* key) {
  if (!averages.contains(key)) return std::nullopt;
  return estimate_from_json(averages.at(key));
}

ChargeStats charge_from_json(const json& j) {
  ChargeStats c;
  c.mean = j.at("mean").get<double>();
  c.mean_abs = j.at("mean_abs").get<double>();
  c.histogram.edges = j.at("histogram").at("edges").get<std::vector<double>>();
  c.histogram.counts = j.at("histogram").at("counts").get<std::vector<std::int64_t>>();
  return c;
}

}  // namespace

Frame frame_from_json(const json& doc) {
  Frame f;
  f.seq = doc.at("seq").get<std::int64_t>();
  f.step = doc.at("step").get<std::int64_t>();
  f.time = doc.at("time").get<double>();
  f.grains = doc.at("grains").get<std::int64_t>();
  f.waiting = doc.at("waiting").get<std::int64_t>();
  f.levitated = doc.at("levitated").get<std::int64_t>();
  f.collisions = doc.at("collisions").get<std::int64_t>();
  f.floor_hits = doc.at("floor_hits").get<std::int64_t>();
  f.max_overlap = doc.at("max_overlap").get<double>();
  f.kinetic_energy = doc.at("kinetic_energy").get<double>();
  f.bed_height = doc.at("bed_height").get<double>();
  f.phi = doc.at("profile").at("phi").get<std::vector<double>>();
  if (doc.contains("charge")) f.charge = charge_from_json(doc.at("charge"));
  if (doc.contains("removed")) f.removed = doc.at("removed").get<std::int64_t>();
  if (doc.contains("growing")) f.growing = doc.at("growing").get<std::int64_t>();
  return f;
}

Summary summary_from_json(const json& doc) {
  Summary s;
  s.steps = doc.at("steps").get<std::int64_t>();
  s.time = doc.at("time").get<double>();
  s.wall_seconds = doc.at("wall_seconds").get<double>();
  s.particle_steps_per_second = doc.at("particle_steps_per_second").get<double>();
  s.stopped = doc.at("stopped").get<bool>();
  s.measured_from = doc.value("measured_from", std::int64_t{0});
  s.contact_model = doc.at("contact_model").get<std::string>();
  s.effects = doc.at("effects").get<std::vector<std::string>>();
  s.frames = doc.at("frames").get<std::int64_t>();
  const json& averages = doc.at("averages");
  s.mean_abs_charge = optional_estimate(averages, "mean_abs_charge");
  s.mean_charge = optional_estimate(averages, "mean_charge");
  s.levitated = estimate_from_json(averages.at("levitated"));
  s.collision_rate = estimate_from_json(averages.at("collision_rate"));
  for (const json& e : averages.at("phi")) s.phi.push_back(estimate_from_json(e));
  s.last = frame_from_json(doc.at("last"));
  if (doc.contains("plateau")) {
    const json& p = doc.at("plateau");
    s.plateau = PlateauReport{p.at("reached").get<bool>(), p.at("mean").get<double>(),
                              estimate_from_json(p.at("drift"))};
  }
  return s;
}

}  // namespace grainstorm::protocol
