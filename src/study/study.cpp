#include "study/study.hpp"

#include <numbers>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "analysis/bed_modes.hpp"
#include "core/protocol.hpp"
#include "io/h5md.hpp"
#include "io/text_file.hpp"
#include "study/json_numbers.hpp"
#include "study/point_pool.hpp"
#include "study/segment_runner.hpp"

namespace booming::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// JSON has no NaN: unmeasured values are null.
using detail::number;
using detail::numberOf;

json toJson(const Window& w) {
  return {{"start", w.start},         {"end", w.end},       {"mean_vx_bed", number(w.meanVx)},
          {"final_vx_bed", number(w.finalVx)}, {"friction", number(w.friction)}, {"tan_theta", w.tanTheta},
          {"first_half_vx_bed", number(w.firstHalfVx)}, {"second_half_vx_bed", number(w.secondHalfVx)}};
}
Window windowOf(const json& j) {
  Window w;
  w.start = numberOf(j, "start");
  w.end = numberOf(j, "end");
  w.meanVx = numberOf(j, "mean_vx_bed");
  w.finalVx = numberOf(j, "final_vx_bed");
  w.friction = numberOf(j, "friction");
  w.tanTheta = numberOf(j, "tan_theta");
  w.firstHalfVx = numberOf(j, "first_half_vx_bed");
  w.secondHalfVx = numberOf(j, "second_half_vx_bed");
  return w;
}

json toJson(const ModeMeasurement& m) {
  return {{"f_v", number(m.fv)},
          {"f_v_error", number(m.fvError)},
          {"f_ke", number(m.fke)},
          {"f_ke_error", number(m.fkeError)},
          {"prominence", number(m.prominence)},
          {"coherence", number(m.coherence)},
          {"chain", number(m.chain)},
          {"band_low", number(m.bandLow)},
          {"band_high", number(m.bandHigh)},
          {"peak_bin", number(m.peakBin)},
          {"resolution", number(m.resolution)},
          {"segment_duration", number(m.segmentDuration)},
          {"segments", m.segments},
          {"record_length", number(m.recordLength)},
          {"amplitude", number(m.amplitude)},
          {"band_rms", number(m.bandRms)},
          {"mode_shape_deviation", number(m.shapeDeviation)},
          {"from", number(m.from)},
          {"stop_time", number(m.stopTime)},
          {"layers", number(m.layers)}};
}
ModeMeasurement measurementOf(const json& j) {
  ModeMeasurement m;
  m.fv = numberOf(j, "f_v");
  m.fvError = numberOf(j, "f_v_error");
  m.fke = numberOf(j, "f_ke");
  m.fkeError = numberOf(j, "f_ke_error");
  m.prominence = numberOf(j, "prominence");
  m.coherence = numberOf(j, "coherence");
  m.chain = numberOf(j, "chain");
  m.bandLow = numberOf(j, "band_low");
  m.bandHigh = numberOf(j, "band_high");
  m.peakBin = numberOf(j, "peak_bin");
  m.resolution = numberOf(j, "resolution");
  m.segmentDuration = numberOf(j, "segment_duration");
  m.segments = j.value("segments", 0);
  m.recordLength = numberOf(j, "record_length");
  m.amplitude = numberOf(j, "amplitude");
  m.bandRms = numberOf(j, "band_rms");
  m.shapeDeviation = numberOf(j, "mode_shape_deviation");
  m.from = numberOf(j, "from");
  m.stopTime = numberOf(j, "stop_time");
  m.layers = numberOf(j, "layers");
  return m;
}

json readJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + " cannot be read");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("{} is not valid JSON ({}): remove it and rerun to redo that segment's summary",
                                         path.string(), e.what()));
  }
}

std::string segmentName(int k) { return fmt::format("eq-{:02d}", k); }

bool hasRun(const fs::path& dir) { return fs::exists(dir / "summary.json"); }

// The bed's layers before a run: N_mobile / (lx ly), with the base's ~1.5 layers of fixed grains taken off.
double expectedLayers(const Bed& bed, const Plan& plan) {
  double lx = 20.0, ly = 10.0;
  for (const auto& s : plan.sets) {
    if (s.rfind("box.lx=", 0) == 0) lx = std::stod(s.substr(7));
    if (s.rfind("box.ly=", 0) == 0) ly = std::stod(s.substr(7));
  }
  return std::max(2.0, static_cast<double>(bed.grains) / (lx * ly) - 1.5);
}

double chainOf(const Bed& bed, const Plan& plan, double kn) { return std::sqrt(kn) / (4.0 * expectedLayers(bed, plan)); }

// What a finished segment holds: its window.json, or (summary.json without it) nothing yet.
struct SegmentResult {
  bool finished = false;
  json window;
};

}  // namespace

