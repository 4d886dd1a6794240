#pragma once
// Scenes: everything a run needs, read from TOML (assets/scenes/*.toml), every key typed, documented with
// its unit, and defaulting to the paper's values. Units: d, sqrt(d/g), m, mg/d (see core/units.hpp).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/contact_model.hpp"

namespace booming::scene {

// A bad scene: the message names the file, the line, the key and the fix.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The modes a scene chooses among, each spelled once, in the registry of scene.cpp (toString below).
enum class StartFrom { Pour, LammpsData, State };  // start.from: pour | lammps-data | state
enum class EnergyAudit { On, Off };                // integration.energy_audit: on | off
enum class Accuracy { Draft, Default, Reference }; // integration.accuracy: draft | default | reference
// The protocol's stages in the order the runner takes them, and Done once the run stage has ended (a saved
// state's "stage"; start.stage names one of the first four).
enum class Stage { Pour, Tilt, Ramp, Run, Done };  // pour | tilt | ramp | run | done

struct Scene {
  // [scene]
  std::string name = "custom";
  std::int64_t seed = 1;
  // [grains]
  std::int64_t count = 8000;  // grains poured (the base is made of some of them)
  double sigma = 0.0;         // diameters uniform in [d(1 - sigma), d(1 + sigma)]
  // [box]
  double lx = 20.0;  // d, down the slope (periodic)
  double ly = 10.0;  // d, across (periodic)
  // [contact]
  core::NormalLaw law = core::NormalLaw::Hooke;  // hooke | hertz | soft-hertz
  double kn = 2e5;                    // mg/d (Hertz: F = kn sqrt(R_eff delta) delta); set by material.name
  double softKn = 0.0;                // soft-hertz: the surface layer's linear stiffness ks, mg/d
  double softOverlap = 0.0;           // soft-hertz: the layer's thickness delta_s, d
  double impactSpeed = 1.0;           // sqrt(gd): e_n and t_c of the nonlinear laws hold at this impact speed
  double restitution = 0.88;          // e_n of two mobile grains; sets gamma_n unless gamma_n is given
  std::optional<double> gammaN;       // sqrt(g/d) per unit effective mass
  double ktOverKn = 2.0 / 7.0;        // kt / kn
  double gammaT = 0.0;                // sqrt(g/d) per unit effective mass
  double mu = 0.5;
  // [material]
  std::string materialName;           // "" (kn as given) | glass | quartz | custom: kn from E, nu, rho and d
  double diameter = 200e-6;           // m, the grain diameter d that the material's kn is for
  std::optional<double> young;        // Pa (overrides the preset; custom needs young, poisson, density)
  std::optional<double> poisson;
  std::optional<double> density;      // kg/m^3
  double gravity = 9.81;              // m/s^2
  // [integration]
  std::optional<Accuracy> accuracy;   // unset, "" (tc_over_dt as given) | draft | default | reference: a measured preset
  double tcOverDt = 50.0;             // steps per collision time (>= 5; < 20 warns)
  std::optional<double> dt;           // sqrt(d/g), overrides tc_over_dt
  double skin = 0.25;                 // d (core::EngineConfig{}.skin)
  std::int64_t threads = 2;
  EnergyAudit energyAudit = EnergyAudit::On;  // the energy ledger and its series
  double maxOverlap = 0.1;            // d: the watchdog stops a run whose deepest overlap exceeds this
  double balanceTolerance = 0.01;     // the watchdog stops a run whose energy balance is off by more (relative)
  std::int64_t lastGoodInMemory = 50000;  // grains: the watchdog's last good state in memory up to this, beyond on disk
  // [start]
  StartFrom from = StartFrom::Pour;
  std::string file;                   // the data file or state.h5 (relative to the scene file)
  std::int64_t fixedType = 2;         // LAMMPS atom type of the base grains in a data file
  double jitter = 0.0;                // d: random displacement of the mobile grains of a data file (ensembles)
  std::string stage;                  // "": continue where the state was saved; or pour|tilt|ramp|run (startStage())
  // [pour]
  double pourTime = 40.0;             // sqrt(d/g), longest pour
  double settleEnergy = 1e-4;         // mgd per grain: the pour ends once the KE stays below this
  double fixGap = 0.01;               // d: grains closer than this to the floor become the base
  double spacing = 1.2;               // d, lattice spacing of the grains before they fall
  std::optional<double> prepareKn;    // mg/d: a softer kn for pour and tilt, ramped to kn afterwards
  // [tilt]
  double tiltTheta = 30.0;            // degrees
  double tiltTime = 50.0;             // sqrt(d/g)
  // [ramp]
  double rampTime = 10.0;             // sqrt(d/g), geometric ramp of kn from prepare_kn to kn
  // [run]
  double theta = 20.0;                      // degrees
  std::optional<double> thetaAboveRepose;   // degrees above repose_angle (run.theta = "repose + x")
  std::optional<double> reposeAngle;        // degrees, the measured angle of repose of this bed
  double runTime = 100.0;                   // sqrt(d/g)
  std::int64_t runSteps = 0;                // > 0: run exactly this many steps instead of run.time
  // [output]
  double sampleInterval = 0.0;        // sqrt(d/g); 0: 1/40 of the chain-model period 4 nL / sqrt(kn)
  double checkpointInterval = 25.0;   // sqrt(d/g) of simulated time between state.h5 checkpoints
  double frameInterval = 0.0;         // sqrt(d/g) between trajectory frames; 0: no trajectory.h5
  double layerWidth = 1.0;            // d, bin height of the layer-averaged vertical velocity profile
  // [sweep]
  std::string sweepKey;               // a numeric key varied over sweep.values, one run per value
  std::vector<double> sweepValues;
  std::vector<double> sweepSeeds;     // an ensemble: every point once per seed (scene.seed), for error bars

