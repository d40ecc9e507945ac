// Scene parsing: every kind of rejection names its JSON pointer and reason; defaults and derived
// counts are filled in.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::protocol {
namespace {

using nlohmann::json;

json minimal() {
  return json::parse(R"({"grains": {"count": 10}})");
}

struct Rejection {
  std::string path;
  std::string reason;
};

Rejection rejection_of(const json& doc) {
  try {
    parse_scene(doc);
  } catch (const ValidationError& e) {
    return {e.path(), e.reason()};
  }
  ADD_FAILURE() << "accepted: " << doc.dump();
  return {};
}

void expect_rejected(const json& doc, const std::string& path, const std::string& reason) {
  const Rejection r = rejection_of(doc);
  EXPECT_EQ(r.path, path) << doc.dump();
  EXPECT_EQ(r.reason, reason) << doc.dump();
}

// The minimal scene with one value replaced (or added) at a JSON pointer.
json with(const std::string& pointer, const json& value) {
  json doc = minimal();
  doc[json::json_pointer(pointer)] = value;
  return doc;
}

TEST(SceneParse, MalformedJsonIsRejectedAtTheDocument) {
  try {
    parse_scene_text(R"({"grains": {"count": 10})");
    FAIL() << "accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.path(), "");
    EXPECT_EQ(e.reason().rfind("malformed JSON: parse error at line 1", 0), 0u) << e.reason();
    EXPECT_EQ(std::string(e.what()).rfind("(document): malformed JSON", 0), 0u) << e.what();
  }
}

TEST(SceneParse, DuplicateKeysDeepNestingAndHugeNumbersAreRejected) {
  const auto rejection = [](const std::string& text) -> Rejection {
    try {
      parse_scene_text(text);
    } catch (const ValidationError& e) {
      return {e.path(), e.reason()};
    }
    ADD_FAILURE() << "accepted: " << text.substr(0, 100);
    return {};
  };
  const Rejection twice = rejection(R"({"grains": {"count": 10}, "seed": 1, "seed": 2})");
  EXPECT_EQ(twice.path, "/seed");
  EXPECT_EQ(twice.reason, "duplicate key");
  const Rejection deep =
      rejection(R"({"grains": {"count": 10}, "name": )" + std::string(100000, '[') + "}");
  EXPECT_EQ(deep.path.rfind("/name/0/0", 0), 0u);
  EXPECT_EQ(deep.reason, "nested deeper than 64 levels");
  const Rejection huge = rejection(R"({"grains": {"count": 10}, "seed": 1e999})");
  EXPECT_EQ(huge.path, "");
  EXPECT_EQ(huge.reason, "malformed JSON: number overflow parsing '1e999'");
}

TEST(SceneParse, DocumentMustBeAnObject) {
  expect_rejected(json::array(), "", "expected an object");
}

TEST(SceneParse, UnknownKeysAreRejectedWithTheirPath) {
  expect_rejected(with("/colour", "red"), "/colour", "unknown key");
  expect_rejected(with("/grains/cnt", 3), "/grains/cnt", "unknown key");
  expect_rejected(with("/effects/field/q", 3), "/effects/field/q", "unknown key");
  expect_rejected(with("/effects/magnetism", json::object()), "/effects/magnetism", "unknown key");
}

TEST(SceneParse, WrongTypesAreRejected) {
  expect_rejected(with("/grains/count", "ten"), "/grains/count", "expected an integer");
  expect_rejected(with("/grains/count", 10.5), "/grains/count", "expected an integer");
  expect_rejected(with("/contact/restitution", "high"), "/contact/restitution",
                  "expected a number");
  expect_rejected(with("/effects/field/levitation_charge", true),
                  "/effects/field/levitation_charge", "expected a number");
  expect_rejected(with("/contact/clamp", "no"), "/contact/clamp", "expected true or false");
  expect_rejected(with("/box", 8), "/box", "expected an object");
  expect_rejected(with("/effects/gravity", 1), "/effects/gravity", "expected an object");
  expect_rejected(with("/name", 5), "/name", "expected a string");
  expect_rejected(with("/output/levitation_window", 15), "/output/levitation_window",
                  "expected an array");
  expect_rejected(with("/output/levitation_window", {15}), "/output/levitation_window",
                  "expected an array of 2 numbers");
}

TEST(SceneParse, IntegralFloatsCountAsIntegers) {
  EXPECT_EQ(parse_scene(with("/grains/count", 12.0)).grains.count, 12);
}

TEST(SceneParse, InitialGrainErrorsNameTheElement) {
  json doc = json::parse(R"({"grains": {"initial": [
      {"pos": [1, 1, 1]}, {"pos": [2, 2, 2]}, {"pos": [3, 3, 3]}, {"pos": [4, "x", 4]}]}})");
  expect_rejected(doc, "/grains/initial/3/pos/1", "expected a number");
  doc["grains"]["initial"][3] = json::object();
  expect_rejected(doc, "/grains/initial/3/pos", "required");
  doc["grains"]["initial"][3] = {{"pos", {4, 4, 4}}, {"diameter", 0}};
  expect_rejected(doc, "/grains/initial/3/diameter", "must be > 0");
  doc["grains"]["initial"] = json::array();
  expect_rejected(doc, "/grains/initial", "must not be empty");
}