std::string toString(PointKind k) {
  switch (k) {
    case PointKind::Prepare: return "prepare";
    case PointKind::Repose: return "repose";
    case PointKind::Flow: return "flow";
    case PointKind::Rest: return "rest";
  }
  return "?";
}

fs::path shippedState(const std::string& name) { return scene::sceneDirectory().parent_path() / "reproduce" / (name + ".h5"); }

Plan fullPlan() { return Plan{}; }

Plan smokePlan() {
  Plan p;
  p.name = "smoke";
  p.main = {"b400", 400, 0.0, "", "", {}};
  p.kn = {2e4, 8e4};
  p.offsets = {0.4};
  p.depthKn = 8e4;
  p.depthBeds = {{"b600", 600, 0.0, "", "", {}}};
  p.sigmaKn = 2e4;
  p.sigmaBeds = {{"b400s02", 400, 0.2, "", "", {}}};
  p.window = 3.0;
  p.settle = 1.0;
  // Loose rules, short caps: the machinery end to end, not the physics.
  p.steady.minimumWindows = 2;
  p.steady.trendWindows = 2;
  p.steady.trendPerWindow = 10.0;
  p.steady.frictionTolerance = std::numeric_limits<double>::infinity();
  p.steady.cap = 6.0;
  p.reposeFirst = 14.0;
  p.reposeStep = 8.0;
  p.sets = {"box.lx=8", "box.ly=8", "pour.time=4", "tilt.time=2"};
  p.prepareTime = 4.0;
  p.hertzBeds = {{"hertz-b300", 300, 0.0, "", "hertz-depth", {}}};
  p.softBeds = {{"soft-b300", 300, 0.0, "", "soft-layer", {"contact.soft_overlap=1.6e-2"}}};
  p.recordMin = 4.0;
  p.recordMax = 4.0;
  return p;
}

double expectedFlowFrequency(const Plan& plan, const Bed& bed, double kn) { return 0.4 * chainOf(bed, plan, kn); }

double recordLength(const Plan& plan, double frequency) {
  return std::clamp(std::ceil(plan.recordPeriods / frequency), plan.recordMin, plan.recordMax);
}

std::string reposeGroup(const Bed& bed, double kn) { return fmt::format("kn={:g} {}", kn, bed.name); }

const PointStatus* Survey::find(const std::string& name) const {
  for (const auto& p : points) {
    if (p.spec.name == name) return &p;
  }
  return nullptr;
}

// --- one point from its folders ---------------------------------------------------------------------------

