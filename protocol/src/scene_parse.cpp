// Scene JSON -> core Scene: strict reading (types, ranges, unknown keys), defaults from scene.hpp,
// then the core's cross-field check. The schema is documented in docs/scene.md.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "enum_names.hpp"
#include "grainstorm/protocol/json_text.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/resolution.hpp"
#include "json_reader.hpp"

namespace grainstorm::protocol {

namespace {

double positive(const Value& v) {
  const double x = v.number();
  if (!(x > 0)) v.fail("must be > 0");
  return x;
}

double non_negative(const Value& v) {
  const double x = v.number();
  if (!(x >= 0)) v.fail("must be >= 0");
  return x;
}

std::int64_t at_least(const Value& v, std::int64_t lo) {
  const std::int64_t n = v.integer();
  if (n < lo) v.fail("must be >= " + std::to_string(lo));
  return n;
}

// A [lo, hi) interval such as the levitation window.
std::array<double, 2> interval(const Value& v) {
  const auto range = v.numbers<2>();
  if (!(range[0] < range[1])) v.fail("lower bound must be < upper bound");
  return range;
}

template <class F>
void read(const ObjectReader& o, std::string_view key, F&& assign) {
  if (std::optional<Value> v = o.find(key)) assign(*v);
}

// Rejects `later` when `earlier` is also present (the combinations that contradict each other).
void exclusive(const ObjectReader& o, std::string_view earlier, std::string_view later) {
  if (o.has(earlier) && o.has(later)) {
    throw ValidationError(o.path_of(later), "cannot be combined with " + std::string(earlier));
  }
}

Box parse_box(const Value& v) {
  const ObjectReader o = v.object({"x", "y", "sides", "lid"});
  Box box;
  read(o, "x", [&](const Value& x) { box.x = positive(x); });
  read(o, "y", [&](const Value& y) { box.y = positive(y); });
  read(o, "sides", [&](const Value& s) { box.sides = from_name(s, kSidesNames); });
  read(o, "lid", [&](const Value& l) { box.lid = positive(l); });
  return box;
}

InitialGrain parse_initial_grain(const Value& v) {
  const ObjectReader o = v.object({"pos", "vel", "diameter", "top", "bottom"});
  InitialGrain g;
  g.pos = o.required("pos").numbers<3>();
  read(o, "vel", [&](const Value& x) { g.vel = x.numbers<3>(); });
  read(o, "diameter", [&](const Value& x) { g.diameter = positive(x); });
  read(o, "top", [&](const Value& x) { g.top = x.number(); });
  read(o, "bottom", [&](const Value& x) { g.bottom = x.number(); });
  return g;
}

std::vector<InitialGrain> parse_initial(const Value& v) {
  std::vector<InitialGrain> grains;
  for (const Value& item : v.array()) grains.push_back(parse_initial_grain(item));
  if (grains.empty()) v.fail("must not be empty");
  return grains;
}

// The paper counts 62 grains per monolayer of an 8 x 8 box; other boxes scale with the area.
std::int64_t count_from_layers(const Value& v, const Box& box) {
  const double layers = positive(v);
  const double count = std::round(layers * kGrainsPerMonolayer8x8 * (box.x * box.y) / 64.0);
  if (count < 1) v.fail("gives no grains in this box");
  if (!(count < 9.0e15)) v.fail("too many grains");
  return static_cast<std::int64_t>(count);
}

Grains parse_grains(const ObjectReader& top, const Box& box) {
  const ObjectReader o =
      top.required("grains").object({"count", "layers", "initial", "polydispersity"});
  exclusive(o, "count", "layers");
  exclusive(o, "count", "initial");
  exclusive(o, "layers", "initial");
  Grains grains;
  read(o, "count", [&](const Value& x) { grains.count = at_least(x, 1); });
  read(o, "layers", [&](const Value& x) { grains.count = count_from_layers(x, box); });
  read(o, "initial", [&](const Value& x) {
    grains.initial = parse_initial(x);
    grains.count = static_cast<std::int64_t>(grains.initial.size());
  });
  if (grains.count == 0) throw ValidationError(o.path(), "needs one of count, layers, initial");
  read(o, "polydispersity", [&](const Value& x) {
    grains.polydispersity = x.number();
    if (!(grains.polydispersity >= 0 && grains.polydispersity < 1)) x.fail("must be in [0, 1)");
  });
  return grains;
}

Contact parse_contact(const Value& v) {
  const ObjectReader o = v.object({"model", "restitution", "stiffness", "clamp"});
  Contact c;
  read(o, "model", [&](const Value& x) { c.model = from_name(x, kContactModelNames); });
  read(o, "restitution", [&](const Value& x) {
    c.restitution = x.number();
    if (!(c.restitution > 0 && c.restitution <= 1)) x.fail("must be in (0, 1]");
  });
  read(o, "stiffness", [&](const Value& x) { c.stiffness = positive(x); });
  read(o, "clamp", [&](const Value& x) { c.clamp = x.boolean(); });
  return c;
}

// Effects are objects whose presence switches them on; their parameters are optional.
template <class Effect, class F>
void read_effect(const ObjectReader& o, std::string_view key,
                 std::initializer_list<std::string_view> params, std::optional<Effect>& out,
                 F&& read_params) {
  read(o, key, [&](const Value& v) {
    const ObjectReader p = v.object(params);
    Effect effect;
    read_params(p, effect);
    out = effect;
  });
}

Effects parse_effects(const Value& v) {
  const ObjectReader o = v.object(
      {"gravity", "splash_floor", "vibrating_floor", "field", "charging", "levitation_removal"});
  exclusive(o, "splash_floor", "vibrating_floor");
  Effects e;
  read_effect(o, "gravity", {"g"}, e.gravity, [](const ObjectReader& p, Gravity& g) {
    read(p, "g", [&](const Value& x) { g.g = positive(x); });
  });
  read_effect(o, "splash_floor", {"v0"}, e.splash_floor, [](const ObjectReader& p, SplashFloor& s) {
    read(p, "v0", [&](const Value& x) { s.v0 = positive(x); });
  });
  read_effect(o, "vibrating_floor", {"amplitude", "frequency"}, e.vibrating_floor,
              [](const ObjectReader& p, VibratingFloor& f) {
                read(p, "amplitude", [&](const Value& x) { f.amplitude = non_negative(x); });
                read(p, "frequency", [&](const Value& x) { f.frequency = positive(x); });
              });
  read_effect(o, "field", {"levitation_charge"}, e.field, [](const ObjectReader& p, Field& f) {
    read(p, "levitation_charge", [&](const Value& x) { f.levitation_charge = positive(x); });
  });
  read_effect(o, "charging", {"rule"}, e.charging, [](const ObjectReader& p, Charging& c) {
    read(p, "rule", [&](const Value& x) { c.rule = from_name(x, kChargeRuleNames); });
  });
  read_effect(o, "levitation_removal", {"reentry"}, e.levitation_removal,
              [](const ObjectReader& p, LevitationRemoval& r) {
                read(p, "reentry",
                     [&](const Value& x) { r.reentry = from_name(x, kReentryNames); });
              });
  return e;
}

// `run.time` can only become a step count once dt is known, i.e. after the whole scene is read.
struct RunRead {
  Run run;
  std::optional<Value> time;
};

Plateau parse_plateau(const Value& v) {
  const ObjectReader o =
      v.object({"metric", "tolerance", "sustain", "min_frames", "warmup_fraction"});
  Plateau p;
  read(o, "metric", [&](const Value& x) { p.metric = from_name(x, kPlateauMetricNames); });
  read(o, "tolerance", [&](const Value& x) { p.tolerance = positive(x); });
  read(o, "sustain", [&](const Value& x) {
    p.sustain = x.number();
    if (!(p.sustain >= 0 && p.sustain < 1)) x.fail("must be in [0, 1)");
  });
  // 5 batch means a half need 10 frames for a standard error of the drift.
  read(o, "min_frames", [&](const Value& x) { p.min_frames = at_least(x, 10); });
  read(o, "warmup_fraction", [&](const Value& x) {
    p.warmup_fraction = x.number();
    if (!(p.warmup_fraction >= 0 && p.warmup_fraction < 1)) x.fail("must be in [0, 1)");
  });
  return p;
}

std::optional<Plateau> parse_until(const Value& v) {
  const ObjectReader o = v.object({"plateau"});
  if (std::optional<Value> p = o.find("plateau")) return parse_plateau(*p);
  return std::nullopt;
}

RunRead parse_run(const Value& v) {
  const ObjectReader o = v.object({"steps", "time", "dt", "steps_per_contact", "accuracy",
                                   "warmup_steps", "skin", "threads", "until"});
  exclusive(o, "steps", "time");
  exclusive(o, "dt", "accuracy");
  exclusive(o, "steps_per_contact", "accuracy");
  RunRead r;
  read(o, "steps", [&](const Value& x) { r.run.steps = at_least(x, 1); });
  read(o, "time", [&](const Value& x) {
    positive(x);
    r.time = x;
  });
  read(o, "dt", [&](const Value& x) { r.run.dt = positive(x); });
  read(o, "steps_per_contact", [&](const Value& x) { r.run.steps_per_contact = positive(x); });
  read(o, "accuracy", [&](const Value& x) {
    r.run.accuracy = positive(x);
    if (!(*r.run.accuracy < 1.0)) x.fail("must be < 1");
  });
  read(o, "warmup_steps", [&](const Value& x) { r.run.warmup_steps = at_least(x, 0); });
  read(o, "skin", [&](const Value& x) { r.run.skin = non_negative(x); });
  read(o, "threads", [&](const Value& x) { r.run.threads = static_cast<int>(at_least(x, 1)); });
  read(o, "until", [&](const Value& x) { r.run.until_plateau = parse_until(x); });
  return r;
}

// run.accuracy: the resolution that meets the target, chosen once the contact law is known.
void choose_steps_per_contact(Scene& scene) {
  try {
    scene.run.steps_per_contact =
        choose_resolution(scene.contact, *scene.run.accuracy).steps_per_contact;
  } catch (const std::domain_error& e) {
    throw ValidationError("/run/accuracy", e.what());
  }
}

// ceil(time / dt), forgiving the last-bit rounding of the division (time 1, dt 0.01: 100 steps).
std::int64_t steps_for_time(const Value& time, const Scene& scene) {
  const double steps = std::ceil(time.number() / derive(scene).dt * (1.0 - 1e-12));
  if (!(steps < 9.0e15)) time.fail("too many steps");
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(steps));
}

Trajectory parse_trajectory(const Value& v) {
  const ObjectReader o = v.object({"every", "format"});
  Trajectory t;
  read(o, "every", [&](const Value& x) { t.every = at_least(x, 1); });
  read(o, "format", [&](const Value& x) { t.format = from_name(x, kTrajectoryFormatNames); });
  return t;
}

Output parse_output(const Value& v) {
  const ObjectReader o =
      v.object({"every", "levitation_window", "histogram_bins", "histogram_range", "profile_slice",
                "profile_height", "trajectory"});
  Output out;
  read(o, "every", [&](const Value& x) { out.every = at_least(x, 1); });
  read(o, "levitation_window", [&](const Value& x) { out.levitation_window = interval(x); });
  read(o, "histogram_bins", [&](const Value& x) {
    const std::int64_t bins = at_least(x, 1);
    if (bins > 100000) x.fail("must be <= 100000");
    out.histogram_bins = static_cast<int>(bins);
  });
  read(o, "histogram_range", [&](const Value& x) { out.histogram_range = interval(x); });
  read(o, "profile_slice", [&](const Value& x) { out.profile_slice = positive(x); });
  read(o, "profile_height", [&](const Value& x) { out.profile_height = positive(x); });
  read(o, "trajectory", [&](const Value& x) { out.trajectory = parse_trajectory(x); });
  return out;
}

void parse_header(const ObjectReader& o, Scene& scene) {
  read(o, "version", [&](const Value& x) {
    if (x.integer() != 1) x.fail("unsupported version (must be 1)");
  });
  read(o, "name", [&](const Value& x) { scene.name = x.string(); });
  read(o, "seed", [&](const Value& x) { scene.seed = x.unsigned_integer(); });
}

void throw_first_problem(const Scene& scene) {
  const std::vector<SceneProblem> problems = check(scene);
  if (!problems.empty()) throw ValidationError(problems.front().path, problems.front().reason);
}

}  // namespace