TEST(SceneParse, OutOfRangeValuesAreRejected) {
  expect_rejected(with("/grains/count", -5), "/grains/count", "must be >= 1");
  expect_rejected(with("/grains/count", 0), "/grains/count", "must be >= 1");
  expect_rejected(with("/contact/restitution", 1.2), "/contact/restitution", "must be in (0, 1]");
  expect_rejected(with("/contact/restitution", 0), "/contact/restitution", "must be in (0, 1]");
  expect_rejected(with("/contact/stiffness", 0), "/contact/stiffness", "must be > 0");
  expect_rejected(with("/grains/polydispersity", 1), "/grains/polydispersity", "must be in [0, 1)");
  expect_rejected(with("/output/histogram_bins", 0), "/output/histogram_bins", "must be >= 1");
  expect_rejected(with("/output/every", 0), "/output/every", "must be >= 1");
  expect_rejected(with("/output/levitation_window", {21, 15}), "/output/levitation_window",
                  "lower bound must be < upper bound");
  expect_rejected(with("/box/x", -8), "/box/x", "must be > 0");
  expect_rejected(with("/run/warmup_steps", -1), "/run/warmup_steps", "must be >= 0");
  expect_rejected(with("/seed", -1), "/seed", "must be >= 0");
  expect_rejected(with("/version", 2), "/version", "unsupported version (must be 1)");
  expect_rejected(with("/output/trajectory", {{"format", "xyz"}}), "/output/trajectory/format",
                  "must be \"gsd\" or \"lammps\"");
  expect_rejected(with("/output/trajectory", {{"every", 0}}), "/output/trajectory/every",
                  "must be >= 1");
  // Every step of a 1e6-step run of 20 grains: 2e7 grain records, over the 2^24 bound.
  json huge = with("/output/trajectory", {{"every", 1}});
  huge["run"] = {{"steps", 1000000}};
  huge["grains"] = {{"count", 20}};
  expect_rejected(huge, "/output/trajectory/every",
                  "the trajectory would hold 20000020 grain records (frames x grains); at most "
                  "16777216");
}

TEST(SceneParse, EnumsAcceptOnlyTheirSpellings) {
  expect_rejected(with("/box/sides", "open"), "/box/sides", R"(must be "periodic" or "walls")");
  expect_rejected(with("/contact/model", "hertz"), "/contact/model",
                  R"(must be "walton-braun" or "spring-dashpot")");
  expect_rejected(with("/effects/charging/rule", "keep"), "/effects/charging/rule",
                  R"(must be "share" or "erase")");
  expect_rejected(with("/effects/levitation_removal/reentry", "later"),
                  "/effects/levitation_removal/reentry", R"(must be "immediate" or "wait")");
}