namespace {

// A segment's window.json, finishing the segment first if it ran but was not summarised (the study stopped
// between the two).
SegmentResult segmentResult(const Plan& plan, const PointStatus& point, const fs::path& dir) {
  SegmentResult r;
  if (!hasRun(dir)) return r;
  if (!fs::exists(dir / "window.json")) finishSegment(plan, point, dir);
  r.window = readJson(dir / "window.json");
  r.finished = true;
  return r;
}

void account(PointStatus& st, const json& w) {
  st.wallSeconds += w.value("wall_seconds", 0.0);
  st.grainSteps += w.value("grain_steps", 0.0);
}

// A finished record segment (`folder`, its window.json `w`) as the point's record, the `records`-th made: its work,
// the state it left, its window, its mode and any analysis problem.
void takeRecord(PointStatus& st, const fs::path& folder, const json& w, int records) {
  account(st, w);
  st.lastState = folder / "state.h5";
  st.recordFolder = folder;
  st.records = records;
  st.record.reset();
  if (w.contains("mode")) st.record = measurementOf(w.at("mode"));
  if (w.contains("record")) st.recordWindow = windowOf(w.at("record"));
  st.analysisProblem = w.value("analysis_problem", "");
}

// A flow whose record drifted (its halves beyond the tolerance) was not steady while recorded: it equilibrates on in
// windows at the default accuracy (re1-00, re1-01, ...) until they are steady again, and is recorded again (record-1);
// up to plan.steady.recordAttempts records. The point's state and record are its last record's.
void continueAfterDrift(const Plan& plan, PointStatus& st, const fs::path& dir) {
  SteadyRule rule = plan.steady;
  rule.minimumWindows = rule.trendWindows;  // no change of angle or kn at their start: the trend's windows suffice
  for (int attempt = 1; st.recordWindow && std::abs(halvesChange(*st.recordWindow)) > plan.steady.halvesTolerance; ++attempt) {
    if (attempt >= plan.steady.recordAttempts) {
      st.state = FlowState::Drifted;
      return;
    }
    std::vector<Window> more;
    const auto windowName = [&](std::size_t k) { return fmt::format("re{}-{:02d}", attempt, k); };
    for (;;) {
      const SegmentResult r = segmentResult(plan, st, dir / windowName(more.size()));
      if (!r.finished) break;
      account(st, r.window);
      st.lastState = dir / windowName(more.size()) / "state.h5";
      more.push_back(windowOf(r.window.at("record")));
    }
    st.windows.insert(st.windows.end(), more.begin(), more.end());
    st.state = judgeInOrder(more, rule);
    if (st.state == FlowState::Running) {
      st.next = Segment{windowName(more.size()), true, false, false, static_cast<int>(more.size())};
      return;
    }
    if (st.state != FlowState::Steady) {
      // It stopped, or reached the cap again undecided: its last record is kept, for what it shows.
      return;
    }
    const std::string name = fmt::format("record-{}", attempt);
    const SegmentResult record = segmentResult(plan, st, dir / name);
    if (!record.finished) {
      st.next = Segment{name, false};
      return;
    }
    st.recordStart = st.lastState;
    takeRecord(st, dir / name, record.window, attempt + 1);
  }
}

// A bed at rest whose record is too short for the detection rule at the frequency it rang at (lower than expected: the
// soft layers) is recorded again from its source, long enough for the rule (with 15% to spare, at most the plan's
// longest record): record-1. Its record is then that one.
void lengthenUnresolvedRest(const Plan& plan, PointStatus& st, const fs::path& dir) {
  if (!st.record || !(st.record->fv > 0.0) || !std::isfinite(st.record->recordLength)) return;
  const DetectionRule& rule = plan.detection;
  const ModeMeasurement& m = *st.record;
  if (m.segments >= rule.segments && m.fv * m.segmentDuration >= rule.periodsPerSegment) return;  // resolved
  const double needed = (rule.segments + 1) * rule.periodsPerSegment / m.fv;                   // analysed, sqrt(d/g)
  const double length = std::min(std::ceil(st.spec.record + 1.15 * needed - m.recordLength), std::max(plan.recordMax, st.spec.record));
  if (!(length > st.spec.record)) return;
  const SegmentResult again = segmentResult(plan, st, dir / "record-1");
  if (!again.finished) {
    st.next = Segment{"record-1", false, true, true};
    st.nextRecord = length;
    return;
  }
  takeRecord(st, dir / "record-1", again.window, 2);
}

PointStatus statusOf(const Plan& plan, const PointSpec& spec, const fs::path& root) {
  PointStatus st;
  st.spec = spec;
  const fs::path dir = root / spec.name;
  const auto single = [&](const std::string& segment) {
    st.next = Segment{segment, false};
    const SegmentResult r = segmentResult(plan, st, dir / segment);
    if (!r.finished) return;
    takeRecord(st, dir / segment, r.window, 1);
    st.state = FlowState::Steady;
    st.next.reset();
  };
  if (spec.kind == PointKind::Prepare) {
    single("protocol");
    return st;
  }
  if (spec.kind == PointKind::Rest || spec.steadyStart) {
    single("record");
    if (spec.kind == PointKind::Rest && st.done()) lengthenUnresolvedRest(plan, st, dir);
    return st;
  }
  for (int k = 0;; ++k) {
    st.next = Segment{segmentName(k), true, true, false, k};
    const SegmentResult r = segmentResult(plan, st, dir / segmentName(k));
    if (!r.finished) break;
    account(st, r.window);
    st.windows.push_back(windowOf(r.window.at("record")));
    st.lastState = dir / segmentName(k) / "state.h5";
    st.next.reset();
  }
  st.state = judgeInOrder(st.windows, plan.steady);
  if (st.state == FlowState::Running) {
    st.next = Segment{segmentName(static_cast<int>(st.windows.size())), true, true, false, static_cast<int>(st.windows.size())};
    return st;
  }
  st.next.reset();
  if (spec.kind == PointKind::Repose || st.state == FlowState::Stopped) return st;
  // A flow: settle at the default accuracy, then the record.
  const auto settle = segmentResult(plan, st, dir / "settle");
  if (!settle.finished) {
    st.next = Segment{"settle", false};
    return st;
  }
  account(st, settle.window);
  st.settled = true;
  st.lastState = dir / "settle" / "state.h5";
  const auto record = segmentResult(plan, st, dir / "record");
  if (!record.finished) {
    st.next = Segment{"record", false};
    return st;
  }
  st.recordStart = st.lastState;
  takeRecord(st, dir / "record", record.window, 1);
  if (st.state == FlowState::Steady) continueAfterDrift(plan, st, dir);
  return st;
}

}  // namespace

// --- the plan's points, derived from what was measured -------------------------------------------------------

std::string flowGroup(double kn, double offset) { return fmt::format("flow kn={:g} repose{:+g}", kn, offset); }
std::string secondSeedGroup(double kn, double offset) { return flowGroup(kn, offset) + " seed 2"; }
std::string paperAngleGroup(double kn, double theta) { return fmt::format("flow kn={:g} theta={:g}", kn, theta); }

