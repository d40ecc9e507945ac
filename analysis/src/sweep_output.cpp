#include "grainstorm/analysis/sweep_output.hpp"

#include <limits>
#include <ostream>

namespace grainstorm::analysis {

namespace {

void point_columns(std::ostream& out, const SweepPoint& p) {
  out << p.layers << ',' << p.levitation_charge << ',' << rule_name(p.rule) << ','
      << reentry_name(p.reentry) << ',' << p.box << ',' << sides_name(p.sides);
}

// Empty cells for metrics a run does not have (charge metrics without charging).
void metric_columns(std::ostream& out, const std::vector<Metric>& metrics) {
  for (const std::string& name : metric_names()) {
    const Estimate* e = nullptr;
    for (const Metric& m : metrics)
      if (m.name == name) e = &m.value;
    if (e)
      out << ',' << e->mean << ',' << e->std_error;
    else
      out << ",,";
  }
}

void metric_header(std::ostream& out) {
  for (const std::string& name : metric_names()) out << ',' << name << ',' << name << "_se";
}

nlohmann::json estimate_json(const Estimate& e) {
  return {{"mean", e.mean}, {"stderr", e.std_error}, {"samples", e.samples}};
}

nlohmann::json point_json(const SweepPoint& p) {
  return {{"layers", p.layers},
          {"levitation_charge", p.levitation_charge},
          {"rule", rule_name(p.rule)},
          {"reentry", reentry_name(p.reentry)},
          {"box", p.box},
          {"sides", sides_name(p.sides)}};
}

nlohmann::json metrics_json(const std::vector<Metric>& metrics) {
  nlohmann::json j = nlohmann::json::object();
  for (const Metric& m : metrics) j[m.name] = estimate_json(m.value);
  return j;
}

nlohmann::json profiles_json(const std::vector<Profile>& profiles) {
  nlohmann::json j = nlohmann::json::object();
  for (const Profile& p : profiles) {
    nlohmann::json mean = nlohmann::json::array();
    nlohmann::json se = nlohmann::json::array();
    for (const Estimate& e : p.values) {
      mean.push_back(e.mean);
      se.push_back(e.std_error);
    }
    j[p.name] = {{"slice", p.slice}, {"mean", mean}, {"stderr", se}};
  }
  return j;
}

void precise(std::ostream& out) {
  out.precision(std::numeric_limits<double>::max_digits10);
}

// "reached", "cap" (the run went to its step cap first) or empty (no run.until.plateau).
const char* plateau_cell(const RunResult& r) {
  return !r.plateau_reached ? "" : *r.plateau_reached ? "reached" : "cap";
}

}  // namespace

void write_runs_csv_header(std::ostream& out) {
  out << "index,point,seed,layers,levitation_charge,rule,reentry,box,sides,grains,steps,time,wall_"
         "seconds,"
         "measured_from,plateau";
  metric_header(out);
  out << '\n';
}

void write_runs_csv_row(std::ostream& out, const RunSpec& spec, const RunResult& r) {
  precise(out);
  out << spec.index << ',' << spec.point << ',' << spec.seed << ',';
  point_columns(out, spec.at);
  out << ',' << r.grains << ',' << r.steps << ',' << r.time << ',' << r.wall_seconds << ','
      << r.measured_from << ',' << plateau_cell(r);
  metric_columns(out, r.metrics);
  out << '\n';
}

nlohmann::json run_json(const RunSpec& spec, const RunResult& r) {
  nlohmann::json j = result_json(r);
  j.update({{"index", spec.index},
            {"point", spec.point},
            {"seed", spec.seed},
            {"at", point_json(spec.at)},
            {"name", spec.scene.name}});
  return j;
}

nlohmann::json result_json(const RunResult& r) {
  return {{"index", r.index},
          {"grains", r.grains},
          {"steps", r.steps},
          {"time", r.time},
          {"wall_seconds", r.wall_seconds},
          {"measured_from", r.measured_from},
          {"plateau", plateau_cell(r)},
          {"metrics", metrics_json(r.metrics)},
          {"profiles", profiles_json(r.profiles)}};
}

RunResult run_from_json(const nlohmann::json& run) {
  const auto estimate = [](const nlohmann::json& e) {
    return Estimate{e.at("mean").get<double>(), e.at("stderr").get<double>(),
                    e.value("samples", std::int64_t{0})};
  };
  RunResult r;
  r.index = run.at("index").get<int>();
  r.grains = run.at("grains").get<std::int64_t>();
  r.steps = run.at("steps").get<std::int64_t>();
  r.time = run.at("time").get<double>();
  r.wall_seconds = run.at("wall_seconds").get<double>();
  r.measured_from = run.at("measured_from").get<std::int64_t>();
  const std::string plateau = run.at("plateau").get<std::string>();
  if (!plateau.empty()) r.plateau_reached = plateau == "reached";
  for (const auto& [name, e] : run.at("metrics").items()) r.metrics.push_back({name, estimate(e)});
  for (const auto& [name, p] : run.at("profiles").items()) {
    Profile profile{name, p.at("slice").get<double>(), {}};
    for (std::size_t k = 0; k < p.at("mean").size(); ++k)
      profile.values.push_back({p.at("mean")[k].get<double>(), p.at("stderr")[k].get<double>(), 0});
    r.profiles.push_back(std::move(profile));
  }
  return r;
}

void write_points_csv(std::ostream& out, const std::vector<PointResult>& points) {
  precise(out);
  out << "layers,levitation_charge,rule,reentry,box,sides,runs,runs_on_plateau,grains";
  metric_header(out);
  out << '\n';
  for (const PointResult& p : points) {
    point_columns(out, p.at);
    out << ',' << p.runs << ',' << p.runs_on_plateau << ',' << p.grains;
    metric_columns(out, p.metrics);
    out << '\n';
  }
}

nlohmann::json points_json(const std::vector<PointResult>& points) {
  nlohmann::json j = nlohmann::json::array();
  for (const PointResult& p : points)
    j.push_back({{"at", point_json(p.at)},
                 {"runs", p.runs},
                 {"runs_on_plateau", p.runs_on_plateau},
                 {"grains", p.grains},
                 {"metrics", metrics_json(p.metrics)},
                 {"profiles", profiles_json(p.profiles)}});
  return j;
}

nlohmann::json fits_json(const std::vector<DepthFit>& fits) {
  nlohmann::json j = nlohmann::json::array();
  for (const DepthFit& f : fits) {
    const FitResult& r = f.result;
    nlohmann::json group = point_json(f.group);
    group.erase("layers");
    nlohmann::json cov = nlohmann::json::array();
    for (Eigen::Index a = 0; a < r.covariance.rows(); ++a) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index b = 0; b < r.covariance.cols(); ++b) row.push_back(r.covariance(a, b));
      cov.push_back(row);
    }
    j.push_back({{"group", group},
                 {"metric", f.metric},
                 {"fit_eps", f.options.fit_eps},
                 {"shift", f.options.shift},
                 {"layers", f.layers},
                 {"y", f.y},
                 {"sigma", f.sigma},
                 {"alpha", {{"value", r.params.alpha}, {"stderr", r.sigma.alpha}}},
                 {"beta", {{"value", r.params.beta}, {"stderr", r.sigma.beta}}},
                 {"eps", {{"value", r.params.eps}, {"stderr", r.sigma.eps}}},
                 {"covariance", cov},
                 {"chi2", r.chi2},
                 {"dof", r.dof},
                 {"chi2_per_dof", r.chi2_per_dof()},
                 {"peak", r.peak ? nlohmann::json(*r.peak) : nlohmann::json(nullptr)},
                 {"peak_stderr", r.peak_sigma},
                 {"converged", r.converged},
                 {"message", r.message}});
  }
  return j;
}

void write_series_csv(std::ostream& out, const RunResult& r) {
  precise(out);
  out << "step,time,mean_abs_charge,levitated,removed,bed_height,waiting,growing\n";
  for (const SeriesSample& s : r.series)
    out << s.step << ',' << s.time << ',' << s.mean_abs_charge << ',' << s.levitated << ','
        << s.removed << ',' << s.bed_height << ',' << s.waiting << ',' << s.growing << '\n';
}

}  // namespace grainstorm::analysis