  StartFrom startFrom() const { return from; }
  // start.stage as a stage; nullopt: where the state was saved.
  std::optional<Stage> startStage() const;
  // The final inclination in degrees (theta, or repose_angle + theta_above_repose).
  double finalTheta() const;
  // The contact parameters at normal stiffness `kn`; gamma_n from e_n (so it follows sqrt(kn)) unless
  // gamma_n is given, in which case it is scaled by sqrt(kn / contact.kn) to keep e_n.
  core::ContactParams contactAt(double kn) const;
  core::ContactParams contact() const { return contactAt(kn); }
  // The material named by material.name with its overrides (empty name: none). Throws SceneError.
  std::optional<core::Material> material() const;
  // The time step at normal stiffness `kn` for grains whose lightest has mass `lightestMass` (m of d = 1).
  core::TimeStepChoice timeStepAt(double kn, double lightestMass) const;
  // The step rule for contacts `contact` (the lightest grain, also the smallest: radius cbrt(m) / 2; impacts
  // at contact.impact_speed): dt from tc_over_dt, or `explicitDt` checked.
  core::TimeStepChoice stepFor(const core::ContactParams& contact, double lightestMass,
                               std::optional<double> explicitDt = std::nullopt) const;
  // The stiffness of the preparation stages (pour and tilt).
  double preparationKn() const { return prepareKn.value_or(kn); }
};

// Reads a TOML scene file, starting from the defaults. Throws SceneError.
Scene loadScene(const std::filesystem::path& path);
// Parses TOML text (source is the file name used in messages).
Scene parseScene(const std::string& text, const std::string& source);
// The time-step rule of an accuracy preset (docs/accuracy.md: chosen from bench/accuracy_study.sh).
double accuracyTcOverDt(Accuracy preset);
// Each mode's name, as scenes spell it.
std::string toString(core::NormalLaw law);
std::string toString(StartFrom from);
std::string toString(EnergyAudit audit);
std::string toString(Accuracy accuracy);
std::string toString(Stage stage);
// The stage of that name (a saved state's "stage": pour, tilt, ramp, run or done). Throws SceneError naming them.
Stage parseStage(const std::string& name);
// Applies "key=value" (a TOML value: contact.kn=2e4, scene.name="x" or scene.name=x). Throws SceneError.
void applyOverride(Scene& scene, const std::string& assignment);
// Checks every value's range and their combinations; throws SceneError naming the key and the fix.
void validate(const Scene& scene, const std::string& source = "scene");
// The complete scene as TOML with a comment per key (unit and meaning); parseScene reads it back.
std::string toToml(const Scene& scene);
// Every key, dotted (for help texts and tests).
std::vector<std::string> allKeys();

// The folder of the shipped scenes: $BOOMING_SCENES, else scenes/ of assetDirectory() (scene/assets.hpp).
std::filesystem::path sceneDirectory();
// A path to a file, or the name of a shipped scene. Throws SceneError listing the shipped scenes.
std::filesystem::path resolveScenePath(const std::string& nameOrPath);
std::vector<std::string> shippedScenes();

// The runs of a sweep (one scene per sweep value, sweep cleared, named after the value), or the scene
// itself. `folder` is the run's sub-folder ("" for a single run), e.g. "kn-2e+04".
// With sweep.seeds, every point runs once per seed, in <folder>/seed-<s>/.
struct SweepRun {
  std::string folder;
  Scene scene;
  double value = 0.0;       // the swept key's value (0 without a sweep key)
  std::int64_t seed = 0;    // the run's scene.seed
};
std::vector<SweepRun> expandSweep(const Scene& scene);

}  // namespace booming::scene
