// The quick plan (one record of each steady state the full study shipped) and the report's verdicts on it: what a
// quick run settles, what it says plainly it cannot, and the closing section that follows from the verdicts.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>

#include "study/plan.hpp"
#include "study/point_pool.hpp"
#include "study/report.hpp"
#include "study/study.hpp"

namespace booming::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct TempFolder {
  fs::path path;
  TempFolder() {
    path = fs::temp_directory_path() / ("booming-quick-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempFolder() { fs::remove_all(path); }
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

json entry(const std::string& point, double theta, double offset) {
  return {{"point", point},     {"group", fmt::format("flow kn=2e+06 repose{:+g}", offset)},
          {"bed", "n8000"},     {"grains", 8000},
          {"sigma", 0.0},       {"kn", 2e6},
          {"theta", theta},     {"file", "state-" + std::to_string(theta) + ".h5"},
          {"equilibrated", 150}, {"trend_per_window", 0.001},
          {"friction_excess", 0.002}, {"repose_angle", 18.25},
          {"repose_half_width", 0.25}, {"offset", offset},
          {"full_record_f_v", nullptr}, {"full_record_length", nullptr}};
}

// A manifest of the two flows at the paper's stiffness, each state a copy of a shipped prepared one.
void shipTwo(const fs::path& folder) {
  json states = json::array({entry("flow/kn2e+06-n8000/theta18.65", 18.65, 0.4), entry("flow/kn2e+06-n8000/theta19.15", 19.15, 0.9)});
  for (const auto& e : states) fs::copy_file(shippedState("n8000"), folder / e.at("file").get<std::string>());
  write(folder / "steady.json", json{{"source_plan", "full"}, {"states", states}}.dump());
}

// A mode that passes every criterion of the detection rule, at `f` with chain model `chain`.
ModeMeasurement detectedMode(double f, double chain) {
  ModeMeasurement m;
  m.fv = m.peakBin = f;
  m.fvError = 0.01;
  m.fke = f;
  m.prominence = 100.0;
  m.coherence = 0.95;
  m.chain = chain;
  m.bandLow = 0.1 * chain;
  m.bandHigh = 3.0 * chain;
  m.resolution = 0.05;
  m.segments = 9;
  m.segmentDuration = 12.0 / f;
  m.recordLength = 100.0 / f;
  m.layers = 38.5;
  return m;
}

TEST(QuickPlan, AMissingManifestNamesHowToShipIt) {
  TempFolder t;
  try {
    quickPlan(t.path);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("steady.json is missing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scripts/study ship"), std::string::npos) << e.what();
  }
}

TEST(QuickPlan, ADamagedManifestOrAMissingStateIsNamed) {
  TempFolder t;
  write(t.path / "steady.json", "{\"states\": [");
  EXPECT_THROW(quickPlan(t.path), std::invalid_argument);
  write(t.path / "steady.json", json{{"states", json::array({entry("flow/x", 18.65, 0.4)})}}.dump());
  try {
    quickPlan(t.path);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("which is missing"), std::string::npos) << e.what();
  }
  write(t.path / "steady.json", json{{"states", json::array()}}.dump());
  EXPECT_THROW(quickPlan(t.path), std::invalid_argument);
  write(t.path / "steady.json", json{{"source_plan", "elsewhere"}, {"states", json::array()}}.dump());
  EXPECT_THROW(quickPlan(t.path), std::invalid_argument);
}

TEST(QuickPlan, RecordsEachShippedStateAsItIsForTheShortestResolvableRecord) {
  TempFolder t;
  shipTwo(t.path);
  const Plan plan = quickPlan(t.path);
  ASSERT_EQ(plan.shipped.size(), 2u);
  // The detection rule resolves 8 half-overlapping segments of 10 periods in (8 + 1) x 10 periods of the mode expected
  // at 0.4 of the chain model sqrt(kn) / (4 nL), nL = 8000 / 200 - 1.5.
  const double expected = 0.4 * std::sqrt(2e6) / (4.0 * (8000.0 / 200.0 - 1.5));
  EXPECT_DOUBLE_EQ(plan.shipped[0].spec.record, std::ceil(90.0 / expected));
  const Survey sv = survey(plan, t.path / "run");
  ASSERT_EQ(sv.points.size(), 2u);
  for (const PointStatus& p : sv.points) {
    ASSERT_TRUE(p.next.has_value());
    EXPECT_EQ(p.next->name, "record");  // no equilibration, no settle: the state is steady already
    const scene::Scene s = segmentScene(plan, p);
    EXPECT_EQ(s.file, p.spec.source.string());
    EXPECT_EQ(s.stage, "run");
    EXPECT_DOUBLE_EQ(s.kn, 2e6);
    EXPECT_DOUBLE_EQ(s.runTime, p.spec.record);
  }
  EXPECT_GT(planEstimate(plan), 0.0);
}

TEST(QuickReport, SettlesOnlyWhatFlowsAtThePapersStiffnessCanAndSaysWhy) {
  TempFolder t;
  shipTwo(t.path);
  const Plan plan = quickPlan(t.path);
  Survey sv = survey(plan, t.path / "run");
  // Not run yet: every statement says so, the question stays open.
  Report before = makeReport(plan, sv, 200e-6);
  for (const Statement& s : before.statements) EXPECT_EQ(s.verdict, Verdict::NotRun) << s.id;
  EXPECT_NE(before.markdown.find("is not complete: its points are still running"), std::string::npos);
  // Both flows recorded with a detected mode at about half the chain model.
  for (PointStatus& p : sv.points) {
    p.next.reset();
    p.state = FlowState::Steady;
    p.record = detectedMode(4.5, 9.04);
  }
  const Report rep = makeReport(plan, sv, 200e-6);
  for (const Statement& s : rep.statements) {
    if (s.id == "oscillation" || s.id == "f_over_chain") {
      EXPECT_EQ(s.verdict, Verdict::Agrees) << s.id << ": " << s.measured;
    } else if (s.id != "dunes") {
      // One stiffness, one depth, no rest, no sigma: a scaling law or a repose angle is never settled here.
      EXPECT_EQ(s.verdict, Verdict::NotRun) << s.id;
      EXPECT_EQ(s.measured.rfind("a quick run cannot settle this", 0), 0u) << s.id << ": " << s.measured;
    }
  }
  EXPECT_NE(rep.markdown.find("**What a quick run cannot settle**"), std::string::npos);
  EXPECT_NE(rep.markdown.find("## What the paper says, and what we now know (from a quick run)"), std::string::npos);
  EXPECT_NE(rep.markdown.find("ring in their lowest vertical mode"), std::string::npos);
  // One distance recorded with its mode, the other not yet: not run (never agrees early), and the closing words say
  // what is known so far.
  {
    Survey partial = sv;
    partial.points[1].record.reset();
    partial.points[1].next = Segment{"record", false};
    const Report r = makeReport(plan, partial, 200e-6);
    EXPECT_EQ(r.statements[1].verdict, Verdict::NotRun);
    EXPECT_NE(r.markdown.find("so far the flow rings with a detected mode at repose +0.4 deg"), std::string::npos) << r.markdown;
  }
  // A flow that stopped at one distance (done, no record) is not "still to come": the oscillation is not detected
  // there, never waiting for a record that will not come.
  {
    Survey stopped = sv;
    stopped.points[1].record.reset();
    stopped.points[1].state = FlowState::Stopped;
    const Report r = makeReport(plan, stopped, 200e-6);
    EXPECT_EQ(r.statements[1].verdict, Verdict::NotDetected) << r.statements[1].measured;
  }
  // Detected at one distance only: the oscillation is not detected, and the closing words say where it was.
  sv.points[1].record->prominence = 2.0;
  const Report half = makeReport(plan, sv, 200e-6);
  EXPECT_EQ(half.statements[1].id, "oscillation");
  EXPECT_EQ(half.statements[1].verdict, Verdict::NotDetected);
  EXPECT_NE(half.markdown.find("rings with a detected mode at repose +0.4 deg but not at repose +0.9 deg"), std::string::npos)
      << half.markdown;
}

TEST(QuickReport, ShowsTheFiguresDrawnBesideItUnderWhatTheyShow) {
  TempFolder t;
  shipTwo(t.path);
  const Plan plan = quickPlan(t.path);
  const Survey sv = survey(plan, t.path / "run");
  EXPECT_EQ(makeReport(plan, sv, 200e-6).markdown.find("## Figures"), std::string::npos);
  const Report rep = makeReport(plan, sv, 200e-6, {"frequency_kn.png", "mode_shape_rest.png"});
  const std::size_t figures = rep.markdown.find("## Figures");
  ASSERT_NE(figures, std::string::npos);
  EXPECT_LT(figures, rep.markdown.find("## The runs"));
  const std::size_t shape = rep.markdown.find("![mode_shape_rest.png](mode_shape_rest.png)");
  ASSERT_NE(shape, std::string::npos);
  EXPECT_LT(rep.markdown.find("mode shapes against the quarter wave"), shape);
  EXPECT_LT(rep.markdown.find("![frequency_kn.png](frequency_kn.png)"), shape);
  EXPECT_EQ(json::parse(rep.json).at("figures"), json({"frequency_kn.png", "mode_shape_rest.png"}));
}

// A finished segment of a flow at theta: its summary and its window (vx_bed's halves), and a mode when it is a record.
void segment(const fs::path& dir, double theta, double firstHalf, double secondHalf, double fv = 0.0) {
  fs::create_directories(dir);
  write(dir / "summary.json", "{}");
  const double tanTheta = std::tan(theta * std::numbers::pi / 180.0);
  json w = {{"record", {{"start", 0.0}, {"end", 25.0}, {"mean_vx_bed", 0.5 * (firstHalf + secondHalf)}, {"final_vx_bed", secondHalf},
                        {"friction", tanTheta}, {"tan_theta", tanTheta}, {"first_half_vx_bed", firstHalf},
                        {"second_half_vx_bed", secondHalf}}},
            {"wall_seconds", 1.0}, {"grain_steps", 1e6}};
  if (fv > 0.0) w["mode"] = {{"f_v", fv}, {"prominence", 100.0}, {"coherence", 0.95}};
  write(dir / "window.json", w.dump());
}

// A point of the full plan's main bed from the shipped state, recorded for 100 sqrt(d/g).
PointSpec mainBedPoint(const Plan& plan, PointKind kind, const std::string& name, double theta) {
  PointSpec spec;
  spec.kind = kind;
  spec.name = name;
  spec.bed = plan.main;
  spec.theta = theta;
  spec.source = shippedState("n8000");
  spec.record = 100.0;
  return spec;
}

TEST(StudyFlow, ARecordThatDriftsIsATransientTheFlowEquilibratesOnAndIsRecordedAgain) {
  TempFolder t;
  const Plan plan = fullPlan();
  PointSpec spec = mainBedPoint(plan, PointKind::Flow, "flow/drifting", 19.15);
  spec.kn = 2e4;
  const fs::path dir = t.path / spec.name;
  // Steady by its draft windows, settled, then a record that slows by 26% over its length.
  for (int k = 0; k < plan.steady.minimumWindows; ++k) segment(dir / fmt::format("eq-{:02d}", k), spec.theta, 0.5, 0.5);
  segment(dir / "settle", spec.theta, 0.5, 0.5);
  segment(dir / "record", spec.theta, 0.5, 0.37, 0.466);
  PointStatus st = pointStatus(plan, spec, t.path);
  ASSERT_TRUE(st.next.has_value());
  EXPECT_EQ(st.next->name, "re1-00");
  EXPECT_TRUE(st.next->equilibration);
  EXPECT_FALSE(st.next->draft);  // on at the default accuracy, the record's own
  EXPECT_EQ(segmentScene(plan, st).accuracy, scene::Accuracy::Default);
  EXPECT_EQ(segmentScene(plan, st).file, (dir / "record" / "state.h5").string());
  // Steady again over the trend's windows: recorded again, from the last window's state.
  for (int k = 0; k < plan.steady.trendWindows; ++k) segment(dir / fmt::format("re1-{:02d}", k), spec.theta, 0.37, 0.37);
  st = pointStatus(plan, spec, t.path);
  ASSERT_TRUE(st.next.has_value());
  EXPECT_EQ(st.next->name, "record-1");
  EXPECT_EQ(segmentScene(plan, st).accuracy, scene::Accuracy::Default);
  segment(dir / "record-1", spec.theta, 0.37, 0.371, 0.52);
  st = pointStatus(plan, spec, t.path);
  EXPECT_TRUE(st.done());
  EXPECT_EQ(st.state, FlowState::Steady);
  EXPECT_EQ(st.records, 2);
  ASSERT_TRUE(st.record.has_value());
  EXPECT_DOUBLE_EQ(st.record->fv, 0.52);  // the steady record's mode, not the transient's
  EXPECT_EQ(st.recordStart, dir / fmt::format("re1-{:02d}", plan.steady.trendWindows - 1) / "state.h5");
  // Had every record drifted, the flow is a transient: drifted, and its mode is no steady flow's.
  segment(dir / "record-1", spec.theta, 0.37, 0.30, 0.52);
  for (int k = 0; k < plan.steady.trendWindows; ++k) segment(dir / fmt::format("re2-{:02d}", k), spec.theta, 0.30, 0.30);
  segment(dir / "record-2", spec.theta, 0.30, 0.25, 0.55);
  st = pointStatus(plan, spec, t.path);
  EXPECT_TRUE(st.done());
  EXPECT_EQ(st.state, FlowState::Drifted);
  EXPECT_EQ(st.records, plan.steady.recordAttempts);
}

TEST(StudyProgress, APendingFlowRunsAtMostItsWindowsToTheCapThenItsSettleAndRecord) {
  TempFolder t;
  const Plan plan = fullPlan();
  PointSpec spec = mainBedPoint(plan, PointKind::Flow, "flow/accelerating", 19.15);
  spec.kn = 2e5;
  const fs::path dir = t.path / spec.name;
  const int cap = 16;  // 400 sqrt(d/g) in windows of 25
  // Still accelerating after k windows: eq-k runs next, then at most cap - k - 1 windows more of the same cost.
  const auto atMost = [&](int k) {
    for (int j = 0; j < k; ++j) segment(dir / fmt::format("eq-{:02d}", j), spec.theta, 0.5 + 0.1 * j, 0.55 + 0.1 * j);
    const PointStatus st = pointStatus(plan, spec, t.path);
    EXPECT_EQ(st.next->name, fmt::format("eq-{:02d}", k));
    return std::pair{remainingAtMost(plan, st), pointCost(segmentScene(plan, st))};
  };
  const auto [five, window] = atMost(5);
  const auto [six, windowAgain] = atMost(6);
  EXPECT_DOUBLE_EQ(window, windowAgain);
  EXPECT_NEAR(five - six, window, 1e-9 * five);
  const auto [last, lastWindow] = atMost(cap - 1);
  // The last window, then the settle and the record at the default accuracy.
  fs::remove_all(dir);
  for (int j = 0; j < plan.steady.minimumWindows; ++j) segment(dir / fmt::format("eq-{:02d}", j), spec.theta, 0.5, 0.5);
  PointStatus st = pointStatus(plan, spec, t.path);
  ASSERT_EQ(st.next->name, "settle");
  const double settle = pointCost(segmentScene(plan, st));
  const double settleAndRecord = remainingAtMost(plan, st);
  segment(dir / "settle", spec.theta, 0.5, 0.5);
  st = pointStatus(plan, spec, t.path);
  ASSERT_EQ(st.next->name, "record");
  const double record = remainingAtMost(plan, st);
  EXPECT_DOUBLE_EQ(record, pointCost(segmentScene(plan, st)));
  EXPECT_NEAR(settleAndRecord, settle + record, 1e-9 * record);
  EXPECT_NEAR(last, lastWindow + settle + record, 1e-9 * last);
  // The record at the default accuracy (t_c / dt = 50, draft 20) and 4 times as long as a window costs 10 of them.
  EXPECT_NEAR(record / window, 4.0 * 50.0 / 20.0, 0.01);
  // A record that drifted: windows at the default accuracy again, up to the cap, then a record.
  segment(dir / "record", spec.theta, 0.5, 0.37, 0.466);
  st = pointStatus(plan, spec, t.path);
  ASSERT_EQ(st.next->name, "re1-00");
  const double again = pointCost(segmentScene(plan, st));
  EXPECT_NEAR(again / window, 50.0 / 20.0, 0.01);
  EXPECT_NEAR(remainingAtMost(plan, st), cap * again + record, 1e-9 * record);
  // A steady record: nothing more.
  segment(dir / "record", spec.theta, 0.5, 0.5, 0.466);
  EXPECT_EQ(remainingAtMost(plan, pointStatus(plan, spec, t.path)), 0.0);
}

TEST(StudyRest, ARecordTooShortForItsFrequencyIsMadeAgainLongEnoughFromTheSource) {
  TempFolder t;
  const Plan plan = fullPlan();
  PointSpec spec = mainBedPoint(plan, PointKind::Rest, "rest/soft", 0.0);
  spec.ramp = false;
  const fs::path dir = t.path / spec.name;
  // It rang at 0.645, lower than expected: 8 Welch segments of 9.1 periods in its 80 analysed sqrt(d/g).
  segment(dir / "record", 0.0, 0.0, 0.0, 0.645);
  json w = json::parse(std::ifstream(dir / "record" / "window.json"));
  w["mode"]["segments"] = 8;
  w["mode"]["segment_duration"] = 9.1 / 0.645;
  w["mode"]["record_length"] = 80.0;
  write(dir / "record" / "window.json", w.dump());
  PointStatus st = pointStatus(plan, spec, t.path);
  ASSERT_TRUE(st.next.has_value());
  EXPECT_EQ(st.next->name, "record-1");
  EXPECT_TRUE(st.next->fromSource);
  // The rule's 9 x 10 periods at 0.645 (139.5 analysed) with 15% to spare, beside what the first record did not analyse.
  EXPECT_DOUBLE_EQ(st.nextRecord, std::ceil(100.0 + 1.15 * 90.0 / 0.645 - 80.0));
  const scene::Scene s = segmentScene(plan, st);
  EXPECT_EQ(s.file, spec.source.string());  // from the source again, not from the first record's end
  EXPECT_DOUBLE_EQ(s.runTime, st.nextRecord);
  segment(dir / "record-1", 0.0, 0.0, 0.0, 0.647);
  st = pointStatus(plan, spec, t.path);
  EXPECT_TRUE(st.done());
  EXPECT_EQ(st.records, 2);
  EXPECT_DOUBLE_EQ(st.record->fv, 0.647);
  EXPECT_EQ(st.recordFolder, dir / "record-1");
}

TEST(FullReport, PolydispersityIsNotDetectedOnceTheNarrowBedHasNoModeWhateverTheWideOneShows) {
  const Plan plan = fullPlan();
  const auto sigmaPoint = [&](const Bed& bed, bool done, bool detected) {
    PointStatus p;
    p.spec.kind = PointKind::Flow;
    p.spec.bed = bed;
    p.spec.kn = plan.sigmaKn;
    p.spec.theta = 19.25;
    p.spec.name = "flow/" + bed.name;
    p.spec.group = fmt::format("sigma={:g} kn={:g} repose{:+g}", bed.sigma, plan.sigmaKn, plan.sigmaOffset);
    if (done) {
      p.state = FlowState::Steady;
      p.record = detectedMode(0.9, 2.9);
      if (!detected) p.record->coherence = 0.17;
    } else {
      p.next = Segment{"eq-07", true};
    }
    return p;
  };
  const auto verdict = [&](const PointStatus& narrow, const PointStatus& wide) {
    Survey sv;
    sv.points = {narrow, wide};
    for (const Statement& st : makeReport(plan, sv, 200e-6).statements) {
      if (st.id == "sigma") return st.verdict;
    }
    return Verdict::Agrees;
  };
  const Bed& narrow = plan.sigmaBeds.at(0);
  const Bed& wide = plan.sigmaBeds.at(1);
  ASSERT_LT(narrow.sigma, wide.sigma);
  // The narrow bed without a mode decides at once, its control still running or not.
  EXPECT_EQ(verdict(sigmaPoint(narrow, true, false), sigmaPoint(wide, false, false)), Verdict::NotDetected);
  EXPECT_EQ(verdict(sigmaPoint(narrow, true, false), sigmaPoint(wide, true, false)), Verdict::NotDetected);
  // The narrow bed rings: the control decides, once it is done.
  EXPECT_EQ(verdict(sigmaPoint(narrow, true, true), sigmaPoint(wide, false, false)), Verdict::NotRun);
  EXPECT_EQ(verdict(sigmaPoint(narrow, true, true), sigmaPoint(wide, true, false)), Verdict::Agrees);
  EXPECT_EQ(verdict(sigmaPoint(narrow, true, true), sigmaPoint(wide, true, true)), Verdict::Disagrees);
  // Neither done: not run.
  EXPECT_EQ(verdict(sigmaPoint(narrow, false, false), sigmaPoint(wide, false, false)), Verdict::NotRun);
}

TEST(StudyFolder, HoldsOnePlansPoints) {
  TempFolder t;
  write(t.path / "study.json", json{{"plan", "full"}}.dump());
  shipTwo(t.path);
  StudyOptions o;
  o.jobs = 1;
  try {
    runStudy(quickPlan(t.path), t.path, o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("holds the full study"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace booming::study