TEST(SceneParse, UntilPlateauIsChecked) {
  expect_rejected(with("/run/until/plateau/tolerance", 0), "/run/until/plateau/tolerance",
                  "must be > 0");
  expect_rejected(with("/run/until/plateau/sustain", 1), "/run/until/plateau/sustain",
                  "must be in [0, 1)");
  expect_rejected(with("/run/until/plateau/warmup_fraction", -0.1),
                  "/run/until/plateau/warmup_fraction", "must be in [0, 1)");
  expect_rejected(with("/run/until/plateau/min_frames", 9), "/run/until/plateau/min_frames",
                  "must be >= 10");
  expect_rejected(
      with("/run/until/plateau/metric", "energy"), "/run/until/plateau/metric",
      R"(must be one of "mean_abs_charge", "levitated", "bed_height", "kinetic_energy")");
  expect_rejected(with("/run/until/forever", json::object()), "/run/until/forever", "unknown key");
  // The default metric needs charge to measure.
  expect_rejected(with("/run/until/plateau", json::object()), "/run/until/plateau/metric",
                  "mean_abs_charge requires effects.charging");
  EXPECT_TRUE(parse_scene(with("/run/until/plateau/metric", "bed_height")).run.until_plateau);
  EXPECT_FALSE(parse_scene(with("/run/until", json::object())).run.until_plateau);
}

TEST(SceneParse, ForbiddenCombinationsAreRejected) {
  expect_rejected(with("/grains/layers", 8.7), "/grains/layers", "cannot be combined with count");
  json initial_and_layers =
      json::parse(R"({"grains": {"layers": 2, "initial": [{"pos": [1,1,1]}]}})");
  expect_rejected(initial_and_layers, "/grains/initial", "cannot be combined with layers");
  expect_rejected(json::parse(R"({"grains": {}})"), "/grains",
                  "needs one of count, layers, initial");
  expect_rejected(json::object(), "/grains", "required");
  json both = with("/run", {{"steps", 10}, {"time", 1.0}});
  expect_rejected(both, "/run/time", "cannot be combined with steps");
  json floors =
      with("/effects", {{"splash_floor", json::object()}, {"vibrating_floor", json::object()}});
  expect_rejected(floors, "/effects/vibrating_floor", "cannot be combined with splash_floor");
}

TEST(SceneParse, CoreCheckProblemsAreReportedWithTheirPath) {
  json doc =
      with("/effects", {{"charging", json::object()}, {"levitation_removal", json::object()}});
  EXPECT_EQ(rejection_of(doc).path, "/effects/levitation_removal");
  EXPECT_FALSE(rejection_of(doc).reason.empty());
}

TEST(SceneParse, DefaultsFillWhatIsOmitted) {
  const Scene s = parse_scene(minimal());
  const Scene defaults;
  EXPECT_EQ(s.version, 1);
  EXPECT_EQ(s.name, defaults.name);
  EXPECT_EQ(s.seed, defaults.seed);
  EXPECT_EQ(s.box.x, 8.0);
  EXPECT_EQ(s.box.sides, Sides::periodic);
  EXPECT_FALSE(s.box.lid);
  EXPECT_EQ(s.grains.count, 10);
  EXPECT_EQ(s.grains.polydispersity, 0.1);
  EXPECT_EQ(s.contact.model, ContactModel::walton_braun);
  EXPECT_EQ(s.contact.restitution, 0.94);
  EXPECT_EQ(s.contact.stiffness, 2000.0);
  EXPECT_FALSE(s.effects.gravity || s.effects.splash_floor || s.effects.vibrating_floor ||
               s.effects.field || s.effects.charging || s.effects.levitation_removal);
  EXPECT_EQ(s.run.steps, defaults.run.steps);
  EXPECT_EQ(s.run.steps_per_contact, 20.0);
  EXPECT_FALSE(s.run.dt);
  EXPECT_EQ(s.output.every, 1000);
  EXPECT_EQ(s.output.histogram_bins, 40);
}

TEST(SceneParse, EmptyEffectObjectsSwitchEffectsOnWithDefaultParameters) {
  const Scene s = parse_scene(with("/effects", {{"gravity", json::object()},
                                                {"field", json::object()},
                                                {"charging", json::object()},
                                                {"splash_floor", json::object()},
                                                {"levitation_removal", json::object()}}));
  ASSERT_TRUE(s.effects.gravity && s.effects.field && s.effects.charging && s.effects.splash_floor);
  EXPECT_TRUE(s.effects.levitation_removal);
  EXPECT_EQ(s.effects.gravity->g, 1.0);
  EXPECT_EQ(s.effects.splash_floor->v0, 2.7);
  EXPECT_EQ(s.effects.field->levitation_charge, 50.0);
  EXPECT_EQ(s.effects.charging->rule, ChargeRule::share);
  EXPECT_EQ(s.effects.levitation_removal->reentry, Reentry::immediate);
}

