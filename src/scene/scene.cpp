#include "scene/scene.hpp"

#include "scene/assets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <variant>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

namespace booming::scene {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The name of each value of a mode, in one table per enum: the registry's choices and toString() read them.
template <class E>
using Names = std::vector<std::pair<E, std::string>>;

const Names<core::NormalLaw>& lawNames() {
  static const Names<core::NormalLaw> names = {
      {core::NormalLaw::Hooke, "hooke"}, {core::NormalLaw::Hertz, "hertz"}, {core::NormalLaw::SoftHertz, "soft-hertz"}};
  return names;
}
const Names<StartFrom>& startNames() {
  static const Names<StartFrom> names = {
      {StartFrom::Pour, "pour"}, {StartFrom::LammpsData, "lammps-data"}, {StartFrom::State, "state"}};
  return names;
}
const Names<EnergyAudit>& auditNames() {
  static const Names<EnergyAudit> names = {{EnergyAudit::On, "on"}, {EnergyAudit::Off, "off"}};
  return names;
}
const Names<Accuracy>& accuracyNames() {
  static const Names<Accuracy> names = {
      {Accuracy::Draft, "draft"}, {Accuracy::Default, "default"}, {Accuracy::Reference, "reference"}};
  return names;
}
const Names<Stage>& stageNames() {
  static const Names<Stage> names = {
      {Stage::Pour, "pour"}, {Stage::Tilt, "tilt"}, {Stage::Ramp, "ramp"}, {Stage::Run, "run"}, {Stage::Done, "done"}};
  return names;
}

template <class E>
std::string nameOf(const Names<E>& names, E value) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return "?";
}

template <class E>
std::optional<E> valueOf(const Names<E>& names, const std::string& name) {
  for (const auto& [v, n] : names) {
    if (n == name) return v;
  }
  return std::nullopt;
}

// The choices of a key: "" first when the mode may be unset.
template <class E>
std::vector<std::string> choicesOf(const Names<E>& names, bool unset = false) {
  std::vector<std::string> choices;
  if (unset) choices.push_back("");
  for (const auto& [v, name] : names) choices.push_back(name);
  return choices;
}

// A mode's member, read and written by name (an optional one unset as ""); the name is one of the key's choices.
struct ModeField {
  std::function<std::string(const Scene&)> get;
  std::function<void(Scene&, const std::string&)> set;
};

template <class E>
ModeField modeField(E Scene::*member, const Names<E>& names) {
  return {[member, &names](const Scene& s) { return nameOf(names, s.*member); },
          [member, &names](Scene& s, const std::string& name) { s.*member = *valueOf(names, name); }};
}

template <class E>
ModeField modeField(std::optional<E> Scene::*member, const Names<E>& names) {
  return {[member, &names](const Scene& s) { return s.*member ? nameOf(names, *(s.*member)) : std::string(); },
          [member, &names](Scene& s, const std::string& name) {
            if (name.empty()) {
              (s.*member).reset();
            } else {
              s.*member = *valueOf(names, name);
            }
          }};
}

// The type of the Scene member a key's field points to (void for a mode).
template <class M>
struct FieldType {
  using type = void;
};
template <class V>
struct FieldType<V Scene::*> {
  using type = V;
};

// One documented key of the scene: where it lives in Scene, its unit, its meaning and its valid range.
struct Key {
  std::string name;  // dotted: table.key
  std::variant<double Scene::*, std::optional<double> Scene::*, std::int64_t Scene::*, std::string Scene::*,
               std::vector<double> Scene::*, ModeField>
      field;
  std::string unit;
  std::string doc;
  double min = -kInf;  // numbers: inclusive bounds unless the flags say otherwise
  double max = kInf;
  bool minOpen = false;
  std::vector<std::string> choices = {};  // strings: the allowed values (empty: any)
};

// start.stage: "" (where the state was saved) or a stage to run, not Done.
std::vector<std::string> startStageChoices() {
  std::vector<std::string> choices = choicesOf(stageNames(), true);
  choices.pop_back();
  return choices;
}

