// The steady states the full study ships (assets/reproduce/steady/) and the quick plan that records them.

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/text_file.hpp"
#include "study/json_numbers.hpp"
#include "scene/scene.hpp"
#include "study/plan.hpp"
#include "study/study.hpp"

namespace booming::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kManifest = "steady.json";

using detail::number;
using detail::numberOf;

// "flow/kn2e+06-n8000/theta18.65" -> "flow-kn2e+06-n8000-theta18.65.h5"
std::string fileFor(const std::string& point) {
  std::string f = point;
  for (char& c : f) {
    if (c == '/') c = '-';
  }
  return f + ".h5";
}

json toJson(const ShippedState& s) {
  const PointSpec& p = s.spec;
  return {{"point", p.name},
          {"group", p.group},
          {"bed", p.bed.name},
          {"grains", p.bed.grains},
          {"sigma", p.bed.sigma},
          {"bed_scene", p.bed.scene},
          {"bed_sets", p.bed.sets},
          {"kn", p.kn},
          {"theta", p.theta},
          {"seed", p.seed},
          {"file", s.file},
          {"equilibrated", s.equilibrated},
          {"trend_per_window", number(s.trend)},
          {"friction_excess", number(s.friction)},
          {"repose_angle", number(s.reposeAngle)},
          {"repose_half_width", number(s.reposeHalfWidth)},
          {"offset", number(s.offset)},
          {"full_record_f_v", number(s.fullRecordFv)},
          {"full_record_length", number(s.fullRecordLength)}};
}

ShippedState shippedOf(const json& j, const fs::path& folder) {
  ShippedState s;
  PointSpec& p = s.spec;
  p.name = j.at("point").get<std::string>();
  p.group = j.at("group").get<std::string>();
  p.kind = PointKind::Flow;
  p.bed.name = j.at("bed").get<std::string>();
  p.bed.grains = j.at("grains").get<std::int64_t>();
  p.bed.sigma = j.at("sigma").get<double>();
  p.bed.scene = j.value("bed_scene", "");
  p.bed.sets = j.value("bed_sets", std::vector<std::string>{});
  p.kn = j.at("kn").get<double>();
  p.sourceKn = p.kn;
  p.theta = j.at("theta").get<double>();
  p.seed = j.value("seed", 1);
  s.file = j.at("file").get<std::string>();
  p.source = folder / s.file;
  p.ramp = false;
  p.steadyStart = true;
  s.equilibrated = numberOf(j, "equilibrated");
  s.trend = numberOf(j, "trend_per_window");
  s.friction = numberOf(j, "friction_excess");
  s.reposeAngle = numberOf(j, "repose_angle");
  s.reposeHalfWidth = numberOf(j, "repose_half_width");
  s.offset = numberOf(j, "offset");
  s.fullRecordFv = numberOf(j, "full_record_f_v");
  s.fullRecordLength = numberOf(j, "full_record_length");
  return s;
}

}  // namespace

fs::path shippedSteadyFolder() { return scene::sceneDirectory().parent_path() / "reproduce" / "steady"; }

double quickRecordLength(const Plan& plan, double frequency) {
  // Half-overlapping Welch segments whose length is a power of two no longer than 2 T / (k + 1): the shortest
  // ones are T / (k + 1), so k segments of p periods need T >= (k + 1) p periods.
  const double periods = (plan.detection.segments + 1) * plan.detection.periodsPerSegment;
  return std::clamp(std::ceil(periods / frequency), plan.recordMin, plan.recordMax);
}