TEST(SceneParse, LayersBecomeACountScaledWithTheBoxArea) {
  EXPECT_EQ(parse_scene(json::parse(R"({"grains": {"layers": 8.7}})")).grains.count, 539);
  EXPECT_EQ(parse_scene(json::parse(R"({"grains": {"layers": 4.6}})")).grains.count, 285);
  const Scene wide =
      parse_scene(json::parse(R"({"box": {"x": 16, "y": 8}, "grains": {"layers": 1}})"));
  EXPECT_EQ(wide.grains.count, 124);
}

TEST(SceneParse, TimeBecomesStepsOfTheDerivedTimestep) {
  const Scene by_dt = parse_scene(with("/run", {{"time", 1.0}, {"dt", 0.01}}));
  EXPECT_EQ(by_dt.run.steps, 100);
  const Scene by_contact = parse_scene(with("/run", {{"time", 10.0}}));
  const double dt = derive(by_contact).dt;
  EXPECT_EQ(by_contact.run.steps, static_cast<std::int64_t>(std::ceil(10.0 / dt * (1 - 1e-12))));
  EXPECT_GE(static_cast<double>(by_contact.run.steps) * dt, 10.0 * (1 - 1e-12));
}

TEST(SceneParse, EveryOptionIsRead) {
  const Scene s = parse_scene(json::parse(R"({
    "version": 1, "name": "all", "seed": 18446744073709551615,
    "box": {"x": 11, "y": 13, "sides": "walls", "lid": 40},
    "grains": {"count": 99, "polydispersity": 0},
    "contact": {"model": "spring-dashpot", "restitution": 1, "stiffness": 5000},
    "effects": {"gravity": {"g": 2}, "vibrating_floor": {"amplitude": 0.1, "frequency": 3},
                "field": {"levitation_charge": 7}, "charging": {"rule": "erase"},
                "levitation_removal": {"reentry": "wait"}},
    "run": {"steps": 500, "dt": 0.001, "steps_per_contact": 30, "warmup_steps": 100, "skin": 0.2,
            "until": {"plateau": {"metric": "levitated", "tolerance": 0.1, "sustain": 0.5,
                                  "min_frames": 40, "warmup_fraction": 0.25}}},
    "output": {"every": 50, "levitation_window": [1, 2], "histogram_bins": 8,
               "histogram_range": [-4, 4], "profile_slice": 0.5, "profile_height": 20}})"));
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_EQ(s.box.sides, Sides::walls);
  EXPECT_EQ(s.box.lid, 40.0);
  EXPECT_EQ(s.contact.model, ContactModel::spring_dashpot);
  EXPECT_EQ(s.effects.vibrating_floor->frequency, 3.0);
  EXPECT_EQ(s.effects.charging->rule, ChargeRule::erase);
  EXPECT_EQ(s.effects.levitation_removal->reentry, Reentry::wait);
  EXPECT_EQ(s.run.dt, 0.001);
  EXPECT_EQ(s.run.skin, 0.2);
  ASSERT_TRUE(s.run.until_plateau.has_value());
  EXPECT_EQ(s.run.until_plateau->metric, PlateauMetric::levitated);
  EXPECT_EQ(s.run.until_plateau->tolerance, 0.1);
  EXPECT_EQ(s.run.until_plateau->sustain, 0.5);
  EXPECT_EQ(s.run.until_plateau->min_frames, 40);
  EXPECT_EQ(s.run.until_plateau->warmup_fraction, 0.25);
  EXPECT_EQ(s.output.histogram_range, (std::array<double, 2>{-4, 4}));
  EXPECT_EQ(s.output.profile_height, 20.0);
}

}  // namespace
}  // namespace grainstorm::protocol
