// A scene: everything that defines one simulation, as plain data (no JSON here; see protocol/).
// Units are reduced: mean diameter d = 1, gravity g = 1, a grain of diameter D has mass D^3,
// time in sqrt(d/g), charge in units q0 of polarization charge. See docs/model.md.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace grainstorm {

enum class Sides { periodic, walls };
enum class ContactModel { walton_braun, spring_dashpot };
enum class ChargeRule { share, erase };
// How a grain removed by levitation is replaced: at once (the box always holds N grains), or
// once a spot on the floor is free (removed grains wait outside the box meanwhile).
enum class Reentry { immediate, wait };

struct InitialGrain {
  std::array<double, 3> pos{};
  std::array<double, 3> vel{};
  double diameter = 1.0;
  double top = -1.0;  // hemisphere charges in q0; a fresh grain is neutral and polarized
  double bottom = 1.0;
};

struct Box {
  double x = 8.0;
  double y = 8.0;
  Sides sides = Sides::periodic;
  std::optional<double> lid;  // height of a frictionless ceiling; none: open top
};

struct Grains {
  std::int64_t count = 0;             // always set after parsing (from count, layers or initial)
  double polydispersity = 0.1;        // diameters uniform in [1 - p, 1 + p]
  std::vector<InitialGrain> initial;  // explicit grains; empty: loose lattice from the seed
};

struct Contact {
  ContactModel model = ContactModel::walton_braun;
  double restitution = 0.94;
  double stiffness = 2000.0;  // K1 (Walton-Braun loading) or k (spring-dashpot), in m g / d
  // Spring-dashpot only: false lets the dashpot pull at the end of a contact (F < 0), as
  // LAMMPS' and LIGGGHTS' hooke do; the model's rule is F >= 0.
  bool clamp = true;
};

// Effects: each is simulated only when present.
struct Gravity {
  double g = 1.0;
};
struct SplashFloor {
  double v0 = 2.7;
};
struct VibratingFloor {
  double amplitude = 0.5;
  double frequency = 0.859;
};
struct Field {
  double levitation_charge = 50.0;  // Q*: charge whose field force equals the weight of a unit mass
};
struct Charging {
  ChargeRule rule = ChargeRule::share;
};
struct LevitationRemoval {
  Reentry reentry = Reentry::immediate;
};

struct Effects {
  std::optional<Gravity> gravity;
  std::optional<SplashFloor> splash_floor;
  std::optional<VibratingFloor> vibrating_floor;
  std::optional<Field> field;
  std::optional<Charging> charging;
  std::optional<LevitationRemoval> levitation_removal;
};

// run.until.plateau: the run ends once `metric` is on a plateau (grainstorm/plateau.hpp's test with
// `tolerance`) over the measured frames, with at least `min_frames` measured, and has been at every
// frame over the last `sustain` of the steps so far (0.5: while the run doubled, so a slow creep
// shows); run.steps stays the cap. The measured frames are those after run.warmup_steps and after
// `warmup_fraction` of the steps so far, so the warm-up grows with the run; the summary's averages
// are over the same frames.
enum class PlateauMetric { mean_abs_charge, levitated, bed_height, kinetic_energy };
struct Plateau {
  PlateauMetric metric = PlateauMetric::mean_abs_charge;
  double tolerance = 0.05;
  double sustain = 0.5;
  std::int64_t min_frames = 20;
  double warmup_fraction = 0.5;
};

struct Run {
  std::int64_t steps = 200000;  // always set after parsing (from steps or time); the cap with until
  double steps_per_contact = 20.0;
  std::optional<double> dt;  // overrides steps_per_contact
  // A relative error target for the contact integration instead of a resolution: the protocol
  // reader then sets steps_per_contact by choose_resolution (grainstorm/resolution.hpp).
  std::optional<double> accuracy;
  std::int64_t warmup_steps = 0;
  double skin = 0.3;  // Verlet skin, in d
  // Threads for the force loop and neighbour build. Results are deterministic for a fixed count;
  // different counts sum forces in a different order (last-bit differences).
  int threads = 1;
  std::optional<Plateau> until_plateau;
};

// output.trajectory: every grain's state, every `every` steps, to a file beside the run's data.
// gsd: HOOMD-blue's binary format (OVITO, python3-gsd); lammps: the LAMMPS text dump (OVITO,
// ParaView).
enum class TrajectoryFormat { gsd, lammps };
struct Trajectory {
  std::int64_t every = 1000;
  TrajectoryFormat format = TrajectoryFormat::gsd;
};

struct Output {
  std::int64_t every = 1000;
  std::array<double, 2> levitation_window{15.0, 21.0};
  int histogram_bins = 40;
  std::optional<std::array<double, 2>> histogram_range;  // none: symmetric, from the data
  double profile_slice = 1.0;
  double profile_height = 30.0;
  std::optional<Trajectory> trajectory;  // none: no trajectory is written
};

struct Scene {
  int version = 1;
  std::string name = "scene";
  std::uint64_t seed = 1;
  Box box;
  Grains grains;
  Contact contact;
  Effects effects;
  Run run;
  Output output;
};

// Values that follow from a scene; `validate` shows them.
struct Derived {
  double contact_duration = 0.0;  // of the stiffest (smallest) grain pair
  double dt = 0.0;
  double layers = 0.0;  // N / (62 grains per 8 x 8 monolayer, scaled with the area)
  double max_diameter = 0.0;
};
Derived derive(const Scene& scene);

// Grains per monolayer in an 8 x 8 box, as the paper counts layers.
inline constexpr double kGrainsPerMonolayer8x8 = 62.0;

// A violation of a rule that spans several fields (prerequisites, sizes). `path` is a JSON pointer
// into the scene document, so the protocol layer can report it unchanged.
struct SceneProblem {
  std::string path;
  std::string reason;
};
std::vector<SceneProblem> check(const Scene& scene);

// Bounds check() holds every scene to, so that what a run allocates and writes per frame stays
// within a budget fixed in advance: nothing that validates can exhaust memory or overflow an index.
inline constexpr double kMaxBoxSide = 1.0e6;        // box.x, box.y, in d
inline constexpr double kMaxGridColumns = 1 << 20;  // lateral cells of the neighbour grid (8 MiB)
inline constexpr double kMaxSkin = 2.0;             // run.skin, in d: neighbours grow as its cube
inline constexpr double kMaxProfileSlices = 100000;
// Frames after warm-up x (2 x (profile slices + 4) + 2): the values and steps the run averages and
// a plateau watch keep (1 GiB at 8 bytes each).
inline constexpr double kMaxAveragedSamples = 1 << 27;
// Trajectory frames x grains: the grain records a trajectory holds (about 1 GiB of GSD, 3 GiB of
// LAMMPS dump at the bound).
inline constexpr double kMaxTrajectoryRecords = 1 << 24;

// Slices of the solids-fraction profile, ceil(profile_height / profile_slice); a double, so that
// any scene's count compares with kMaxProfileSlices.
double profile_slices(const Output& output);

// Names of the effects a scene composes, in the order they act; the summary lists them.
std::vector<std::string> active_effects(const Scene& scene);

}  // namespace grainstorm