const std::vector<Key>& registry() {
  static const std::vector<Key> keys = {
      {"scene.name", &Scene::name, "", "name of the scene; the default output folder is recordings/<name>/"},
      {"scene.seed", &Scene::seed, "", "random seed of the initial lattice jitter, velocities and diameters", 0, 9.2e18},
      {"grains.count", &Scene::count, "grains", "grains poured, base included (the paper's N)", 1, 5e6},
      {"grains.sigma", &Scene::sigma, "", "polydispersity: diameters uniform in [d(1-sigma), d(1+sigma)]", 0, 0.5},
      {"box.lx", &Scene::lx, "d", "periodic length down the slope (x)", 0, 1e4, true},
      {"box.ly", &Scene::ly, "d", "periodic length across the slope (y)", 0, 1e4, true},
      {"contact.law", modeField(&Scene::law, lawNames()), "", "normal force law: linear, Hertz (LAMMPS gran/hertz/history), or a soft surface layer then Hertz", -kInf, kInf, false, choicesOf(lawNames())},
      {"contact.kn", &Scene::kn, "mg/d", "normal stiffness (the paper: 2e4 to 2e6; Hertz: F = kn sqrt(R_eff delta) delta; set by material.name)", 0, 1e15, true},
      {"contact.soft_kn", &Scene::softKn, "mg/d", "soft-hertz: stiffness ks of the soft surface layer, from first touch", 0, 1e15},
      {"contact.soft_overlap", &Scene::softOverlap, "d", "soft-hertz: thickness delta_s of the layer; the Hertz core joins beyond it", 0, 0.5},
      {"contact.impact_speed", &Scene::impactSpeed, "sqrt(gd)", "hertz, soft-hertz: e_n and t_c (hence dt) hold for impacts at this speed", 0, 1e3, true},
      {"contact.restitution", &Scene::restitution, "", "normal restitution e_n of two mobile grains; sets gamma_n", 0, 1, true},
      {"contact.gamma_n", &Scene::gammaN, "sqrt(g/d)", "normal damping per unit effective mass (overrides restitution)", 0, 1e9},
      {"contact.kt_over_kn", &Scene::ktOverKn, "", "tangential stiffness kt / kn (the paper: 2/7)", 0, 10},
      {"contact.gamma_t", &Scene::gammaT, "sqrt(g/d)", "tangential damping per unit effective mass", 0, 1e9},
      {"contact.mu", &Scene::mu, "", "Coulomb friction coefficient", 0, 100},
      {"material.name", &Scene::materialName, "", "real grains: kn from Young's modulus, Poisson ratio and density at diameter d (needs hertz or soft-hertz)", -kInf, kInf, false, {"", "glass", "quartz", "custom"}},
      {"material.diameter", &Scene::diameter, "m", "grain diameter d of the material's kn", 0, 1, true},
      {"material.young", &Scene::young, "Pa", "Young's modulus E (overrides the preset)", 0, 1e13, true},
      {"material.poisson", &Scene::poisson, "", "Poisson ratio nu (overrides the preset)", -1, 0.5, true},
      {"material.density", &Scene::density, "kg/m^3", "grain density rho (overrides the preset)", 0, 1e5, true},
      {"material.gravity", &Scene::gravity, "m/s^2", "gravity g of the units mg/d", 0, 1e3, true},
      {"integration.accuracy", modeField(&Scene::accuracy, accuracyNames()), "", "a measured speed/accuracy preset: draft (t_c/dt 20), default (50), reference (200); sets tc_over_dt", -kInf, kInf, false, choicesOf(accuracyNames(), true)},
      {"integration.tc_over_dt", &Scene::tcOverDt, "steps", "time steps per collision time t_c (>= 5, >= 20 advised)", 5, 1e6},
      {"integration.dt", &Scene::dt, "sqrt(d/g)", "explicit time step (overrides tc_over_dt)", 0, 1, true},
      {"integration.skin", &Scene::skin, "d", "Verlet list skin", 0, 5},
      {"integration.threads", &Scene::threads, "", "worker threads (results do not depend on it)", 1, 256},
      {"integration.energy_audit", modeField(&Scene::energyAudit, auditNames()), "", "keep the energy ledger (series energy_*, the watchdog's balance check)", -kInf, kInf, false, choicesOf(auditNames())},
      {"integration.max_overlap", &Scene::maxOverlap, "d", "the watchdog stops the run if an overlap exceeds this", 0, 1, true},
      {"integration.last_good_in_memory", &Scene::lastGoodInMemory, "grains", "the watchdog keeps its last good state in memory for beds up to this many grains (about 140 bytes a grain), beyond in the run's folder as last-good.h5", 0, 1e9},
      {"integration.balance_tolerance", &Scene::balanceTolerance, "", "the watchdog stops the run if the energy balance is off by more than this fraction of the energy that flowed and is held", 0, 1, true},
      {"start.from", modeField(&Scene::from, startNames()), "", "initial state: pour (the protocol), lammps-data or state (a state.h5)", -kInf, kInf, false, choicesOf(startNames())},
      {"start.file", &Scene::file, "", "the LAMMPS data file or state.h5 (relative to the scene file)"},
      {"start.fixed_type", &Scene::fixedType, "", "LAMMPS atom type of the base grains in a data file", 1, 255},
      {"start.jitter", &Scene::jitter, "d", "lammps-data or state: move each mobile grain by a random [-j, j]^3 (scene.seed): an ensemble from one file", 0, 0.1},
      {"start.stage", &Scene::stage, "", "first stage to run from a state (empty: where it was saved)", -kInf, kInf, false, startStageChoices()},
      {"pour.time", &Scene::pourTime, "sqrt(d/g)", "longest pour (theta = 0, onto a flat frictionless floor)", 0, 1e6, true},
      {"pour.settle_energy", &Scene::settleEnergy, "mgd", "the pour ends early once KE per grain stays below this (0: never)", 0, 1e3},
      {"pour.fix_gap", &Scene::fixGap, "d", "grains whose gap to the floor is below this become the fixed base", 0, 1, true},
      {"pour.spacing", &Scene::spacing, "d", "lattice spacing of the grains before they fall", 1.0, 10, true},
      {"pour.kn", &Scene::prepareKn, "mg/d", "a softer kn for pour and tilt, ramped to contact.kn before the run", 0, 1e12, true},
      {"tilt.theta", &Scene::tiltTheta, "degrees", "inclination of the erasing flow", 0, 89},
      {"tilt.time", &Scene::tiltTime, "sqrt(d/g)", "duration of the erasing flow (0: no tilt)", 0, 1e6},
      {"ramp.time", &Scene::rampTime, "sqrt(d/g)", "time at the final theta before the record, kn ramping from pour.kn (>= 10 then)", 0, 1e6},
      {"run.theta", &Scene::theta, "degrees", "final inclination, or \"repose + x\" (x degrees above run.repose_angle)", -89, 89},
      {"run.repose_angle", &Scene::reposeAngle, "degrees", "measured angle of repose of this bed", 0, 89},
      {"run.time", &Scene::runTime, "sqrt(d/g)", "duration of the measured run", 0, 1e7},
      {"run.steps", &Scene::runSteps, "steps", "> 0: run exactly this many steps instead of run.time", 0, 9e15},
      {"output.sample_interval", &Scene::sampleInterval, "sqrt(d/g)", "averaging interval of each series sample (0: 1/40 of 4 nL/sqrt(kn))", 0, 1e6},
      {"output.checkpoint_interval", &Scene::checkpointInterval, "sqrt(d/g)", "simulated time between state.h5 checkpoints", 0, 1e7, true},
      {"output.frame_interval", &Scene::frameInterval, "sqrt(d/g)", "time between trajectory.h5 frames (0: no trajectory)", 0, 1e7},
      {"output.layer_width", &Scene::layerWidth, "d", "bin height of the layer-averaged vertical velocity", 0, 100, true},
      {"sweep.key", &Scene::sweepKey, "", "a numeric key to vary, one run per value in <output>/<key>-<value>/"},
      {"sweep.values", &Scene::sweepValues, "", "the values of sweep.key, e.g. [2e4, 2e5, 2e6]"},
      {"sweep.seeds", &Scene::sweepSeeds, "", "run every point once per seed (scene.seed), e.g. [1, 2, 3]: error bars"},
  };
  return keys;
}