namespace {

std::string pointName(PointKind kind, const Bed& bed, double kn, double theta, std::int64_t seed) {
  return fmt::format("{}/kn{:g}-{}/theta{:.2f}{}", toString(kind), kn, bed.name, theta, seed > 1 ? fmt::format("-seed{}", seed) : "");
}

// A bracket's lower end: its stopping end, or, where the outcomes overlap, its flowing end.
double lowerEnd(const Bracket& b) { return std::min(b.stops, b.flows); }

// The plan's points in order, each as its folders show it; later points are derived from what earlier ones measured.
class SurveyBuilder {
 public:
  SurveyBuilder(const Plan& plan, const fs::path& root) : plan_(plan), root_(root) {}

  Survey build() {
    if (!plan_.shipped.empty()) {
      // The quick plan: its shipped steady states' records, nothing derived.
      for (const ShippedState& s : plan_.shipped) add(s.spec);
      return std::move(sv_);
    }
    // Rests first in the list (they depend on nothing), then the repose searches: kn 2e4 from the paper's
    // neighbourhood, the stiffer ones from its bracket; the flows at repose + offsets from each bracket's flowing
    // end; the depth series at the main bed's repose + the first offset; the polydisperse beds at their own.
    rests();
    std::map<double, Found> found;
    if (const auto base = repose(plan_.main, plan_.kn.front(), plan_.reposeFirst, 0)) {
      found[plan_.kn.front()] = *base;
      for (std::size_t k = plan_.kn.size(); k-- > 1;) {
        // The stiffest first: the study's longest chain (its repose, flows, then the depth series).
        const int priority = k + 1 == plan_.kn.size() ? 1 : 3;
        if (const auto f = repose(plan_.main, plan_.kn[k], lowerEnd(base->bracket), priority)) found[plan_.kn[k]] = *f;
      }
    }
    for (const auto& [kn, f] : found) {
      for (double offset : plan_.offsets) {
        flow(plan_.main, kn, f.bracket.angle() + offset, f.flowing, kn, kn == plan_.kn.back() ? 1 : 3,
             flowGroup(kn, offset));
      }
    }
    if (found.count(plan_.kn.back())) {
      // A second ensemble member of the stiffest flows (after everything else): is their steadiness, and their mode,
      // the bed's or one trajectory's?
      const double kn = plan_.kn.back();
      for (double offset : plan_.secondSeedOffsets) {
        flow(plan_.main, kn, found[kn].bracket.angle() + offset, found[kn].flowing, kn, 7,
             secondSeedGroup(kn, offset), 2);
      }
      // And at the paper's own angle (19.5-20 with its repose 19.1), wherever our repose puts it.
      for (double theta : plan_.paperAngles) {
        flow(plan_.main, kn, theta, found[kn].flowing, kn, 7, paperAngleGroup(kn, theta));
      }
    }
    if (found.count(plan_.depthKn)) {
      const double theta = found[plan_.depthKn].bracket.angle() + plan_.offsets.front();
      for (const Bed& bed : plan_.depthBeds) {
        if (const auto from = source(bed)) {
          // After the flows over kn (priority 3) and the cheap beds beyond the paper (4): the decisive core (steady
          // flows at every kn, the beds at rest) comes first; a deep bed at kn 2e6 costs hours of a core.
          flow(bed, plan_.depthKn, theta, *from, 2e4, 5, fmt::format("depth kn={:g} {}", plan_.depthKn, bed.name));
        }
      }
    }
    polydisperse(found);
    beyond();
    return std::move(sv_);
  }

 private:
  // A repose search's bracket and the state of its flowing end.
  struct Found {
    Bracket bracket;
    fs::path flowing;
  };

  const PointStatus& add(const PointSpec& spec) {
    sv_.points.push_back(statusOf(plan_, spec, root_));
    return sv_.points.back();
  }

  // A bed's source: its shipped state, or the study's own preparation (once done).
  std::optional<fs::path> source(const Bed& bed) {
    if (!bed.state.empty()) return shippedState(bed.state);
    if (sources_.count(bed.name)) return sources_.at(bed.name);
    PointSpec p;
    p.name = "prepare/" + bed.name;
    p.kind = PointKind::Prepare;
    p.bed = bed;
    p.group = "prepare " + bed.name;
    const PointStatus& st = add(p);
    return sources_[bed.name] = st.done() ? std::optional<fs::path>(st.lastState) : std::nullopt;
  }

  PointSpec reposePoint(const Bed& bed, double kn, double theta, std::int64_t seed, const fs::path& from, int priority,
                        const std::string& group) const {
    PointSpec p;
    p.kind = PointKind::Repose;
    p.name = pointName(p.kind, bed, kn, theta, seed);
    p.bed = bed;
    p.kn = kn;
    p.theta = theta;
    p.seed = seed;
    p.source = from;
    p.priority = priority;
    p.group = group;
    return p;
  }