Plan quickPlan(const fs::path& folder) {
  const fs::path manifest = folder / kManifest;
  std::ifstream in(manifest);
  if (!in) {
    throw std::invalid_argument(fmt::format("{} is missing: booming reproduce --quick records the steady states the full study "
                                            "ships; ship them with scripts/study ship (or booming reproduce -o STUDY --ship {})",
                                            manifest.string(), folder.string()));
  }
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw std::invalid_argument(fmt::format("{} is not valid JSON ({}): ship the steady states again (scripts/study ship)",
                                            manifest.string(), e.what()));
  }
  const std::string source = j.value("source_plan", "full");
  if (source != "full" && source != "smoke") {
    throw std::invalid_argument(fmt::format("{}: source_plan \"{}\" is not a study plan (full, smoke)", manifest.string(), source));
  }
  Plan plan = source == "smoke" ? smokePlan() : fullPlan();
  plan.name = "quick";
  plan.source = source;
  try {
    for (const json& e : j.at("states")) {
      ShippedState s = shippedOf(e, folder);
      if (!fs::exists(s.spec.source)) {
        throw std::invalid_argument(fmt::format("{} lists {}, which is missing: ship the steady states again (scripts/study ship)",
                                                manifest.string(), s.spec.source.string()));
      }
      s.spec.record = quickRecordLength(plan, expectedFlowFrequency(plan, s.spec.bed, s.spec.kn));
      plan.shipped.push_back(std::move(s));
    }
  } catch (const json::exception& e) {
    throw std::invalid_argument(fmt::format("{} is damaged ({}): ship the steady states again (scripts/study ship)", manifest.string(),
                                            e.what()));
  }
  if (plan.shipped.empty()) {
    throw std::invalid_argument(fmt::format("{} lists no steady state: the full study has not shipped any yet (its progress: "
                                            "docs/reproduce/report.md); once its flows at the stiffest kn have settled, scripts/study "
                                            "ship copies them here",
                                            manifest.string()));
  }
  return plan;
}

int shipSteadyStates(const Plan& plan, const Survey& sv, const fs::path& folder) {
  json states = json::array();
  fs::create_directories(folder);
  for (const PointStatus& p : sv.points) {
    // The flows at the paper's stiffness (the stiffest kn) on the main bed, once settled: their record starts there.
    // Only steady ones: a flow that reached the cap undecided (still accelerating) is settled and recorded by the
    // full study, but it is no steady state for --quick to start from.
    if (p.spec.kind != PointKind::Flow || !p.settled || p.spec.bed.name != plan.main.name || p.spec.kn != plan.kn.back()) continue;
    // Its steady record done (a flow waiting to be recorded again after a drifted record is not yet steady).
    if (!p.done() || p.state != FlowState::Steady || p.recordStart.empty()) continue;
    ShippedState s;
    s.spec = p.spec;
    s.file = fileFor(p.spec.name);
    s.equilibrated = static_cast<double>(p.windows.size()) * plan.window;
    s.trend = trendPerWindow(p.windows, plan.steady.trendWindows);
    s.friction = frictionExcess(p.windows, plan.steady.trendWindows);
    const std::string group = reposeGroup(plan.main, p.spec.kn);
    s.reposeAngle = sv.brackets.count(group) ? sv.brackets.at(group).angle() : kNaN;
    s.reposeHalfWidth = sv.brackets.count(group) ? sv.brackets.at(group).halfWidth() : kNaN;
    s.offset = p.spec.theta - s.reposeAngle;
    s.fullRecordFv = p.record ? p.record->fv : kNaN;
    s.fullRecordLength = p.record ? p.spec.record : kNaN;
    const fs::path tmp = folder / (s.file + ".tmp");
    fs::copy_file(p.recordStart, tmp, fs::copy_options::overwrite_existing);
    io::syncFile(tmp);
    io::renameFile(tmp, folder / s.file);
    states.push_back(toJson(s));
  }
  const json manifest = {{"source_plan", plan.name},
                         {"what", "steady flows at the stiffest kn, each the state its steady record started from (equilibrated "
                                  "at the point's kn and theta, then settled at the default accuracy, and equilibrated on at it "
                                  "where an earlier record drifted)"},
                         {"states", states}};
  io::writeTextAtomically(folder / kManifest, manifest.dump(1) + "\n");
  return static_cast<int>(states.size());
}

}  // namespace booming::study