const Key* findKey(const std::string& name) {
  for (const Key& k : registry()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string nearestKey(const std::string& name) {
  std::string best;
  std::size_t bestDistance = std::numeric_limits<std::size_t>::max();
  for (const Key& k : registry()) {
    // Compare whole keys and the part after the table, so "kn" finds "contact.kn".
    const std::string leaf = k.name.substr(k.name.find('.') + 1);
    const std::size_t d = std::min(editDistance(name, k.name), editDistance(name, leaf) + 1);
    if (d < bestDistance) {
      bestDistance = d;
      best = k.name;
    }
  }
  return best;
}

std::string rangeText(const Key& k) {
  if (std::isinf(k.min) && std::isinf(k.max)) return "any number";
  return fmt::format("{}{:g}, {:g}]", k.minOpen ? "(" : "[", k.min, k.max);
}

// "repose + 0.4", "repose-1", "repose": degrees above the angle of repose.
std::optional<double> parseReposeOffset(std::string text) {
  text.erase(std::remove_if(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); }), text.end());
  if (text.rfind("repose", 0) != 0) return std::nullopt;
  const std::string rest = text.substr(6);
  if (rest.empty()) return 0.0;
  if (rest[0] != '+' && rest[0] != '-') return std::nullopt;
  try {
    std::size_t used = 0;
    const double value = std::stod(rest, &used);
    if (used != rest.size() || !std::isfinite(value)) return std::nullopt;
    return value;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void checkRange(const Key& k, double value, const std::string& where) {
  const bool below = k.minOpen ? !(value > k.min) : !(value >= k.min);
  if (below || !(value <= k.max) || !std::isfinite(value)) {
    throw SceneError(fmt::format("{}: {} = {} is out of range: it must be in {}{}{}", where, k.name, value,
                                 rangeText(k), k.unit.empty() ? "" : " ", k.unit));
  }
}

std::string typeName(const toml::node& node) {
  std::ostringstream name;
  name << node.type();
  return name.str();
}

// Sets one key from a TOML node, checking its type and range. `where` is "file:line" or "--set ...".
void assign(Scene& scene, const Key& k, const toml::node& node, const std::string& where) {
  const auto number = [&]() -> double {
    if (node.is_integer()) return static_cast<double>(*node.value<std::int64_t>());
    if (node.is_floating_point()) return *node.value<double>();
    throw SceneError(fmt::format("{}: {} must be a number{}{}, not a {}", where, k.name,
                                 k.unit.empty() ? "" : " in ", k.unit, typeName(node)));
  };
  std::visit(
      [&](auto member) {
        using T = typename FieldType<decltype(member)>::type;
        if constexpr (std::is_same_v<T, double>) {
          if (k.name == "run.theta" && node.is_string()) {
            const auto offset = parseReposeOffset(std::string(*node.value<std::string>()));
            if (!offset) {
              throw SceneError(fmt::format("{}: run.theta = \"{}\" is neither a number of degrees nor \"repose + x\"",
                                           where, *node.value<std::string>()));
            }
            scene.thetaAboveRepose = *offset;
            return;
          }
          const double value = number();
          checkRange(k, value, where);
          scene.*member = value;
          if (k.name == "run.theta") scene.thetaAboveRepose.reset();
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
          const double value = number();
          checkRange(k, value, where);
          scene.*member = value;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          if (!node.is_integer()) {
            throw SceneError(fmt::format("{}: {} must be an integer, not a {}", where, k.name,
                                         typeName(node)));
          }
          const auto value = *node.value<std::int64_t>();
          checkRange(k, static_cast<double>(value), where);
          scene.*member = value;
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          const auto* array = node.as_array();
          if (!array) {
            throw SceneError(fmt::format("{}: {} must be an array of numbers, e.g. [1, 2], not a {}", where, k.name,
                                         typeName(node)));
          }
          std::vector<double> values;
          for (const auto& item : *array) {
            if (item.is_integer()) {
              values.push_back(static_cast<double>(*item.value<std::int64_t>()));
            } else if (item.is_floating_point()) {
              values.push_back(*item.value<double>());
            } else {
              throw SceneError(fmt::format("{}: {} must hold numbers only", where, k.name));
            }
          }
          scene.*member = std::move(values);
        } else {
          if (!node.is_string()) {
            throw SceneError(fmt::format("{}: {} must be a string (in quotes), not a {}", where, k.name,
                                         typeName(node)));
          }
          std::string value(*node.value<std::string>());
          if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), value) == k.choices.end()) {
            std::string list;
            for (const auto& c : k.choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
            throw SceneError(fmt::format("{}: {} = \"{}\" is not one of {}", where, k.name, value, list));
          }
          if constexpr (std::is_same_v<T, std::string>) {
            scene.*member = std::move(value);
          } else {
            member.set(scene, value);
          }
        }
      },
      k.field);
}