  // The repose search of a bed at kn (first candidates from `first`), then its bracket's ends again from a second
  // ensemble member of the same source.
  std::optional<Found> repose(const Bed& bed, double kn, double first, int priority) {
    const auto from = source(bed);
    if (!from) return std::nullopt;
    const std::string group = reposeGroup(bed, kn);
    const ReposeSearch search{first, plan_.reposeStep, plan_.name == "smoke" ? 3 : 8};
    std::vector<Trial>& trials = sv_.trials[group];
    std::map<double, fs::path> states;
    while (true) {
      const std::vector<double> next = nextCandidates(trials, search);
      if (next.empty()) break;
      for (double theta : next) {
        const PointStatus& st = add(reposePoint(bed, kn, theta, 1, *from, priority, "repose " + group));
        trials.push_back({theta, st.done() ? st.state : FlowState::Running});
        states[theta] = st.lastState;
      }
    }
    const Bracket b = bracketOf(trials, search);
    if (!b.found) return std::nullopt;
    sv_.brackets[group] = b;
    for (double theta : {b.stops, b.flows}) add(reposePoint(bed, kn, theta, 2, *from, priority + 1, "repose " + group + " seed 2"));
    return Found{b, states[b.flows]};
  }

  void flow(const Bed& bed, double kn, double theta, const fs::path& from, double fromKn, int priority, const std::string& group,
            std::int64_t seed = 1) {
    PointSpec p;
    p.kind = PointKind::Flow;
    p.name = pointName(p.kind, bed, kn, theta, seed);
    p.seed = seed;
    p.bed = bed;
    p.kn = kn;
    p.theta = theta;
    p.source = from;
    p.sourceKn = fromKn;
    p.record = recordLength(plan_, expectedFlowFrequency(plan_, bed, kn));
    p.priority = priority;
    p.group = group;
    add(p);
  }

  // The main bed brought to rest at each kn, recorded as it rings.
  void rests() {
    const auto from = source(plan_.main);
    if (!from) return;
    for (double kn : plan_.kn) {
      PointSpec p;
      p.kind = PointKind::Rest;
      p.name = fmt::format("rest/kn{:g}-{}", kn, plan_.main.name);
      p.bed = plan_.main;
      p.kn = kn;
      p.theta = 0.0;
      p.source = *from;
      p.record = 20.0 + recordLength(plan_, 0.5 * chainOf(plan_.main, plan_, kn));
      if (plan_.name == "smoke") p.record = plan_.recordMax;
      // With the stiffest flows' chain (priority 1), and first among its points: the beds at rest are part of the
      // decisive core (they show the mode exists), cost minutes each, and depend on nothing.
      p.priority = 1;
      p.group = fmt::format("rest kn={:g}", kn);
      add(p);
    }
  }

  // The narrow distribution starts at the monodisperse bracket at its kn (once found); the wide one, which barely
  // flows at 20 degrees at kn 2e4, a degree above the first guess.
  void polydisperse(std::map<double, Found>& found) {
    for (const Bed& bed : plan_.sigmaBeds) {
      if (bed.sigma < 0.1 && !found.count(plan_.sigmaKn)) continue;
      const double first = bed.sigma < 0.1 ? lowerEnd(found[plan_.sigmaKn].bracket) : plan_.reposeFirst + 1.0;
      if (const auto f = repose(bed, plan_.sigmaKn, first, 6)) {
        flow(bed, plan_.sigmaKn, f->bracket.angle() + plan_.sigmaOffset, f->flowing, plan_.sigmaKn, 6,
             fmt::format("sigma={:g} kn={:g} repose{:+g}", bed.sigma, plan_.sigmaKn, plan_.sigmaOffset));
      }
    }
  }

  // Beyond the paper: beds at rest with other laws, recorded as they are (their own kn, no ramp).
  void beyond() {
    for (const auto* beds : {&plan_.hertzBeds, &plan_.softBeds}) {
      for (const Bed& bed : *beds) {
        const auto from = source(bed);
        if (!from) continue;
        PointSpec p;
        p.kind = PointKind::Rest;
        p.name = fmt::format("rest/{}", bed.name);
        p.bed = bed;
        const scene::Scene base = scene::loadScene(scene::resolveScenePath(bed.scene));
        p.kn = base.kn;
        p.sourceKn = base.kn;
        p.theta = 0.0;
        p.source = *from;
        p.ramp = false;
        // Beds at rest ring near 0.6 of their own law's chain model (docs/beyond-the-paper.md).
        const double layers = std::max(2.0, static_cast<double>(bed.grains) / (base.lx * base.ly) - 1.5);
        p.record = recordLength(plan_, 0.6 * core::chainModeFrequency(base.contact(), layers));
        // Small beds (500-2000 grains): minutes each, and three statements rest on them.
        p.priority = 4;
        p.group = beds == &plan_.hertzBeds ? "beyond hertz" : "beyond soft";
        add(p);
      }
    }
  }

