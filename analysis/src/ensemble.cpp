#include "grainstorm/analysis/ensemble.hpp"

#include <algorithm>

#include "grainstorm/analysis/statistics.hpp"

namespace grainstorm::analysis {

const Estimate* PointResult::metric(const std::string& name) const {
  for (const Metric& m : metrics)
    if (m.name == name) return &m.value;
  return nullptr;
}

namespace {

std::vector<Metric> combine_metrics(const std::vector<const RunResult*>& runs) {
  std::vector<Metric> out;
  for (const std::string& name : metric_names()) {
    std::vector<Estimate> values;
    for (const RunResult* r : runs)
      if (const Estimate* e = r->metric(name)) values.push_back(*e);
    if (!values.empty()) out.push_back({name, combine(values)});
  }
  return out;
}

std::vector<Profile> combine_profiles(const std::vector<const RunResult*>& runs) {
  std::vector<Profile> out;
  for (const Profile& first : runs.front()->profiles) {
    Profile p{first.name, first.slice, {}};
    for (std::size_t k = 0; k < first.values.size(); ++k) {
      std::vector<Estimate> values;
      for (const RunResult* r : runs)
        for (const Profile& q : r->profiles)
          if (q.name == first.name && k < q.values.size()) values.push_back(q.values[k]);
      p.values.push_back(combine(values));
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

std::vector<PointResult> aggregate(const SweepPlan& plan, const std::vector<RunResult>& runs) {
  std::vector<PointResult> out;
  for (std::size_t pi = 0; pi < plan.points.size(); ++pi) {
    std::vector<const RunResult*> mine;
    for (std::size_t i = 0; i < plan.runs.size(); ++i)
      if (plan.runs[i].point == static_cast<int>(pi) && i < runs.size() && runs[i].steps > 0)
        mine.push_back(&runs[i]);
    if (mine.empty()) continue;
    PointResult p;
    p.at = plan.points[pi];
    p.runs = static_cast<int>(mine.size());
    for (const RunResult* r : mine) {
      p.grains += static_cast<double>(r->grains);
      p.runs_on_plateau += r->plateau_reached.value_or(false);
    }
    p.grains /= static_cast<double>(mine.size());
    p.metrics = combine_metrics(mine);
    p.profiles = combine_profiles(mine);
    out.push_back(std::move(p));
  }
  return out;
}

namespace {

bool same_group(const SweepPoint& a, const SweepPoint& b) {
  return a.levitation_charge == b.levitation_charge && a.rule == b.rule && a.reentry == b.reentry &&
         a.box == b.box && a.sides == b.sides;
}

DepthFit fit_one(const std::vector<const PointResult*>& group, const std::string& metric,
                 const FitOptions& options) {
  DepthFit f;
  f.group = group.front()->at;
  f.metric = metric;
  f.options = options;
  for (const PointResult* p : group) {
    const Estimate* e = p->metric(metric);
    if (!e) continue;
    f.layers.push_back(p->at.layers);
    f.y.push_back(e->mean);
    f.sigma.push_back(e->std_error);
  }
  f.result = fit_eq3(f.layers, f.y, f.sigma, options);
  return f;
}

}  // namespace

std::vector<DepthFit> fit_depth_groups(const std::vector<PointResult>& points) {
  std::vector<DepthFit> out;
  std::vector<bool> used(points.size(), false);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (used[i]) continue;
    std::vector<const PointResult*> group;
    for (std::size_t j = i; j < points.size(); ++j) {
      if (!same_group(points[i].at, points[j].at)) continue;
      used[j] = true;
      group.push_back(&points[j]);
    }
    std::sort(group.begin(), group.end(), [](const PointResult* a, const PointResult* b) {
      return a->at.layers < b->at.layers;
    });
    if (group.size() < 5) continue;  // three parameters need a few more depths to mean anything
    FitOptions free_eps;
    FitOptions paper_eps;
    paper_eps.fit_eps = false;
    paper_eps.start.eps = 0.7;
    FitOptions shifted;
    shifted.shift = 3.0;
    if (group.front()->metric("mean_abs_charge")) {
      out.push_back(fit_one(group, "mean_abs_charge", free_eps));
      out.push_back(fit_one(group, "mean_abs_charge", paper_eps));
    }
    out.push_back(fit_one(group, "levitated", shifted));
    out.push_back(fit_one(group, "collisions_per_area", free_eps));
  }
  return out;
}

}  // namespace grainstorm::analysis