std::string location(const std::string& source, const toml::source_region& region) {
  return fmt::format("{}:{}", source, region.begin.line);
}

void applyTable(Scene& scene, const toml::table& root, const std::string& source) {
  for (const auto& [tableName, node] : root) {
    const std::string table(tableName.str());
    const auto* sub = node.as_table();
    if (!sub) {
      const std::string guess = nearestKey(table);
      throw SceneError(fmt::format("{}: key '{}' is outside any table; did you mean [{}] {}?",
                                   location(source, node.source()), table, guess.substr(0, guess.find('.')),
                                   guess.substr(guess.find('.') + 1)));
    }
    bool tableKnown = false;
    for (const Key& k : registry()) tableKnown = tableKnown || k.name.rfind(table + ".", 0) == 0;
    if (!tableKnown) {
      std::string tables;
      for (const Key& k : registry()) {
        const std::string t = fmt::format("[{}]", k.name.substr(0, k.name.find('.')));
        if (tables.find(t) == std::string::npos) tables += (tables.empty() ? "" : " ") + t;
      }
      throw SceneError(fmt::format("{}: unknown table [{}]; the tables are {}", location(source, node.source()),
                                   table, tables));
    }
    for (const auto& [keyName, value] : *sub) {
      const std::string dotted = fmt::format("{}.{}", table, std::string_view(keyName.str()));
      const Key* k = findKey(dotted);
      const std::string where = location(source, value.source());
      if (!k) {
        throw SceneError(fmt::format("{}: unknown key '{}'; did you mean '{}'? (booming scene --defaults lists every key)",
                                     where, dotted, nearestKey(dotted)));
      }
      assign(scene, *k, value, where);
    }
  }
}