ValidationError::ValidationError(std::string path, std::string reason)
    : std::runtime_error((path.empty() ? std::string("(document)") : path) + ": " + reason),
      path_(std::move(path)),
      reason_(std::move(reason)) {}

Scene parse_scene(const nlohmann::json& doc) {
  const ObjectReader o = Value(doc, "").object(
      {"version", "name", "seed", "box", "grains", "contact", "effects", "run", "output"});
  Scene scene;
  parse_header(o, scene);
  read(o, "box", [&](const Value& x) { scene.box = parse_box(x); });
  scene.grains = parse_grains(o, scene.box);
  read(o, "contact", [&](const Value& x) { scene.contact = parse_contact(x); });
  read(o, "effects", [&](const Value& x) { scene.effects = parse_effects(x); });
  RunRead run;
  read(o, "run", [&](const Value& x) { run = parse_run(x); });
  scene.run = run.run;
  read(o, "output", [&](const Value& x) { scene.output = parse_output(x); });
  if (scene.run.accuracy) choose_steps_per_contact(scene);
  if (run.time) scene.run.steps = steps_for_time(*run.time, scene);
  throw_first_problem(scene);
  return scene;
}

Scene parse_scene_text(std::string_view text) {
  nlohmann::json doc;
  try {
    doc = parse_json_text(text);
  } catch (const JsonTextError& e) {
    throw ValidationError(e.path(), e.reason());
  }
  return parse_scene(doc);
}

}  // namespace grainstorm::protocol