  const Plan& plan_;
  fs::path root_;
  Survey sv_;
  std::map<std::string, std::optional<fs::path>> sources_;
};

}  // namespace

Survey survey(const Plan& plan, const fs::path& root) { return SurveyBuilder(plan, root).build(); }

PointStatus pointStatus(const Plan& plan, const PointSpec& spec, const fs::path& root) { return statusOf(plan, spec, root); }

Detection detectionOf(const Plan& plan, const PointStatus& p) {
  if (!p.record) return Detection{false, {"no record"}};
  Detection d = detect(*p.record, plan.detection);
  if (p.spec.kind != PointKind::Flow || (p.done() && p.state == FlowState::Steady)) return d;
  const bool peakPasses = d.detected;
  d.detected = false;
  if (!p.done()) {
    d.failed.push_back("not a steady flow yet: its record drifted, and it equilibrates on to be recorded again");
  } else if (p.state == FlowState::Drifted && p.recordWindow) {
    d.failed.push_back(fmt::format("not a steady flow: each of its {} records drifted (the last one's halves {:+.1f}%, needs within {:g}%)",
                                   p.records, 100.0 * halvesChange(*p.recordWindow), 100.0 * plan.steady.halvesTolerance));
  } else if (p.state == FlowState::Stopped) {
    d.failed.push_back("not a steady flow: it stopped while equilibrating on after a drifted record");
  } else {
    d.failed.push_back("not a steady flow: neither stopped nor steady by the cap");
  }
  if (peakPasses) d.failed.back() += " (its peak passes the spectral rule)";
  return d;
}

// --- segments -----------------------------------------------------------------------------------------------

scene::Scene segmentScene(const Plan& plan, const PointStatus& point) {
  const PointSpec& p = point.spec;
  const Segment& seg = *point.next;
  scene::Scene s;
  if (!p.bed.scene.empty()) {
    s = scene::loadScene(scene::resolveScenePath(p.bed.scene));
    s.sweepKey.clear();
    s.sweepValues.clear();
    s.sweepSeeds.clear();
  }
  std::vector<std::string> sets = plan.sets;
  sets.insert(sets.end(), p.bed.sets.begin(), p.bed.sets.end());
  sets.insert(sets.end(), {fmt::format("grains.count={}", p.bed.grains), fmt::format("grains.sigma={}", p.bed.sigma),
                           "integration.energy_audit=off"});
  if (p.kind == PointKind::Prepare) {
    if (p.bed.scene.empty()) sets.insert(sets.end(), {"contact.kn=2e4", "run.theta=20"});
    sets.push_back(fmt::format("run.time={}", plan.prepareTime));
  } else {
    const bool first = point.lastState.empty() || seg.fromSource;
    if (p.bed.scene.empty() || p.ramp) sets.push_back(fmt::format("contact.kn={:e}", p.kn));
    sets.insert(sets.end(), {fmt::format("run.theta={}", p.theta), "start.from=state",
                             "start.file=" + (first ? p.source : point.lastState).string(),
                             first && p.ramp ? "start.stage=ramp" : "start.stage=run"});
    if (first && p.ramp) {
      sets.insert(sets.end(), {fmt::format("pour.kn={:e}", p.sourceKn), fmt::format("ramp.time={}", plan.ramp)});
      if (p.seed > 1) {
        sets.insert(sets.end(), {fmt::format("scene.seed={}", p.seed), fmt::format("start.jitter={}", plan.secondSeedJitter)});
      }
    }
    const double time = seg.equilibration    ? plan.window
                        : seg.name == "settle" ? plan.settle
                        : point.nextRecord > 0 ? point.nextRecord
                                               : p.record;
    sets.push_back(fmt::format("run.time={}", time));
    sets.push_back(fmt::format("integration.accuracy={}", seg.equilibration && seg.draft ? plan.equilibrationAccuracy : "default"));
  }
  for (const auto& a : sets) scene::applyOverride(s, a);
  s.threads = 1;
  s.name = "study/" + p.name + "/" + seg.name;
  scene::validate(s, "study point " + p.name + " " + seg.name);
  return s;
}