std::string formatValue(const Scene& scene, const Key& k) {
  return std::visit(
      [&](auto member) -> std::string {
        using T = typename FieldType<decltype(member)>::type;
        if constexpr (std::is_same_v<T, void>) {
          return fmt::format("\"{}\"", member.get(scene));
        } else if constexpr (std::is_same_v<T, double>) {
          if (k.name == "run.theta" && scene.thetaAboveRepose) {
            return fmt::format("\"repose {} {}\"", *scene.thetaAboveRepose < 0 ? "-" : "+",
                               std::abs(*scene.thetaAboveRepose));
          }
          return fmt::format("{}", scene.*member);
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
          return scene.*member ? fmt::format("{}", *(scene.*member)) : "";
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return fmt::format("{}", scene.*member);
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          return fmt::format("[{}]", fmt::join(scene.*member, ", "));
        } else {
          return fmt::format("\"{}\"", scene.*member);
        }
      },
      k.field);
}

}  // namespace

std::optional<Stage> Scene::startStage() const {
  if (stage.empty()) return std::nullopt;
  return parseStage(stage);
}

double Scene::finalTheta() const {
  if (thetaAboveRepose) return reposeAngle.value_or(0.0) + *thetaAboveRepose;
  return theta;
}

core::ContactParams Scene::contactAt(double stiffness) const {
  core::ContactParams c;
  c.law = law;
  c.kn = stiffness;
  c.kt = ktOverKn * stiffness;
  const double scale = std::sqrt(stiffness / kn);
  c.gammaT = gammaT * scale;
  c.mu = mu;
  // Grains of diameter 1 (mass 1, m_eff 1/2, R_eff 1/4) meeting at contact.impact_speed.
  constexpr double kMeff = 0.5, kReff = 0.25;
  if (c.law == core::NormalLaw::SoftHertz) {
    // The layer follows a kn ramp in proportion; its dashpot gives it e_n alone, and the core's gamma_n is
    // that of the plain Hertz contact with e_n at the impact speed.
    c.softKn = softKn * stiffness / kn;
    c.softOverlap = softOverlap;
    c.softGammaN = core::dampingForRestitution(c.softKn, restitution, 1.0);
  }
  if (gammaN) {
    c.gammaN = *gammaN * scale;
  } else if (c.law == core::NormalLaw::Hooke) {
    c.gammaN = core::dampingForRestitution(stiffness, restitution, 1.0);
  } else {
    core::ContactParams hertz = c;
    hertz.law = core::NormalLaw::Hertz;
    c.gammaN = core::dampingForRestitutionAt(hertz, restitution, kMeff, kReff, impactSpeed);
  }
  return c;
}

std::optional<core::Material> Scene::material() const {
  if (materialName.empty()) return std::nullopt;
  core::Material m;
  if (materialName == "custom") {
    if (!young || !poisson || !density) {
      throw SceneError("material.name = \"custom\" needs material.young, material.poisson and material.density");
    }
    m.name = "custom";
  } else {
    m = core::materialPreset(materialName);
  }
  if (young) m.young = *young;
  if (poisson) m.poisson = *poisson;
  if (density) m.density = *density;
  return m;
}

core::TimeStepChoice Scene::timeStepAt(double stiffness, double lightestMass) const {
  // An explicit dt follows a kn ramp as t_c ~ kn^{-1/2}; the step rule (t_c/dt >= 5) holds for it too.
  const std::optional<double> explicitDt = dt ? std::optional<double>(*dt * std::sqrt(kn / stiffness)) : std::nullopt;
  return stepFor(contactAt(stiffness), lightestMass, explicitDt);
}

