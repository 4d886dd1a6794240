// The study's rules: when a flow counts as stopped, steady or undecided; how the angle of repose is
// bracketed; what counts as a detected mode (on synthetic spectra: a coherent tone in noise, noise alone,
// a tone in a record too short to resolve it); how exponents get their verdicts; and how the closing answer
// follows from the statements.

#include <numbers>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/fit.hpp"
#include "analysis/spectrum.hpp"
#include "study/criteria.hpp"
#include "study/detection.hpp"
#include "study/report.hpp"
#include "study/repose.hpp"

namespace booming::study {
namespace {

constexpr double kPi = std::numbers::pi;

Window window(double meanVx, double friction, double tanTheta, double finalVx = -1.0) {
  Window w;
  w.meanVx = meanVx;
  w.finalVx = finalVx < 0.0 ? meanVx : finalVx;
  w.friction = friction;
  w.tanTheta = tanTheta;
  w.end = 25.0;
  return w;
}

TEST(SteadyRule, TrendIsTheRelativeLeastSquaresSlopePerWindow) {
  std::vector<Window> w;
  for (int k = 0; k < 6; ++k) w.push_back(window(2.0 + 0.02 * k, 0.36, 0.36));
  // Over the last four (2.04 .. 2.10, mean 2.07): slope 0.02 per window, 0.02 / 2.07 of the mean.
  EXPECT_NEAR(trendPerWindow(w, 4), 0.02 / 2.07, 1e-12);
  EXPECT_TRUE(std::isnan(trendPerWindow(w, 7)));
}

TEST(SteadyRule, StopsSteadyRunningAndUndecided) {
  const SteadyRule rule;  // 0.5% per window over 4, friction within 0.5%, at least 5 windows, cap 400
  const double t = std::tan(20.0 * kPi / 180.0);
  std::vector<Window> flat;
  for (int k = 0; k < 4; ++k) flat.push_back(window(2.6, t * 1.001, t));
  EXPECT_EQ(judge(flat, rule), FlowState::Running) << "never steady before five windows";
  flat.push_back(window(2.6, t * 1.001, t));
  EXPECT_EQ(judge(flat, rule), FlowState::Steady);
  // The same speeds, but the bulk's friction 1% above tan theta: still decelerating, not steady.
  std::vector<Window> unbalanced;
  for (int k = 0; k < 5; ++k) unbalanced.push_back(window(2.6, t * 1.01, t));
  EXPECT_EQ(judge(unbalanced, rule), FlowState::Running);
  // A trend of 1% per window: not steady.
  std::vector<Window> slowing;
  for (int k = 0; k < 5; ++k) slowing.push_back(window(2.6 * (1.0 - 0.01 * k), t, t));
  EXPECT_EQ(judge(slowing, rule), FlowState::Running);
  // A window that ends at rest stops the flow at once.
  slowing.push_back(window(0.5, t, t, 0.005));
  EXPECT_EQ(judge(slowing, rule), FlowState::Stopped);
  // 16 windows of 25 reach the cap of 400 without passing: undecided.
  std::vector<Window> creeping;
  for (int k = 0; k < 16; ++k) creeping.push_back(window(1.0 - 0.02 * k, t * 1.02, t));
  EXPECT_EQ(judge(creeping, rule), FlowState::Undecided);
  creeping.pop_back();
  EXPECT_EQ(judge(creeping, rule), FlowState::Running);
  // As the study measures them: a window's series starts one sample interval after its start (24.996 of 25). Still
  // 16 windows to the cap, not 17 (the study ran a 17th before).
  std::vector<Window> sampled;
  for (int k = 0; k < 16; ++k) {
    sampled.push_back(window(1.0 - 0.02 * k, t * 1.02, t));
    sampled.back().start = 0.004;
  }
  EXPECT_EQ(judge(sampled, rule), FlowState::Undecided);
  sampled.pop_back();
  EXPECT_EQ(judge(sampled, rule), FlowState::Running);
  // A 17th window, run under the earlier cap, with which the flow passes: judged as run, it was undecided at the 16th.
  std::vector<Window> late;
  for (int k = 0; k < 12; ++k) late.push_back(window(1.0 - 0.02 * k, t * 1.02, t));
  late.push_back(window(0.75, t * 1.10, t));                  // the 13th still out of balance
  for (int k = 0; k < 4; ++k) late.push_back(window(0.75, t, t));  // the 14th to the 17th level and balanced
  for (auto& w : late) w.start = 0.004;
  ASSERT_EQ(late.size(), 17u);
  EXPECT_EQ(judge(late, rule), FlowState::Steady);
  EXPECT_EQ(judgeInOrder(late, rule), FlowState::Undecided);
  late.pop_back();
  EXPECT_EQ(judge(late, rule), FlowState::Undecided);
  // Decided early, judged in order or whole alike.
  EXPECT_EQ(judgeInOrder(flat, rule), FlowState::Steady);
  EXPECT_EQ(judgeInOrder(slowing, rule), FlowState::Stopped);
}

TEST(SteadyRule, UnmeasuredFrictionNeverPassesUnlessNotAsked) {
  SteadyRule rule;
  std::vector<Window> w;
  for (int k = 0; k < 5; ++k) w.push_back(window(2.6, std::nan(""), 0.36));
  EXPECT_EQ(judge(w, rule), FlowState::Running);
  rule.frictionTolerance = INFINITY;
  EXPECT_EQ(judge(w, rule), FlowState::Steady);
}

TEST(SteadyRule, HalvesChange) {
  Window r;
  r.firstHalfVx = 2.0;
  r.secondHalfVx = 1.9;
  EXPECT_NEAR(halvesChange(r), -0.05, 1e-12);
}

// A bed whose true repose angle is `repose`: above it a run flows, below it stops; within `fuzzy` of it the
// run neither stops nor steadies within the cap.
FlowState oracle(double theta, double repose, double fuzzy = 0.0) {
  if (std::abs(theta - repose) < fuzzy) return FlowState::Undecided;
  return theta > repose ? FlowState::Steady : FlowState::Stopped;
}

std::vector<Trial> searchWith(const ReposeSearch& s, double repose, double fuzzy = 0.0) {
  std::vector<Trial> trials;
  for (int round = 0; round < 20; ++round) {
    const auto next = nextCandidates(trials, s);
    if (next.empty()) break;
    for (double theta : next) trials.push_back({theta, oracle(theta, repose, fuzzy)});
  }
  return trials;
}

TEST(ReposeSearch, BracketsTheAngleOnTheGridFromBothSides) {
  const ReposeSearch s{18.5, 0.5, 8};
  for (double repose : {16.8, 18.75, 19.3, 21.2}) {
    const auto trials = searchWith(s, repose);
    const Bracket b = bracketOf(trials, s);
    ASSERT_TRUE(b.found) << repose;
    EXPECT_DOUBLE_EQ(b.flows - b.stops, 0.5);
    EXPECT_LT(b.stops, repose);
    EXPECT_GT(b.flows, repose);
    EXPECT_LE(trials.size(), 8u);
  }
}

TEST(ReposeSearch, FirstTwoCandidatesThenWaitsForRunningTrials) {
  const ReposeSearch s{18.5, 0.5, 8};
  EXPECT_EQ(nextCandidates({}, s), (std::vector<double>{18.5, 19.0}));
  EXPECT_TRUE(nextCandidates({{18.5, FlowState::Stopped}, {19.0, FlowState::Running}}, s).empty());
}

TEST(ReposeSearch, UndecidedRunsAreNeitherEndOfTheBracket) {
  const ReposeSearch s{18.5, 0.5, 8};
  // Runs at 19.0 never settle: the bracket is the stop below and the flow above it.
  const auto trials = searchWith(s, 19.0, 0.1);
  const Bracket b = bracketOf(trials, s);
  ASSERT_TRUE(b.found);
  EXPECT_DOUBLE_EQ(b.stops, 18.5);
  EXPECT_DOUBLE_EQ(b.flows, 19.5);
}

TEST(ReposeSearch, AStopAboveAFlowIsTheirOverlapAndEndsTheSearch) {
  const ReposeSearch s{18.5, 0.5, 8};
  const std::vector<Trial> trials = {{18.5, FlowState::Steady}, {19.0, FlowState::Stopped}};
  const Bracket b = bracketOf(trials, s);
  ASSERT_TRUE(b.found);
  EXPECT_TRUE(b.overlap);
  EXPECT_DOUBLE_EQ(b.stops, 19.0);
  EXPECT_DOUBLE_EQ(b.flows, 18.5);
  EXPECT_DOUBLE_EQ(b.angle(), 18.75);
  EXPECT_DOUBLE_EQ(b.halfWidth(), 0.25);
  EXPECT_TRUE(nextCandidates(trials, s).empty());
  // A wider overlap (the highest stop two steps above the lowest flow) is the whole band of mixed outcomes.
  const Bracket wide = bracketOf({{18.5, FlowState::Steady}, {19.0, FlowState::Steady}, {19.5, FlowState::Stopped}}, s);
  ASSERT_TRUE(wide.found && wide.overlap);
  EXPECT_DOUBLE_EQ(wide.angle(), 19.0);
  EXPECT_DOUBLE_EQ(wide.halfWidth(), 0.5);
  // The ordinary bracket is no overlap.
  EXPECT_FALSE(bracketOf({{18.5, FlowState::Stopped}, {19.0, FlowState::Steady}}, s).overlap);
}

TEST(ReposeSearch, GivesUpAfterMaxTrials) {
  const ReposeSearch s{18.5, 0.5, 3};
  const auto trials = searchWith(s, 25.0);
  EXPECT_EQ(trials.size(), 3u);
  EXPECT_FALSE(bracketOf(trials, s).found);
}

// A synthetic record of a bed's mean vz and its bottom and top layers: a tone of amplitude `a` at `f` in
// white noise (independent in each layer), sampled every dt for `length`.
ModeMeasurement synthetic(double f, double a, double noise, double length, double coherentNoise = 0.0) {
  const double dt = 0.01;
  const std::size_t n = static_cast<std::size_t>(length / dt);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> bed(n), bottom(n), top(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double tone = a * std::sin(2.0 * kPi * f * static_cast<double>(i) * dt);
    const double common = coherentNoise * g(rng);
    bottom[i] = 0.3 * tone + noise * g(rng) + common;
    top[i] = tone + noise * g(rng) + common;
    bed[i] = 0.6 * tone + noise * g(rng) + common;
  }
  const std::size_t segment = analysis::segmentLengthFor(n);
  const analysis::Spectrum s = analysis::welch(bed, dt, segment);
  const double chain = f / 0.6;
  const analysis::Peak peak = analysis::findPeak(s, 0.1 * chain, 3.0 * chain);
  ModeMeasurement m;
  m.fv = peak.frequency;
  m.peakBin = peak.frequency;
  m.prominence = peak.ratio;
  m.coherence = analysis::coherence(bottom, top, dt, segment)[peak.index];
  m.chain = chain;
  m.bandLow = 0.1 * chain;
  m.bandHigh = 3.0 * chain;
  m.resolution = s.resolution;
  m.segments = static_cast<int>(s.segments);
  m.segmentDuration = static_cast<double>(segment) * dt;
  m.recordLength = static_cast<double>(n) * dt;
  return m;
}

TEST(Detection, ACoherentToneInNoiseIsAMode) {
  const Detection d = detect(synthetic(2.0, 1.0, 0.5, 100.0));
  EXPECT_TRUE(d.detected) << d.why();
}

TEST(Detection, NoiseAloneIsNotAMode) {
  const Detection d = detect(synthetic(2.0, 0.0, 0.5, 100.0));
  EXPECT_FALSE(d.detected);
  EXPECT_NE(d.why().find("not prominent"), std::string::npos) << d.why();
}

TEST(Detection, AToneTooShortToResolveIsNotAMode) {
  // 12 sqrt(d/g) at f = 2: 8 segments of 1.3 periods (the rule asks for 10).
  const Detection d = detect(synthetic(2.0, 1.0, 0.1, 12.0));
  EXPECT_FALSE(d.detected);
  EXPECT_NE(d.why().find("not resolved"), std::string::npos) << d.why();
}

TEST(Detection, APeakOfIncoherentLayersIsNotAMode) {
  ModeMeasurement m = synthetic(2.0, 1.0, 0.5, 100.0);
  m.coherence = 0.06;  // the quick study's kn 2e5 "peak"
  const Detection d = detect(m);
  EXPECT_FALSE(d.detected);
  EXPECT_NE(d.why().find("not coherent"), std::string::npos);
}

TEST(Detection, APeakAtTheBandsEdgeIsNotAMode) {
  ModeMeasurement m = synthetic(2.0, 1.0, 0.5, 100.0);
  m.peakBin = m.bandLow + 0.5 * m.resolution;
  EXPECT_NE(detect(m).why().find("edge"), std::string::npos);
}

TEST(Verdicts, ExponentsNeedThreeDetectedPointsAndAgreeWithinTheirErrors) {
  analysis::PowerLaw p;
  p.exponent = 0.47;
  p.exponentError = 0.02;
  p.points = 2;
  EXPECT_EQ(exponentVerdict(p, 0.5), Verdict::NotDetected);
  p.points = 3;
  EXPECT_EQ(exponentVerdict(p, 0.5), Verdict::Agrees);       // 0.03 <= 2 x 0.02 + 0.05
  p.exponent = 0.20;
  p.exponentError = 0.03;
  EXPECT_EQ(exponentVerdict(p, 0.5), Verdict::Disagrees);    // 0.30 > 0.06 + 0.05
  EXPECT_EQ(toString(Verdict::NotDetected), "not detected");
}

// A statement as the report makes it; the `oscillation` statement's values say, per distance above repose, whether a
// mode was detected and whether the flow was steady when recorded.
Statement statement(const std::string& id, Verdict verdict, std::vector<std::pair<std::string, double>> values = {}) {
  Statement s;
  s.id = id;
  s.verdict = verdict;
  s.values = std::move(values);
  return s;
}

bool says(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The `oscillation` statement's values at the two distances above repose: detected and steady at each.
std::vector<std::pair<std::string, double>> atTwoDistances(bool detected04, bool steady04, bool detected09, bool steady09) {
  const auto flag = [](bool b) { return b ? 1.0 : 0.0; };
  return {{"detected_repose+0.4", flag(detected04)}, {"steady_repose+0.4", flag(steady04)},
          {"detected_repose+0.9", flag(detected09)}, {"steady_repose+0.9", flag(steady09)}};
}

TEST(ClosingAnswer, WhileTheFlowsRunTheQuestionStaysOpenAndNamesWhatRangSoFar) {
  Report rep;
  rep.statements = {statement("oscillation", Verdict::NotRun, {{"detected_repose+0.4", 1.0}, {"steady_repose+0.4", 1.0}})};
  const std::string a = closingAnswer(rep);
  EXPECT_TRUE(says(a, "is not complete")) << a;
  EXPECT_TRUE(says(a, "detected mode at repose +0.4 deg")) << a;
  EXPECT_TRUE(says(a, "stays open")) << a;
  rep.statements = {statement("oscillation", Verdict::NotRun, {})};
  EXPECT_TRUE(says(closingAnswer(rep), "its points are still running")) << closingAnswer(rep);
}

TEST(ClosingAnswer, AModeOnlyInTheSlowSteadyFlowAndAnUnsteadyFasterFlowIsSaidSo) {
  Report rep;
  rep.statements = {statement("oscillation", Verdict::NotDetected, atTwoDistances(true, true, false, false))};
  const std::string a = closingAnswer(rep);
  EXPECT_TRUE(says(a, "rings with a detected mode at repose +0.4 deg; at repose +0.9 deg the flow did not become steady")) << a;
  EXPECT_TRUE(says(a, "not in the faster flow above it")) << a;
  EXPECT_FALSE(says(a, "Hz")) << a;  // nothing is carried to a dune from a statement that was not detected
}

TEST(ClosingAnswer, SteadyFlowsWithoutAModeDoNotSupportTheClaimAndTheBedAtRestIsNamed) {
  Report rep;
  rep.statements = {statement("oscillation", Verdict::NotDetected, atTwoDistances(false, true, false, true)),
                    statement("rest", Verdict::Agrees)};
  const std::string a = closingAnswer(rep);
  EXPECT_TRUE(says(a, "near their own angle of repose (repose +0.4 deg, repose +0.9 deg) show no detected mode")) << a;
  EXPECT_TRUE(says(a, "do not support")) << a;
  EXPECT_TRUE(says(a, "Beds brought to rest do ring")) << a;
  rep.statements[1].verdict = Verdict::NotDetected;
  EXPECT_TRUE(says(closingAnswer(rep), "Not every bed brought to rest rang")) << closingAnswer(rep);
  rep.statements.pop_back();
  EXPECT_FALSE(says(closingAnswer(rep), "brought to rest")) << closingAnswer(rep);
}

TEST(ClosingAnswer, AModeAtOneSteadyDistanceOnlyIsNotRobust) {
  Report rep;
  rep.statements = {statement("oscillation", Verdict::NotDetected, atTwoDistances(true, true, false, true))};
  const std::string a = closingAnswer(rep);
  EXPECT_TRUE(says(a, "at repose +0.4 deg but not at repose +0.9 deg")) << a;
  EXPECT_TRUE(says(a, "not a robust property")) << a;
}

TEST(ClosingAnswer, ADetectedOscillationIsCarriedToADuneFromTheMeasuredValues) {
  Report rep;
  rep.statements = {statement("oscillation", Verdict::Agrees, {{"detected_repose+0.4", 1.0}, {"detected_repose+0.9", 1.0}}),
                    statement("dunes", Verdict::Agrees, {{"f_hz", 450.0}, {"f_hz_error", 40.0}, {"softening_for_90hz", 25.0}})};
  rep.beyond = {statement("hertz_glass", Verdict::Agrees, {{"f_hz", 470.0}})};
  const std::string a = closingAnswer(rep);
  EXPECT_TRUE(says(a, "450 +- 40 Hz, 5.0 times the ~90 Hz")) << a;
  EXPECT_TRUE(says(a, "contacts 25 times softer")) << a;
  EXPECT_TRUE(says(a, "real glass at H/d = 500 rings near 470 Hz")) << a;
  rep.statements[1].values = {{"f_hz", std::nan("")}};
  EXPECT_TRUE(says(closingAnswer(rep), "Too few detected flows")) << closingAnswer(rep);
}

}  // namespace
}  // namespace booming::study