void finishSegment(const Plan& plan, const PointStatus& point, const fs::path& dir) {
  (void)plan;
  json out;
  const json summary = readJson(dir / "summary.json");
  out["wall_seconds"] = summary.value("wall_seconds", 0.0);
  double grainSteps = 0.0;
  for (const auto& st : summary.value("stages", json::array())) {
    grainSteps += st.value("steps", 0.0) * static_cast<double>(summary.value("grains", 0));
  }
  out["grain_steps"] = grainSteps;
  out["point"] = point.spec.name;
  out["segment"] = dir.filename().string();
  if (point.spec.kind != PointKind::Prepare) {
    // The window: vx_bed over the segment's run stage, and the bulk's friction.
    const io::SeriesColumn vx = io::readSeries(dir / "series.h5", "vx_bed");
    Window w;
    if (!vx.value.empty()) {
      w.start = vx.time.front();
      w.end = vx.time.back();
      const std::size_t n = vx.value.size(), h = n / 2;
      double all = 0.0, a = 0.0, b = 0.0, last = 0.0;
      std::size_t lastCount = 0;
      for (std::size_t k = 0; k < n; ++k) {
        all += vx.value[k];
        (k < h ? a : b) += vx.value[k];
        if (vx.time[k] >= w.end - 2.0) {
          last += std::abs(vx.value[k]);
          ++lastCount;
        }
      }
      w.meanVx = all / static_cast<double>(n);
      w.firstHalfVx = h ? a / static_cast<double>(h) : kNaN;
      w.secondHalfVx = n - h ? b / static_cast<double>(n - h) : kNaN;
      w.finalVx = lastCount ? last / static_cast<double>(lastCount) : kNaN;
    }
    w.tanTheta = std::tan(point.spec.theta * kDegree);
    w.friction = kNaN;
    const bool record = dir.filename().string().rfind("record", 0) == 0;  // record, record-1, ...
    analysis::AnalysisWindow window;
    try {
      if (record && point.spec.kind == PointKind::Rest) {
        // The bed rings by itself once it has come to rest: analyse from 2 sqrt(d/g) after it stopped.
        const analysis::BedModeReport whole = analysis::analyseBed(dir);
        if (whole.stopTime >= 0.0) window.afterStop = 2.0;
      }
      const analysis::BedModeReport r = analysis::analyseBed(dir, window);
      if (r.stressBalance.measured) w.friction = r.stressBalance.friction;
      if (record) {
        out["mode"] = toJson(measurementOf(r));
        io::writeTextAtomically(dir / "analysis.json", r.json());
      }
    } catch (const std::exception& e) {
      out["analysis_problem"] = e.what();
    }
    out["record"] = toJson(w);
  }
  io::writeTextAtomically(dir / "window.json", out.dump(1) + "\n");
}

// --- running it ---------------------------------------------------------------------------------------------

namespace {

// Grain-steps per sqrt(d/g) of `bed` at `kn` and an accuracy.
double grainStepsPerTime(const Bed& bed, double kn, const std::string& accuracy) {
  scene::Scene s;
  scene::applyOverride(s, "integration.accuracy=" + accuracy);
  scene::applyOverride(s, fmt::format("contact.kn={:e}", kn));
  scene::validate(s, "estimate");
  return static_cast<double>(bed.grains) / s.timeStepAt(kn, 1.0).dt;
}

}  // namespace

double remainingAtMost(const Plan& plan, const PointStatus& point) {
  if (point.done()) return 0.0;
  const Segment& next = *point.next;
  const double nextCost = pointCost(segmentScene(plan, point));
  const double record = grainStepsPerTime(point.spec.bed, point.spec.kn, "default") * point.spec.record;
  if (!next.equilibration) return nextCost + (next.name == "settle" ? record : 0.0);
  // The windows the steady rule runs at most: undecided once their length reaches the cap less half a sqrt(d/g).
  const int cap = static_cast<int>(std::ceil((plan.steady.cap - 0.5) / plan.window));
  const int after = std::max(cap - next.window - 1, 0);
  const double window = grainStepsPerTime(point.spec.bed, point.spec.kn, next.draft ? plan.equilibrationAccuracy : "default") * plan.window;
  double total = nextCost + after * window;
  if (point.spec.kind == PointKind::Flow) {
    total += (next.draft ? grainStepsPerTime(point.spec.bed, point.spec.kn, "default") * plan.settle : 0.0) + record;
  }
  return total;
}

double remainingAtMost(const Plan& plan, const Survey& survey) {
  double total = 0.0;
  for (const PointStatus& p : survey.points) total += remainingAtMost(plan, p);
  return total;
}

double planEstimate(const Plan& plan) {
  // Stated, not measured: per kn 5 repose trials of 200 sqrt(d/g) at draft (2 of them the second seed), two
  // flows of 200 at draft + settle + record, a rest; the depth beds like flows; per polydisperse bed 3 trials
  // and a flow. Grain-steps from each stiffness's time step.
  const auto perTime = grainStepsPerTime;
  double total = 0.0;
  if (!plan.shipped.empty()) {
    for (const ShippedState& s : plan.shipped) total += perTime(s.spec.bed, s.spec.kn, "default") * s.spec.record;
    return total;
  }
  const double eq = plan.name == "smoke" ? 2.0 * plan.window : 200.0;
  const auto flowCost = [&](const Bed& bed, double kn) {
    return perTime(bed, kn, plan.equilibrationAccuracy) * eq +
           perTime(bed, kn, "default") * (plan.settle + recordLength(plan, expectedFlowFrequency(plan, bed, kn)));
  };
  for (double kn : plan.kn) {
    total += 5.0 * perTime(plan.main, kn, plan.equilibrationAccuracy) * eq;
    total += static_cast<double>(plan.offsets.size()) * flowCost(plan.main, kn);
    total += perTime(plan.main, kn, "default") * (30.0 + recordLength(plan, 0.5 * chainOf(plan.main, plan, kn)));
  }
  total += static_cast<double>(plan.secondSeedOffsets.size() + plan.paperAngles.size()) * flowCost(plan.main, plan.kn.back());
  for (const Bed& bed : plan.depthBeds) total += flowCost(bed, plan.depthKn);
  for (const Bed& bed : plan.sigmaBeds) total += 3.0 * perTime(bed, plan.sigmaKn, plan.equilibrationAccuracy) * eq + flowCost(bed, plan.sigmaKn);
  return total;
}