core::TimeStepChoice Scene::stepFor(const core::ContactParams& contact, double lightestMass,
                                    std::optional<double> explicitDt) const {
  // One density: the lightest grain is also the smallest, of radius cbrt(m) / 2.
  return core::chooseTimeStep(contact, lightestMass, explicitDt, tcOverDt, 0.5 * std::cbrt(lightestMass), impactSpeed);
}

double accuracyTcOverDt(Accuracy preset) {
  switch (preset) {
    case Accuracy::Draft: return 20.0;
    case Accuracy::Default: return 50.0;
    case Accuracy::Reference: return 200.0;
  }
  return 50.0;
}

std::string toString(core::NormalLaw law) { return nameOf(lawNames(), law); }
std::string toString(StartFrom from) { return nameOf(startNames(), from); }
std::string toString(EnergyAudit audit) { return nameOf(auditNames(), audit); }
std::string toString(Accuracy accuracy) { return nameOf(accuracyNames(), accuracy); }
std::string toString(Stage stage) { return nameOf(stageNames(), stage); }

Stage parseStage(const std::string& name) {
  if (const auto stage = valueOf(stageNames(), name)) return *stage;
  throw SceneError(fmt::format("'{}' is not a stage (the stages: {})", name, fmt::join(choicesOf(stageNames()), ", ")));
}

namespace {

// integration.accuracy sets integration.tc_over_dt.
void resolveAccuracy(Scene& s) {
  if (s.accuracy) s.tcOverDt = accuracyTcOverDt(*s.accuracy);
}

// material.name sets contact.kn (the Hertz kn of two spheres of that material at diameter d).
void resolveMaterial(Scene& s, const std::string& where) {
  const auto m = s.material();
  if (!m) return;
  if (s.law == core::NormalLaw::Hooke) {
    throw SceneError(fmt::format("{}: material.name = \"{}\" gives a Hertzian stiffness, but contact.law = \"hooke\": "
                                 "set contact.law = \"hertz\" (or \"soft-hertz\"); for the paper's linear estimate "
                                 "at a depth use `booming hertz --layers N`",
                                 where, s.materialName));
  }
  try {
    s.kn = core::hertzStiffnessOf(*m, s.diameter, s.gravity);
  } catch (const core::ParameterError& e) {
    throw SceneError(fmt::format("{}: {}", where, e.what()));
  }
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw SceneError(fmt::format("{}:{}: malformed TOML: {}", source, e.source().begin.line, e.description()));
  }
  Scene scene;
  applyTable(scene, root, source);
  const double givenKn = scene.kn;
  const bool knGiven = root.at_path("contact.kn").is_number();
  resolveMaterial(scene, source);
  const double givenTc = scene.tcOverDt;
  resolveAccuracy(scene);
  if (root.at_path("integration.tc_over_dt").is_number() && scene.accuracy && givenTc != scene.tcOverDt) {
    throw SceneError(fmt::format("{}: integration.tc_over_dt = {} disagrees with integration.accuracy = \"{}\" "
                                 "(t_c/dt = {}): drop one of them",
                                 source, givenTc, toString(*scene.accuracy), scene.tcOverDt));
  }
  if (knGiven && scene.material() && std::abs(givenKn / scene.kn - 1.0) > 1e-9) {
    throw SceneError(fmt::format("{}: contact.kn = {} disagrees with material.name = \"{}\" at d = {} m (kn = {:.6g}): "
                                 "drop one of them",
                                 source, givenKn, scene.materialName, scene.diameter, scene.kn));
  }
  validate(scene, source);
  return scene;
}

Scene loadScene(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw SceneError(fmt::format("{}: cannot read the scene file (does it exist? shipped scenes: {})", path.string(),
                                 fmt::join(shippedScenes(), ", ")));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  Scene scene = parseScene(buffer.str(), path.string());
  // A relative start.file is relative to the scene file.
  if (!scene.file.empty() && std::filesystem::path(scene.file).is_relative()) {
    const auto beside = path.parent_path() / scene.file;
    if (std::filesystem::exists(beside)) scene.file = beside.lexically_normal().string();
  }
  return scene;
}

void applyOverride(Scene& scene, const std::string& assignment) {
  const std::string where = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw SceneError(fmt::format("{}: expected key=value, for example --set contact.kn=2e4", where));
  }
  auto trim = [](std::string s) {
    s.erase(0, s.find_first_not_of(" \t"));
    s.erase(s.find_last_not_of(" \t") + 1);
    return s;
  };
  const std::string name = trim(assignment.substr(0, eq));
  const std::string value = trim(assignment.substr(eq + 1));
  const Key* k = findKey(name);
  if (!k) {
    throw SceneError(fmt::format("{}: unknown key '{}'; did you mean '{}'?", where, name, nearestKey(name)));
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    // A bare word is a string: --set scene.name=demo.
    parsed = toml::table{{"v", value}};
  }
  if (k->name == "contact.kn" && !scene.materialName.empty()) {
    throw SceneError(fmt::format("{}: contact.kn is set by material.name = \"{}\" (and material.diameter): clear "
                                 "material.name (--set material.name=\"\") to give kn yourself",
                                 where, scene.materialName));
  }
  if (k->name == "integration.tc_over_dt" && scene.accuracy) {
    throw SceneError(fmt::format("{}: integration.tc_over_dt is set by integration.accuracy = \"{}\": clear it "
                                 "(--set integration.accuracy=\"\") to give t_c/dt yourself",
                                 where, toString(*scene.accuracy)));
  }
  assign(scene, *k, *parsed.get("v"), where);
  resolveMaterial(scene, where);
  if (k->name == "integration.accuracy") resolveAccuracy(scene);
}

void validate(const Scene& s, const std::string& source) {
  for (const Key& k : registry()) {
    std::visit(
        [&](auto member) {
          using T = typename FieldType<decltype(member)>::type;
          if constexpr (std::is_same_v<T, double>) {
            checkRange(k, s.*member, source);
          } else if constexpr (std::is_same_v<T, std::optional<double>>) {
            if (s.*member) checkRange(k, *(s.*member), source);
          } else if constexpr (std::is_same_v<T, std::int64_t>) {
            checkRange(k, static_cast<double>(s.*member), source);
          }
        },
        k.field);
  }
  const auto fail = [&](const std::string& text) { throw SceneError(fmt::format("{}: {}", source, text)); };
  if (s.thetaAboveRepose && !s.reposeAngle) {
    fail("run.theta is given relative to the angle of repose, but run.repose_angle is not set: set it to the "
         "measured angle of repose of this bed (degrees)");
  }
  if (s.startFrom() != StartFrom::Pour && s.file.empty()) {
    fail(fmt::format("start.from = \"{}\" needs start.file (the {} to start from)", toString(s.from),
                     s.startFrom() == StartFrom::State ? "state.h5" : "LAMMPS data file"));
  }
  if (s.startFrom() == StartFrom::Pour && !s.stage.empty() && s.stage != "pour") {
    fail("start.stage is only for a run that starts from a saved state (start.from = \"state\")");
  }
  if (s.law == core::NormalLaw::SoftHertz && !(s.softKn > 0.0)) {
    fail("contact.law = \"soft-hertz\" needs the layer's stiffness contact.soft_kn > 0 (mg/d) and its thickness "
         "contact.soft_overlap (d)");
  }
  try {
    // Every derived constant (gamma_n, t_c, dt) is computable, and dt resolves a collision in >= 5 steps.
    s.timeStepAt(s.kn, std::pow(1.0 - s.sigma, 3.0));
  } catch (const core::ParameterError& e) {
    fail(e.what());
  }
  if (s.prepareKn && s.rampTime < 10.0 && *s.prepareKn != s.kn) {
    fail(fmt::format("ramp.time = {} is too short: a kn ramp from pour.kn to contact.kn takes at least 10 sqrt(d/g) "
                     "(the stored elastic energy scales with kn)",
                     s.rampTime));
  }
  if (!s.sweepKey.empty() || !s.sweepValues.empty()) {
    const Key* k = findKey(s.sweepKey);
    if (!k || k->name.rfind("sweep.", 0) == 0 ||
        !(std::holds_alternative<double Scene::*>(k->field) || std::holds_alternative<std::optional<double> Scene::*>(k->field) ||
          std::holds_alternative<std::int64_t Scene::*>(k->field))) {
      fail(fmt::format("sweep.key = \"{}\" is not a numeric scene key (for example \"contact.kn\")", s.sweepKey));
    }
    if (s.sweepValues.empty()) fail("sweep.key is set but sweep.values is empty: give the values, e.g. [2e4, 2e5]");
    for (const auto& run : expandSweep(s)) validate(run.scene, source + " (" + run.folder + ")");
  }
  for (double seed : s.sweepSeeds) {
    if (!(seed >= 0.0) || seed != std::floor(seed)) fail(fmt::format("sweep.seeds holds {}: seeds are whole numbers >= 0", seed));
  }
  if (!s.sweepSeeds.empty() && s.sweepKey == "scene.seed") fail("sweep.key = \"scene.seed\" and sweep.seeds both vary the seed: keep one");
  if (s.startFrom() == StartFrom::Pour) {
    const double perLayer = std::floor(s.lx / s.spacing) * std::floor(s.ly / s.spacing);
    if (perLayer < 1.0) fail("the box is narrower than one lattice spacing: raise box.lx and box.ly or lower pour.spacing");
    if (s.lx < 3.0 || s.ly < 3.0) fail("box.lx and box.ly must be at least 3 d (the neighbour cells)");
    if (s.spacing < 1.0 + s.sigma) {
      fail(fmt::format("pour.spacing = {} is smaller than the largest diameter 1 + sigma = {}: raise pour.spacing",
                       s.spacing, 1.0 + s.sigma));
    }
  }
}