namespace {

// A study's folder holds one plan's points (the quick plan's and the full one's share names): study.json says whose.
void claimFolder(const Plan& plan, const fs::path& root) {
  const fs::path marker = root / "study.json";
  if (fs::exists(marker)) {
    const std::string owner = readJson(marker).value("plan", "");
    if (owner != plan.name) {
      throw std::invalid_argument(fmt::format("{} holds the {} study (its study.json): give the {} plan another folder (-o)",
                                              root.string(), owner, plan.name));
    }
    return;
  }
  io::writeTextAtomically(marker, json{{"plan", plan.name}}.dump() + "\n");
}

}  // namespace

Survey runStudy(const Plan& plan, const fs::path& root, const StudyOptions& options) {
  if (!options.dryRun) {
    fs::create_directories(root);
    claimFolder(plan, root);
  }
  Survey sv = survey(plan, root);
  double done = 0.0;
  for (const auto& p : sv.points) done += p.grainSteps;
  const double estimate = planEstimate(plan);
  const double left = remainingAtMost(plan, sv);
  fmt::print("study {}: {} points known so far ({} done), {:.2g} grain-steps done of an estimated {:.2g}; the points "
             "pending run at most {:.2g} more (each flow to its cap; a repose search's later trials not yet known)\n",
             plan.name, sv.points.size(),
             std::count_if(sv.points.begin(), sv.points.end(), [](const PointStatus& p) { return p.done(); }), done,
             estimate, left);
  if (options.dryRun) {
    for (const auto& p : sv.points) {
      if (!p.done()) fmt::print("  next: {} {}\n", p.spec.name, p.next->name);
    }
    return sv;
  }
  const std::unique_ptr<SegmentRunner> runner = makeSegmentRunner(options.jobs, false, "study", options.threads);
  SegmentRunner& pool = *runner;
  pool.alreadyDone(done);  // the bar shows the whole study; its rate and ETA only this process's work
  pool.expectAtMost(left);
  std::map<std::string, PointStatus> running;  // by the pool's name: point/segment
  std::vector<std::string> failures;
  while (true) {
    std::vector<const PointStatus*> ready;
    for (const auto& p : sv.points) {
      if (p.done()) continue;
      const std::string key = p.spec.name + "/" + p.next->name;
      if (!running.count(key)) ready.push_back(&p);
    }
    std::stable_sort(ready.begin(), ready.end(), [](const PointStatus* a, const PointStatus* b) { return a->spec.priority < b->spec.priority; });
    std::set<std::string> busyPoints;
    for (const auto& [key, st] : running) busyPoints.insert(st.spec.name);
    for (const PointStatus* p : ready) {
      if (!failures.empty() || !pool.idleWorker()) break;
      if (busyPoints.count(p->spec.name)) continue;
      const std::string key = p->spec.name + "/" + p->next->name;
      const scene::Scene sc = segmentScene(plan, *p);
      const fs::path dir = root / p->spec.name / p->next->name;
      fs::create_directories(dir.parent_path());
      if (pool.start(key, sc, dir, pointCost(sc))) {
        running.emplace(key, *p);
        busyPoints.insert(p->spec.name);
      }
    }
    if (!pool.busy()) break;
    const SegmentRunner::Finished finished = pool.waitOne();
    const PointStatus point = running.at(finished.name);
    running.erase(finished.name);
    if (!finished.failure.empty()) {
      failures.push_back(finished.failure);
      fmt::print(stderr, "study: {}; no new segment starts, the running ones finish\n", finished.failure);
      continue;
    }
    finishSegment(plan, point, root / point.spec.name / point.next->name);
    sv = survey(plan, root);
    pool.expectAtMost(remainingAtMost(plan, sv));
  }
  if (!failures.empty()) {
    std::string all;
    for (const auto& f : failures) all += "\n  " + f;
    throw std::runtime_error(fmt::format("{} segment(s) failed (a rerun continues from their checkpoints):{}", failures.size(), all));
  }
  return survey(plan, root);
}

}  // namespace booming::study