std::string toToml(const Scene& scene) {
  std::string out = "# booming scene: every key with its unit; units d, sqrt(d/g), m, mg/d.\n";
  std::string table;
  for (const Key& k : registry()) {
    const std::string t = k.name.substr(0, k.name.find('.'));
    if (t != table) {
      out += fmt::format("\n[{}]\n", t);
      table = t;
    }
    const std::string value = formatValue(scene, k);
    std::string comment = k.doc;
    if (!k.unit.empty()) comment = fmt::format("[{}] {}", k.unit, comment);
    if (!k.choices.empty()) {
      std::string list;
      for (const auto& c : k.choices) list += (list.empty() ? "" : " | ") + (c.empty() ? std::string("\"\"") : c);
      comment += " (" + list + ")";
    }
    const std::string leaf = k.name.substr(k.name.find('.') + 1);
    if (value.empty()) {
      out += fmt::format("# {} =   # {} (unset)\n", leaf, comment);
    } else {
      out += fmt::format("{} = {}   # {}\n", leaf, value, comment);
    }
  }
  return out;
}

std::vector<SweepRun> expandSweep(const Scene& scene) {
  if (scene.sweepValues.empty() && scene.sweepSeeds.empty()) return {{"", scene, 0.0, scene.seed}};
  std::vector<SweepRun> points;
  if (scene.sweepValues.empty()) {
    Scene s = scene;
    s.sweepSeeds.clear();
    points.push_back({"", s, 0.0, scene.seed});
  } else {
    const std::string leaf = scene.sweepKey.substr(scene.sweepKey.find('.') + 1);
    for (double v : scene.sweepValues) {
      SweepRun r{fmt::format("{}-{}", leaf, v), scene, v, scene.seed};
      r.scene.sweepKey.clear();
      r.scene.sweepValues.clear();
      r.scene.sweepSeeds.clear();
      const Key* k = findKey(scene.sweepKey);
      const bool integer = k && std::holds_alternative<std::int64_t Scene::*>(k->field);
      applyOverride(r.scene, fmt::format("{}={}", scene.sweepKey, integer ? fmt::format("{}", std::llround(v)) : fmt::format("{:e}", v)));
      r.scene.name = scene.name + "/" + r.folder;
      points.push_back(std::move(r));
    }
  }
  if (scene.sweepSeeds.empty()) return points;
  std::vector<SweepRun> runs;
  for (const SweepRun& p : points) {
    for (double seed : scene.sweepSeeds) {
      SweepRun r = p;
      r.seed = std::llround(seed);
      r.scene.seed = r.seed;
      const std::string sub = fmt::format("seed-{}", r.seed);
      r.folder = p.folder.empty() ? sub : p.folder + "/" + sub;
      r.scene.name = scene.name + "/" + r.folder;
      runs.push_back(std::move(r));
    }
  }
  return runs;
}

std::vector<std::string> allKeys() {
  std::vector<std::string> names;
  for (const Key& k : registry()) names.push_back(k.name);
  return names;
}

std::filesystem::path sceneDirectory() {
  if (const char* env = std::getenv("BOOMING_SCENES")) return env;
  return assetDirectory() / "scenes";
}

std::vector<std::string> shippedScenes() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(sceneDirectory(), ec)) {
    if (entry.path().extension() == ".toml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path resolveScenePath(const std::string& nameOrPath) {
  const std::filesystem::path asPath(nameOrPath);
  if (std::filesystem::exists(asPath) && std::filesystem::is_regular_file(asPath)) return asPath;
  const auto shipped = sceneDirectory() / (nameOrPath + ".toml");
  if (std::filesystem::exists(shipped)) return shipped;
  throw SceneError(fmt::format("{}: no such scene file or shipped scene; shipped scenes: {}", nameOrPath,
                               fmt::join(shippedScenes(), ", ")));
}

}  // namespace booming::scene
