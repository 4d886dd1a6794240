#include "study/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "analysis/fit.hpp"
#include "analysis/hertz.hpp"
#include "core/contact_model.hpp"
#include "core/protocol.hpp"
#include "io/text_file.hpp"
#include "scene/scene.hpp"

namespace booming::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A point's record and whether its mode was detected.
struct Measured {
  const PointStatus* point = nullptr;
  bool recorded = false;
  Detection detection;
  const ModeMeasurement* mode() const { return point && point->record ? &*point->record : nullptr; }
  // Still to come (not in the plan yet, or not finished). A finished point without a record (a flow that stopped)
  // is not pending: it will never have one.
  bool pending() const { return !point || !point->done(); }
};

// A flow's mode counts only as a steady flow's (detectionOf): a record of a flow that was not steady (undecided at the
// cap, or every record drifted) is reported with its peak, but its mode is not detected, and the reason is named.
Measured measuredOf(const Plan& plan, const PointStatus* p) {
  Measured m;
  m.point = p;
  // A flow equilibrating on after a drifted record has no final record yet (its statements wait: not run).
  if (p && p->record && p->done()) {
    m.recorded = true;
    m.detection = detectionOf(plan, *p);
  }
  return m;
}

std::vector<const PointStatus*> pointsOf(const Survey& sv, const std::string& group) {
  std::vector<const PointStatus*> out;
  for (const auto& p : sv.points) {
    if (p.spec.group == group) out.push_back(&p);
  }
  return out;
}

std::string num(double v, const char* format = "{:.3g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("-");
}

// A power law over the detected points only (x, y, y's errors); empty fit (0 points) with fewer than two.
analysis::PowerLaw fitDetected(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& e) {
  std::vector<double> gx, gy, ge;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(x[k] > 0.0) || !(y[k] > 0.0)) continue;
    gx.push_back(x[k]);
    gy.push_back(y[k]);
    if (!e.empty()) ge.push_back(std::max(e[k], 1e-6));
  }
  try {
    return analysis::fitPowerLaw(gx, gy, ge.size() == gx.size() ? ge : std::vector<double>{});
  } catch (const std::invalid_argument&) {
    analysis::PowerLaw none;
    none.points = gx.size();  // too few to fit
    none.exponent = kNaN;
    return none;
  }
}

// Whether any of these points is still to be recorded (a verdict then waits: not run).
bool anyPending(const std::vector<Measured>& points) {
  return std::any_of(points.begin(), points.end(), [](const Measured& m) { return m.pending(); });
}

// The work and one-thread wall time of the survey's segments so far.
struct Totals {
  double wall = 0.0, work = 0.0;
};
Totals totalsOf(const Survey& sv) {
  Totals t;
  for (const auto& p : sv.points) {
    t.wall += p.wallSeconds;
    t.work += p.grainSteps;
  }
  return t;
}

std::string exponentText(const analysis::PowerLaw& p) {
  if (!std::isfinite(p.exponent)) return fmt::format("not fitted ({} detected points)", p.points);
  return fmt::format("{:.3f} +- {:.3f} over {} detected points", p.exponent, p.exponentError, p.points);
}

std::string pointSummary(const Measured& m) {
  if (!m.point) return "not in the plan yet";
  if (!m.point->done()) return fmt::format("{}: not finished", m.point->spec.name);
  if (!m.recorded) {
    return fmt::format("{}: {}{}", m.point->spec.name, m.point->state == FlowState::Stopped ? "the flow stopped" : "no record",
                       m.point->analysisProblem.empty() ? "" : " (" + m.point->analysisProblem + ")");
  }
  const ModeMeasurement& r = *m.mode();
  return fmt::format("{} (theta {:.2f}): f_v = {:.3f} +- {:.3f}, f_KE = {:.3f} (f_KE/f_v {:.2f}), peak {:.3g} x background, "
                     "coherence {:.2f}, {:.2f} of the chain model: {}",
                     m.point->spec.name, m.point->spec.theta, r.fv, r.fvError, r.fke, r.fke / r.fv, r.prominence, r.coherence,
                     r.fv / r.chain, m.detection.detected ? "**detected**" : "not detected (" + m.detection.why() + ")");
}

// The paper's statements, one function each: what it says, what the survey measured for it, the rule, the verdict.

Statement reposeStatement(const Plan& plan, const Survey& sv) {
  Statement s;
  s.id = "repose";
  s.paper = "The angle of repose of the default bed (N = 8000) is 19.1 degrees; the oscillations are seen near it (19.5-20 degrees)";
  s.rule = fmt::format("a steady flow lowered to grid angles {:g} degrees apart, each run in windows of {:g} sqrt(d/g) until it stops "
                       "(the last 2 sqrt(d/g) below {:g} sqrt(gd)) or is steady (trend below {:g}% per window over {} windows "
                       "and the bulk's -sigma_xz/sigma_zz within {:g}% of tan theta) or {:g} sqrt(d/g) pass; the bracket is the "
                       "highest angle seen to stop below the lowest seen to flow, or, where a run stops above one that flows, their overlap "
                       "(the transition is not sharp: the band between the lowest angle seen to flow and the highest seen to stop); "
                       "a second seed repeats both ends. Agrees when "
                       "19.1 lies within the bracket widened by its half width (ours)",
                       plan.reposeStep, plan.window, plan.steady.stopSpeed, 100.0 * plan.steady.trendPerWindow,
                       plan.steady.trendWindows, 100.0 * plan.steady.frictionTolerance, plan.steady.cap);
  std::vector<std::string> parts;
  bool anyFound = false, allAgree = true;
  for (std::size_t k = 0; k < plan.kn.size(); ++k) {
    const std::string group = reposeGroup(plan.main, plan.kn[k]);
    std::string trials;
    if (sv.trials.count(group)) {
      for (const Trial& t : sv.trials.at(group)) trials += fmt::format("{}{:.2f} {}", trials.empty() ? "" : ", ", t.theta, toString(t.outcome));
    }
    std::string seeds;
    for (const auto* p : pointsOf(sv, "repose " + group + " seed 2")) {
      seeds += fmt::format("{}{:.2f} {}", seeds.empty() ? "" : ", ", p->spec.theta, p->done() ? toString(p->state) : "running");
    }
    if (sv.brackets.count(group)) {
      const Bracket& b = sv.brackets.at(group);
      anyFound = true;
      allAgree = allAgree && std::abs(b.angle() - 19.1) <= 2.0 * b.halfWidth();
      const std::string ends = b.overlap ? fmt::format("the outcomes overlap: {:.2f} flows and {:.2f} above it stops (not a sharp "
                                                       "transition)", b.flows, b.stops)
                                         : fmt::format("between {:.2f} (stops) and {:.2f} (flows)", b.stops, b.flows);
      parts.push_back(fmt::format("kn = {:g}: {}: {:.2f} +- {:.2f} (trials: {}; second seed: {})", plan.kn[k], ends, b.angle(),
                                  b.halfWidth(), trials, seeds.empty() ? "not run" : seeds));
      s.values.push_back({fmt::format("repose_overlap_kn_{:g}", plan.kn[k]), b.overlap ? 1.0 : 0.0});
      s.values.push_back({fmt::format("repose_kn_{:g}", plan.kn[k]), b.angle()});
      s.values.push_back({fmt::format("repose_half_width_kn_{:g}", plan.kn[k]), b.halfWidth()});
    } else {
      parts.push_back(fmt::format("kn = {:g}: no bracket yet (trials: {})", plan.kn[k], trials.empty() ? "none" : trials));
    }
  }
  for (const auto& p : parts) s.measured += (s.measured.empty() ? "" : "; ") + p;
  s.verdict = anyFound ? (allAgree ? Verdict::Agrees : Verdict::Disagrees) : Verdict::NotRun;
  return s;
}

using FlowsAt = std::map<double, std::vector<Measured>>;  // per offset above repose, over the plan's kn

FlowsAt flowsOf(const Plan& plan, const Survey& sv) {
FlowsAt flowsAt;
for (double offset : plan.offsets) {
  for (double kn : plan.kn) {
    const auto pts = pointsOf(sv, flowGroup(kn, offset));
    flowsAt[offset].push_back(measuredOf(plan, pts.empty() ? nullptr : pts.front()));
  }
}
  return flowsAt;
}

Statement oscillationStatement(const Plan& plan, const Survey& sv, FlowsAt& flowsAt) {
  Statement s;
  s.id = "oscillation";
  s.paper = fmt::format("Near the angle of repose (theta = 19.5-20 deg, repose 19.1) at kn d/mg = 2e6 and N = 8000 the bed "
                        "oscillates: the kinetic energy shows regular oscillations of frequency about sqrt(g/d)");
  s.rule = describe(plan.detection) + "; agrees when a mode is detected at every distance above repose";
  bool all = true, missed = false, run = false;
  for (double offset : plan.offsets) {
    const Measured& m = flowsAt[offset].back();
    s.measured += (s.measured.empty() ? "" : "; ") + fmt::format("repose {:+g}: {}", offset, pointSummary(m));
    if (m.recorded) {
      run = true;
      missed = missed || !m.detection.detected;
      all = all && m.detection.detected;
      s.values.push_back({fmt::format("f_v_repose{:+g}", offset), m.mode()->fv});
      s.values.push_back({fmt::format("f_v_error_repose{:+g}", offset), m.mode()->fvError});
      s.values.push_back({fmt::format("f_ke_repose{:+g}", offset), m.mode()->fke});
      s.values.push_back({fmt::format("prominence_repose{:+g}", offset), m.mode()->prominence});
      s.values.push_back({fmt::format("coherence_repose{:+g}", offset), m.mode()->coherence});
      s.values.push_back({fmt::format("detected_repose{:+g}", offset), m.detection.detected ? 1.0 : 0.0});
      // A flow recorded while not steady (undecided at the cap, drifted) is no steady flow: the answer says so.
      s.values.push_back({fmt::format("steady_repose{:+g}", offset),
                          m.point && m.point->state == FlowState::Steady ? 1.0 : 0.0});
    } else {
      all = false;
      // A flow that stopped at its distance has no flowing mode there: missed, once it is done.
      missed = missed || !m.pending();
      run = run || !m.pending();
    }
    if (m.point) s.points.push_back(m.point->spec.name);
  }
  // A distance without its record leaves the statement not run, unless a recorded one already missed its mode.
  s.verdict = missed ? Verdict::NotDetected : run && all ? Verdict::Agrees : Verdict::NotRun;
  // The second ensemble members and the flows at the paper's own angles: shown beside the rule's flows, not in it
  // (the rule is one flow per distance above our repose).
  const auto beside = [&](const std::string& group, const std::string& label, const std::string& key) {
    for (const PointStatus* p : pointsOf(sv, group)) {
      const Measured m = measuredOf(plan, p);
      s.measured += fmt::format("; {} (beside the rule): {}", label, pointSummary(m));
      if (m.recorded) {
        s.values.push_back({"f_v_" + key, m.mode()->fv});
        s.values.push_back({"f_v_error_" + key, m.mode()->fvError});
        s.values.push_back({"detected_" + key, m.detection.detected ? 1.0 : 0.0});
      }
      s.points.push_back(p->spec.name);
    }
  };
  for (double offset : plan.secondSeedOffsets) {
    beside(secondSeedGroup(plan.kn.back(), offset), fmt::format("repose {:+g}, second seed", offset),
           fmt::format("repose{:+g}_seed2", offset));
  }
  for (double theta : plan.paperAngles) {
    beside(paperAngleGroup(plan.kn.back(), theta), fmt::format("the paper's angle {:g}", theta),
           fmt::format("theta{:g}", theta));
  }
  return s;
}

// The frequency's (or, with `amplitude`, the amplitude's) exponent in kn over the detected flows.
Statement scalingStatement(const Plan& plan, FlowsAt& flowsAt, bool amplitude) {
  Statement s;
  s.id = amplitude ? "amplitude_kn" : "f_kn";
  s.paper = amplitude ? "The oscillations' amplitude scales as 1/kn (theta = 20)" : "The oscillations' frequency scales as sqrt(kn) (theta = 20)";
  s.rule = describe(plan.exponent) + (amplitude ? "; the amplitude is the band r.m.s. of vz_bed within +-20% of f_v" : "; f_v weighted by its error");
  std::vector<Verdict> verdicts;
  for (double offset : plan.offsets) {
    std::vector<double> x, y, e;
    for (std::size_t k = 0; k < plan.kn.size(); ++k) {
      const Measured& m = flowsAt[offset][k];
      if (!m.recorded || !m.detection.detected) continue;
      x.push_back(plan.kn[k]);
      y.push_back(amplitude ? m.mode()->bandRms : m.mode()->fv);
      if (!amplitude) e.push_back(m.mode()->fvError);
    }
    const analysis::PowerLaw fit = fitDetected(x, y, e);
    // Too few detected points while some are still to be recorded: not run yet, not "not detected".
    const bool pending = anyPending(flowsAt[offset]);
    const Verdict fitted = exponentVerdict(fit, amplitude ? -1.0 : 0.5, plan.exponent);
    const Verdict v = fitted == Verdict::NotDetected && pending ? Verdict::NotRun : fitted;
    verdicts.push_back(v);
    s.measured += (s.measured.empty() ? "" : "; ") + fmt::format("repose {:+g}: exponent {} ({})", offset, exponentText(fit), toString(v));
    s.values.push_back({fmt::format("exponent_repose{:+g}", offset), fit.exponent});
    s.values.push_back({fmt::format("exponent_error_repose{:+g}", offset), fit.exponentError});
    s.values.push_back({fmt::format("detected_points_repose{:+g}", offset), static_cast<double>(fit.points)});
  }
  // One verdict over the distances: disagrees if any fitted one does, agrees only if all agree.
  Verdict v = Verdict::Agrees;
  if (std::all_of(verdicts.begin(), verdicts.end(), [](Verdict x) { return x == Verdict::NotRun; })) v = Verdict::NotRun;
  else if (std::any_of(verdicts.begin(), verdicts.end(), [](Verdict x) { return x == Verdict::Disagrees; })) v = Verdict::Disagrees;
  else if (!std::all_of(verdicts.begin(), verdicts.end(), [](Verdict x) { return x == Verdict::Agrees; })) v = Verdict::NotDetected;
  s.verdict = v;
  return s;
}

Statement chainStatement(const Plan& plan, FlowsAt& flowsAt) {
  Statement s;
  s.id = "f_over_chain";
  s.paper = "At kn d/mg = 2e6 and nL = 40 the chain model gives f = 9 sqrt(g/d), twice the measured frequency (about 4.5)";
  s.rule = "f_v and f_KE of detected flows at the stiffest kn over their chain model sqrt(kn)/(4 nL); agrees when f_v/chain lies in "
           "[0.4, 0.6] (ours: the paper's 'twice' read as 0.5 +- 0.1)";
  bool run = false, detected = true, inside = true, pending = false;
  for (double offset : plan.offsets) {
    const Measured& m = flowsAt[offset].back();
    if (!m.recorded) {
      // Still to come: pending; done without a record (it stopped): no mode to compare there.
      if (m.pending()) {
        pending = true;
      } else {
        run = true;
        detected = false;
      }
      s.measured += (s.measured.empty() ? "" : "; ") + fmt::format("repose {:+g}: {}", offset, pointSummary(m));
      continue;
    }
    run = true;
    detected = detected && m.detection.detected;
    const double ratio = m.mode()->fv / m.mode()->chain;
    inside = inside && ratio >= 0.4 && ratio <= 0.6;
    s.measured += (s.measured.empty() ? "" : "; ") +
                  fmt::format("repose {:+g}: f_v/chain = {:.3f}, f_KE/chain = {:.3f} (chain {:.3f}, nL {:.1f}){}", offset, ratio,
                              m.mode()->fke / m.mode()->chain, m.mode()->chain, m.mode()->layers,
                              m.detection.detected ? "" : " [not detected]");
    s.values.push_back({fmt::format("f_v_over_chain_repose{:+g}", offset), ratio});
    s.values.push_back({fmt::format("f_v_over_chain_error_repose{:+g}", offset), m.mode()->fvError / m.mode()->chain});
    s.values.push_back({fmt::format("f_ke_over_chain_repose{:+g}", offset), m.mode()->fke / m.mode()->chain});
    s.values.push_back({fmt::format("detected_repose{:+g}", offset), m.detection.detected ? 1.0 : 0.0});
  }
  // A recorded flow whose mode was missed decides; else a distance still to record leaves it not run.
  s.verdict = !run      ? Verdict::NotRun
              : !detected ? Verdict::NotDetected
              : pending   ? Verdict::NotRun
              : inside    ? Verdict::Agrees
                          : Verdict::Disagrees;
  return s;
}

Statement depthStatement(const Plan& plan, const Survey& sv, FlowsAt& flowsAt) {
  Statement s;
  s.id = "f_depth";
  s.paper = "The frequency falls as 1/nL (kn d/mg = 2e6, theta = 20, 8000 < N < 32000)";
  s.rule = describe(plan.exponent) + fmt::format("; the beds at the main bed's repose + {:g} (one angle for all depths, as the paper "
                                                 "keeps one theta); f_v weighted by its error", plan.offsets.front());
  std::vector<Measured> depth = {flowsAt[plan.offsets.front()].back()};
  for (const Bed& bed : plan.depthBeds) {
    const auto pts = pointsOf(sv, fmt::format("depth kn={:g} {}", plan.depthKn, bed.name));
    depth.push_back(measuredOf(plan, pts.empty() ? nullptr : pts.front()));
  }
  std::vector<double> x, y, e;
  bool run = false;
  for (const Measured& m : depth) {
    s.measured += (s.measured.empty() ? "" : "; ") + pointSummary(m);
    run = run || !m.pending();
    if (m.recorded && m.detection.detected) {
      x.push_back(m.mode()->layers);
      y.push_back(m.mode()->fv);
      e.push_back(m.mode()->fvError);
    }
  }
  const analysis::PowerLaw fit = fitDetected(x, y, e);
  s.measured += fmt::format("; exponent {}", exponentText(fit));
  s.values = {{"exponent", fit.exponent}, {"exponent_error", fit.exponentError}, {"detected_points", static_cast<double>(fit.points)}};
  const bool pending = anyPending(depth);
  const Verdict fitted = exponentVerdict(fit, -1.0, plan.exponent);
  s.verdict = !run || (fitted == Verdict::NotDetected && pending) ? Verdict::NotRun : fitted;
  return s;
}

Statement restStatement(const Plan& plan, const Survey& sv, FlowsAt& flowsAt) {
  Statement s;
  s.id = "rest";
  s.paper = "With a final angle of 0 the bed comes to rest, its longest-lived motions persistent oscillations at frequencies "
            "closer to the chain model's";
  s.rule = "the rest record analysed from 2 sqrt(d/g) after the bed stopped; detected modes only; agrees when every detected rest "
           "frequency is nearer the chain model (ratio nearer 1) than the detected flow at the same kn and the first distance, "
           "compared at least once; not run while a bed at rest or one of those flows is still to be recorded";
  bool pending = false, detected = true, closer = true;
  int compared = 0;
  for (std::size_t k = 0; k < plan.kn.size(); ++k) {
    const auto pts = pointsOf(sv, fmt::format("rest kn={:g}", plan.kn[k]));
    const Measured m = measuredOf(plan, pts.empty() ? nullptr : pts.front());
    s.measured += (s.measured.empty() ? "" : "; ") + pointSummary(m);
    const Measured& flowing = flowsAt[plan.offsets.front()][k];
    pending = pending || flowing.pending();
    if (!m.recorded) {
      if (m.pending()) pending = true;
      else detected = false;  // done without a record: no mode
      continue;
    }
    detected = detected && m.detection.detected;
    const double ratio = m.mode()->fv / m.mode()->chain;
    s.values.push_back({fmt::format("f_v_over_chain_kn_{:g}", plan.kn[k]), ratio});
    s.values.push_back({fmt::format("f_ke_over_f_v_kn_{:g}", plan.kn[k]), m.mode()->fke / m.mode()->fv});
    s.values.push_back({fmt::format("mode_shape_deviation_kn_{:g}", plan.kn[k]), m.mode()->shapeDeviation});
    s.values.push_back({fmt::format("f_v_kn_{:g}", plan.kn[k]), m.mode()->fv});
    s.values.push_back({fmt::format("f_v_error_kn_{:g}", plan.kn[k]), m.mode()->fvError});
    s.values.push_back({fmt::format("detected_kn_{:g}", plan.kn[k]), m.detection.detected ? 1.0 : 0.0});
    if (m.detection.detected && flowing.recorded && flowing.detection.detected) {
      closer = closer && std::abs(ratio - 1.0) < std::abs(flowing.mode()->fv / flowing.mode()->chain - 1.0);
      ++compared;
    }
  }
  s.values.push_back({"compared_with_a_detected_flow", static_cast<double>(compared)});
  // Pending points leave it not run; a bed at rest without a detected mode, or no detected flow to compare
  // with, not detected: a comparison never made neither agrees nor disagrees.
  s.verdict = pending                       ? Verdict::NotRun
              : !detected || compared == 0 ? Verdict::NotDetected
              : closer                     ? Verdict::Agrees
                                           : Verdict::Disagrees;
  return s;
}

Statement sigmaStatement(const Plan& plan, const Survey& sv) {
  Statement s;
  s.id = "sigma";
  s.paper = "With a uniform size distribution of width 2 d sigma the oscillations disappear for sigma = 0.2 (present for 0.05, 0.1)";
  s.rule = fmt::format("each bed at its own repose + {:g} at kn = {:g}; agrees when the sigma = 0.05 bed's mode is detected and "
                       "the sigma = 0.2 bed's is not (a missing control, the 0.05 mode undetected, leaves it not detected)",
                       plan.sigmaOffset, plan.sigmaKn);
  std::vector<Measured> beds;
  for (const Bed& bed : plan.sigmaBeds) {
    const auto pts = pointsOf(sv, fmt::format("sigma={:g} kn={:g} repose{:+g}", bed.sigma, plan.sigmaKn, plan.sigmaOffset));
    beds.push_back(measuredOf(plan, pts.empty() ? nullptr : pts.front()));
    const std::string group = reposeGroup(bed, plan.sigmaKn);
    const std::string bracket = sv.brackets.count(group) ? fmt::format("repose {:.2f} +- {:.2f}", sv.brackets.at(group).angle(),
                                                                       sv.brackets.at(group).halfWidth())
                                                         : std::string("no repose bracket yet");
    s.measured += (s.measured.empty() ? "" : "; ") + fmt::format("sigma = {:g} ({}): {}", bed.sigma, bracket, pointSummary(beds.back()));
  }
  // Both done; a bed that stopped (no record) leaves no comparison: not detected. The narrow bed done without a
  // detected mode decides at once: it has no mode for the wide one to lose, whatever the wide one shows.
  const bool run = beds.size() == 2 && !beds[0].pending() && !beds[1].pending();
  const bool narrowMissed = !beds.empty() && !beds[0].pending() && (!beds[0].recorded || !beds[0].detection.detected);
  s.verdict = narrowMissed ? Verdict::NotDetected
              : !run ? Verdict::NotRun
              : !beds[0].recorded || !beds[1].recorded || !beds[0].detection.detected ? Verdict::NotDetected
              : !beds[1].detection.detected ? Verdict::Agrees
                                            : Verdict::Disagrees;
  return s;
}

// The extrapolation to dunes, from detected flows only.
Statement dunesStatement(FlowsAt& flowsAt, double diameter) {
  Statement s;
  s.id = "dunes";
  s.paper = "Carried to H/d = 500 at d = 200 um with the Hertz stiffness (kn d/mg = 5.3e7), the mode lies far above the ~90 Hz of "
            "singing dunes: the effective contact stiffness would have to be about 20 times smaller than Hertz's";
  s.rule = "C = f_v nL / sqrt(kn) over the detected flows (each point once), mean and standard error; f = C sqrt(kn_Hertz) / 500 "
           "sqrt(g/d) in Hz, its error from C's; agrees when f exceeds 90 Hz by more than 2 errors and the softening (f/90)^2 "
           "lies within a factor 2 of 20 (ours)";
  std::vector<double> c;
  for (const auto& [offset, list] : flowsAt) {
    for (const Measured& m : list) {
      if (m.recorded && m.detection.detected) c.push_back(m.mode()->fv * m.mode()->layers / std::sqrt(m.point->spec.kn));
    }
  }
  const analysis::Material glass;
  const double unitHz = std::sqrt(glass.gravity / diameter);
  const double knHertz = analysis::hertzStiffness(analysis::hertzK(glass), 500.0, diameter);
  if (c.size() >= 2) {
    double mean = 0.0, var = 0.0;
    for (double v : c) mean += v / static_cast<double>(c.size());
    for (double v : c) var += (v - mean) * (v - mean) / static_cast<double>(c.size() - 1);
    const double err = std::sqrt(var / static_cast<double>(c.size()));
    const double f = mean * std::sqrt(knHertz) / 500.0 * unitHz, fErr = err * std::sqrt(knHertz) / 500.0 * unitHz;
    const double softer = std::pow(f / 90.0, 2.0);
    s.measured = fmt::format("C = {:.4f} +- {:.4f} from {} detected flows (chain model 0.25); kn_Hertz d/mg = {:.3g} at d = {:g} m: "
                             "f = {:.0f} +- {:.0f} Hz; softer by {:.0f} to reach 90 Hz",
                             mean, err, c.size(), knHertz, diameter, f, fErr, softer);
    s.values = {{"C", mean}, {"C_error", err}, {"f_hz", f}, {"f_hz_error", fErr}, {"softening_for_90hz", softer}};
    s.verdict = f - 2.0 * fErr > 90.0 && softer > 10.0 && softer < 40.0 ? Verdict::Agrees : Verdict::Disagrees;
  } else {
    s.measured = fmt::format("{} detected flows: C cannot be measured from fewer than 2", c.size());
    // Not detected only once every flow in the plan is recorded; while some are still to come, not run.
    const bool pending = std::any_of(flowsAt.begin(), flowsAt.end(), [](const auto& kv) { return anyPending(kv.second); });
    s.verdict = pending ? Verdict::NotRun : Verdict::NotDetected;
  }
  return s;
}

// Beyond the paper: Hertz beds over depth, carried to glass; the soft layer.
std::vector<Statement> beyondStatements(const Plan& plan, const Survey& sv, double diameter) {
  std::vector<Statement> out;
  bool hertzRecorded = false, softRecorded = false;  // a verdict needs a recorded bed; "not finished" is not run
  const analysis::Material glass;
  const double unitHz = std::sqrt(glass.gravity / diameter);
  std::vector<double> nl, f, fe, chain, ratio;
  std::string list;
  const PointStatus* deepest = nullptr;
  for (const auto* p : pointsOf(sv, "beyond hertz")) {
    const Measured m = measuredOf(plan, p);
    hertzRecorded = hertzRecorded || m.recorded;
    list += (list.empty() ? "" : "; ") + pointSummary(m);
    if (!m.recorded || !m.detection.detected) continue;
    nl.push_back(m.mode()->layers);
    f.push_back(m.mode()->fv);
    fe.push_back(m.mode()->fvError);
    chain.push_back(m.mode()->chain);
    ratio.push_back(m.mode()->fv / m.mode()->chain);
    if (!deepest || m.mode()->layers > deepest->record->layers) deepest = p;
  }
  const analysis::PowerLaw fit = fitDetected(nl, f, fe), chainFit = fitDetected(nl, chain, {});
  Statement s;
  s.id = "hertz_depth";
  s.paper = "(beyond the paper) With Hertz contacts (stiffness ~ load^(1/3)) the paper's argument gives f ~ nL^(-5/6), not 1/nL";
  s.rule = describe(plan.exponent) + "; here against the Hertz chain model's own exponent over the same depths, and 1/nL must "
           "lie more than 3 standard errors away";
  s.measured = fmt::format("{}; exponent {}; the Hertz chain model over the same depths {}", list.empty() ? "no beds" : list,
                           exponentText(fit), std::isfinite(chainFit.exponent) ? fmt::format("{:.3f}", chainFit.exponent) : "-");
  s.values = {{"exponent", fit.exponent}, {"exponent_error", fit.exponentError}, {"chain_exponent", chainFit.exponent}};
  const Verdict v = exponentVerdict(fit, std::isfinite(chainFit.exponent) ? chainFit.exponent : -5.0 / 6.0, plan.exponent);
  s.verdict = !hertzRecorded ? Verdict::NotRun
              : v == Verdict::Agrees && std::abs(fit.exponent + 1.0) <= 3.0 * fit.exponentError ? Verdict::Disagrees
                                                                                               : v;
  out.push_back(s);

  Statement g;
  g.id = "hertz_glass";
  g.paper = "(beyond the paper) Real glass (Hertz, E = 50 GPa) at d = 200 um and H/d = 500 rings far above the ~90 Hz of dunes";
  g.rule = "the detected Hertz beds' f/chain (mean and standard error) times the Hertz chain model of glass at nL = 500, in Hz; "
           "agrees when it exceeds 90 Hz by more than 2 errors";
  if (ratio.size() >= 2 && deepest) {
    double mean = 0.0, var = 0.0;
    for (double r : ratio) mean += r / static_cast<double>(ratio.size());
    for (double r : ratio) var += (r - mean) * (r - mean) / static_cast<double>(ratio.size() - 1);
    const double err = std::sqrt(var / static_cast<double>(ratio.size()));
    const scene::Scene hertz = scene::loadScene(scene::resolveScenePath("hertz-depth"));
    const double glassKn = core::hertzStiffnessOf(core::materialPreset("glass"), diameter, glass.gravity);
    const double chain500 = core::chainModeFrequency(hertz.contactAt(glassKn), 500.0);
    const double hz = mean * chain500 * unitHz, hzErr = err * chain500 * unitHz;
    g.measured = fmt::format("f/chain = {:.3f} +- {:.3f} over {} detected Hertz beds; glass kn d/mg = {:.3g}: {:.0f} +- {:.0f} Hz; "
                             "to reach 90 Hz the Hertz stiffness must be {:.0f} times lower (f ~ kn^(1/3))",
                             mean, err, ratio.size(), glassKn, hz, hzErr, std::pow(hz / 90.0, 3.0));
    g.values = {{"f_over_chain", mean}, {"f_over_chain_error", err}, {"f_hz", hz}, {"f_hz_error", hzErr},
                {"softening_for_90hz", std::pow(hz / 90.0, 3.0)}};
    g.verdict = hz - 2.0 * hzErr > 90.0 ? Verdict::Agrees : Verdict::Disagrees;
  } else {
    g.measured = fmt::format("{} detected Hertz beds: fewer than 2", ratio.size());
    g.verdict = !hertzRecorded ? Verdict::NotRun : Verdict::NotDetected;
  }
  out.push_back(g);

  Statement t;
  t.id = "soft_layer";
  t.paper = "(beyond the paper) A soft surface layer on a Hertz core lowers the mode towards the layer's linear chain as it thickens";
  t.rule = "f_v of the detected beds at rest against the layer's thickness; agrees when it falls as the layer thickens";
  std::vector<std::pair<double, double>> soft;
  std::string softList;
  for (const auto* p : pointsOf(sv, "beyond soft")) {
    const Measured m = measuredOf(plan, p);
    softRecorded = softRecorded || m.recorded;
    softList += (softList.empty() ? "" : "; ") + pointSummary(m);
    if (m.recorded && m.detection.detected) {
      const scene::Scene sc = scene::loadScene(scene::resolveScenePath(p->spec.bed.scene));
      scene::Scene with = sc;
      for (const auto& a : p->spec.bed.sets) scene::applyOverride(with, a);
      soft.push_back({with.softOverlap, m.mode()->fv});
    }
  }
  std::sort(soft.begin(), soft.end());
  t.measured = softList.empty() ? "no beds" : softList;
  t.verdict = !softRecorded ? Verdict::NotRun
              : soft.size() < 2 ? Verdict::NotDetected
              : soft.front().second > soft.back().second ? Verdict::Agrees
                                                         : Verdict::Disagrees;
  out.push_back(t);
  return out;
}

// The paper's arithmetic, checked (formulas).
std::vector<Statement> arithmeticStatements(double diameter) {
  std::vector<Statement> out;
  const analysis::Material glass;
  const double k = analysis::hertzK(glass), kn = analysis::hertzStiffness(k, 500.0, diameter);
  Statement a;
  a.id = "unit_hz";
  a.paper = "sqrt(g/d) = 220 Hz for d = 200 um";
  a.measured = fmt::format("{:.1f} Hz (g = {:g} m/s^2, d = {:g} m)", std::sqrt(glass.gravity / diameter), glass.gravity, diameter);
  a.rule = "a formula: checked, not measured";
  out.push_back(a);
  Statement b;
  b.id = "hertz";
  b.paper = "K = 2.3e4 m^(2/3) for glass; kn d/mg = 5.3e7 for nL = 500 and d = 200 um; overlap about 3 nm";
  b.measured = fmt::format("K = {:.4g} m^(2/3); kn d/mg = {:.3g}; overlap {:.2f} nm (sphere-on-flat prefactor, as the paper)", k, kn,
                           analysis::hertzOverlap(k, 500.0, diameter) * 1e9);
  b.rule = "a formula: checked, not measured";
  out.push_back(b);
  return out;
}

// What each statement is about, in plain words (the closing section's lists).
std::string briefOf(const std::string& id) {
  static const std::map<std::string, std::string> briefs = {
      {"repose", "the angle of repose of the 8000-grain bed is 19.1 degrees"},
      {"oscillation", "a steady flow near its angle of repose at the paper's stiffness rings in a mode of about sqrt(g/d)"},
      {"f_kn", "the flowing mode's frequency grows as sqrt(kn)"},
      {"amplitude_kn", "its amplitude falls as 1/kn"},
      {"f_over_chain", "it rings at about half the chain model's frequency"},
      {"f_depth", "its frequency falls as 1/nL with depth"},
      {"rest", "a bed at rest rings nearer the chain model than the flow"},
      {"sigma", "polydispersity (sigma = 0.2) kills the oscillation"},
      {"dunes", "carried to a dune with Hertz contacts the mode lies far above 90 Hz, 20 times too stiff"},
      {"hertz_depth", "with Hertz contacts f falls as the Hertz chain model, not as 1/nL"},
      {"hertz_glass", "real glass at H/d = 500 rings far above 90 Hz"},
      {"soft_layer", "a soft surface layer lowers the mode as it thickens"}};
  return briefs.count(id) ? briefs.at(id) : id;
}

// Why a quick run leaves a statement unsettled (from the plan the states were shipped from).
std::string quickCannotSettle(const Plan& plan, const std::string& id) {
  std::string kn, depth;
  for (double k : plan.kn) kn += fmt::format("{}{:g}", kn.empty() ? "" : ", ", k);
  for (const Bed& b : plan.depthBeds) depth += fmt::format("{}{}", depth.empty() ? "" : " and ", b.grains);
  if (id == "repose") {
    return "the angle is measured by lowering steady flows until they stop or are steady; the quick run takes it from the full "
           "study (the shipped states' provenance below)";
  }
  if (id == "f_kn" || id == "amplitude_kn") {
    return fmt::format("a scaling law needs detected flows at each of kn = {}; the quick run records the stiffest only", kn);
  }
  if (id == "f_depth") return fmt::format("needs steady flows of the {}-grain beds at kn = {:g}", depth, plan.depthKn);
  if (id == "rest") return fmt::format("needs the bed brought to rest at each of kn = {} and recorded as it rings", kn);
  if (id == "sigma") return "needs each polydisperse bed's own repose search and steady flow";
  return "its points are not among the shipped steady states";
}

std::string statementTable(const std::vector<Statement>& statements) {
  std::string table;
  for (const auto& s : statements) table += fmt::format("| {} | {} | {} | {} |\n", s.paper, s.measured, s.rule, toString(s.verdict));
  return table;
}

std::string stateOf(const PointStatus& p) {
  if (!p.done()) return "running";
  if (p.spec.kind == PointKind::Rest || p.spec.kind == PointKind::Prepare || p.spec.steadyStart) return "done";
  return toString(p.state);
}

std::string runsTable(const Plan& plan, const Survey& sv) {
  std::string runs;
  for (const auto& p : sv.points) {
    const Window* last = p.windows.empty() ? nullptr : &p.windows.back();
    const Measured m = measuredOf(plan, &p);
    runs += fmt::format("| {} | {} | {:g} | {:.2f} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0f} |\n", p.spec.name, p.spec.bed.grains,
                        p.spec.kn, p.spec.theta, stateOf(p), p.windows.size() * plan.window, last ? num(last->meanVx) : "-",
                        num(trendPerWindow(p.windows, plan.steady.trendWindows) * 100.0, "{:+.2f}%"),
                        num(frictionExcess(p.windows, plan.steady.trendWindows) * 100.0, "{:+.2f}%"),
                        p.recordWindow ? num(halvesChange(*p.recordWindow) * 100.0, "{:+.1f}%") + (p.records > 1 ? fmt::format(" (record {})", p.records) : "")
                                      : "-",
                        m.recorded ? num(m.mode()->fv, "{:.3f}") : "-", m.recorded ? num(m.mode()->fke / m.mode()->fv, "{:.2f}") : "-",
                        m.recorded ? (m.detection.detected ? "yes" : "no: " + m.detection.why()) : "-", p.wallSeconds);
  }
  return runs;
}

// The quick plan's shipped steady states: where each came from, the evidence it was steady, and the quick record
// against the full study's own.
std::string shippedTable(const Plan& plan, const Survey& sv) {
  std::string rows;
  for (const ShippedState& s : plan.shipped) {
    const PointStatus* p = sv.find(s.spec.name);
    const double quick = p && p->record ? p->record->fv : kNaN;
    rows += fmt::format("| {} | {:g} | {:.2f} | {} +- {} | {} | {:g} | {} | {} | {} ({} sqrt(d/g)) | {} ({:g} sqrt(d/g)) |\n", s.spec.name,
                        s.spec.kn, s.spec.theta, num(s.reposeAngle, "{:.2f}"), num(s.reposeHalfWidth, "{:.2f}"),
                        num(s.offset, "{:+.2f}"), s.equilibrated, num(s.trend * 100.0, "{:+.2f}%"), num(s.friction * 100.0, "{:+.2f}%"),
                        num(s.fullRecordFv, "{:.3f}"), num(s.fullRecordLength, "{:g}"), num(quick, "{:.3f}"), s.spec.record);
  }
  return rows;
}

// The oscillation statement's flows beside its rule (a second ensemble member, the paper's own angle), said
// after the closing answer and counted in none of it.
std::string besideTheRule(const Statement& osc) {
  const auto value = [&](const std::string& key) {
    for (const auto& [k, v] : osc.values) {
      if (k == key) return v;
    }
    return kNaN;
  };
  std::string out;
  for (const auto& [k, v] : osc.values) {
    const std::size_t seedMark = k.find("_seed2");
    if (k.rfind("detected_repose", 0) != 0 || seedMark == std::string::npos) continue;
    const std::string offset = k.substr(15, seedMark - 15);
    out += fmt::format(" Beside the rule, a second ensemble member at repose {} deg {} (its record's peak f_v = {:.3f} +- "
                       "{:.3f}).", offset,
                       v > 0.5 ? "rings with a detected mode" : "did not become a steady flow, so its peak is no steady flow's mode",
                       value("f_v_repose" + offset + "_seed2"), value("f_v_error_repose" + offset + "_seed2"));
  }
  const double atPaperAngle = value("detected_theta20");
  if (!std::isnan(atPaperAngle)) {
    out += atPaperAngle > 0.5 ? " At the paper's own 20 degrees the stiffest flow rings with a detected mode."
                              : " At the paper's own 20 degrees the stiffest flow shows no detected mode.";
  }
  return out;
}

}  // namespace

std::string closingAnswer(const Report& rep) {
  std::vector<const Statement*> all;
  for (const auto& s : rep.statements) all.push_back(&s);
  for (const auto& s : rep.beyond) all.push_back(&s);
  const auto find = [&](const std::string& id) -> const Statement* {
    for (const Statement* s : all) {
      if (s->id == id) return s;
    }
    return nullptr;
  };
  const auto value = [](const Statement* s, const std::string& key) {
    if (s) {
      for (const auto& [k, v] : s->values) {
        if (k == key) return v;
      }
    }
    return kNaN;
  };
  const Statement* osc = find("oscillation");
  const Statement* dunes = find("dunes");
  const Statement* rest = find("rest");
  const Statement* glass = find("hertz_glass");
  std::string answer;
  if (!osc || osc->verdict == Verdict::NotRun) {
    std::string seen;
    for (const auto& [k, v] : osc ? osc->values : std::vector<std::pair<std::string, double>>{}) {
      if (k.rfind("detected_repose", 0) == 0 && v > 0.5) seen += fmt::format("{}repose {} deg", seen.empty() ? "" : ", ", k.substr(15));
    }
    answer = "The decisive measurement, whether a steady flow at the paper's stiffness and distances above its own angle of repose "
             "rings in its lowest vertical mode, is not complete: ";
    answer += seen.empty() ? "its points are still running; the question stays open."
                           : fmt::format("so far the flow rings with a detected mode at {} (`oscillation` above) and the other "
                                         "distances are still running; the question stays open until they are done.",
                                         seen);
  } else if (osc->verdict == Verdict::NotDetected) {
    std::string seen, unseen, unsteady;
    for (const auto& [k, v] : osc->values) {
      if (k.rfind("detected_repose", 0) != 0) continue;
      if (k.find("_seed2") != std::string::npos) continue;  // beside the rule (besideTheRule)
      const std::string offset = k.substr(15);
      const bool steady = value(osc, "steady_repose" + offset) > 0.5;
      std::string& list = v > 0.5 ? seen : steady ? unseen : unsteady;
      list += fmt::format("{}repose {} deg", list.empty() ? "" : ", ", offset);
    }
    const std::string atRest = !rest || rest->verdict == Verdict::NotRun ? ""
                               : rest->verdict == Verdict::NotDetected
                                   ? " Not every bed brought to rest rang with a detected mode either (`rest`)."
                                   : " Beds brought to rest do ring in their lowest vertical mode (`rest`): the mode exists; the flow does not sustain it.";
    const std::string missed = unseen + (unseen.empty() || unsteady.empty() ? "" : ", ") + unsteady;
    if (!seen.empty() && unseen.empty() && !unsteady.empty()) {
      answer = fmt::format("A steady flow at the paper's stiffness rings with a detected mode at {}; at {} the flow did not become "
                           "steady (undecided at the cap, or each of its records drifted), so its record holds no steady "
                           "flow's mode (`oscillation` above says which and shows its peak): the ringing is seen in the slow steady flow just above repose, not in the "
                           "faster flow above it, which the paper's claim (19.5-20 degrees, repose 19.1) includes.",
                           seen, unsteady);
    } else if (seen.empty()) {
      answer = fmt::format("Steady flows at the paper's stiffness near their own angle of repose ({}) show no detected mode (`oscillation` "
                           "above): by the rule stated there, these flowing beds do not ring by themselves, so these simulations do "
                           "not support the vibrations of a flowing bed as the source of the booming.{}",
                           missed, atRest);
    } else {
      answer = fmt::format("A steady flow at the paper's stiffness rings with a detected mode at {} but not at {} (`oscillation` "
                           "above): the oscillation is not a robust property of flows near repose, as the paper's claim needs.{}",
                           seen, missed, atRest);
    }
    answer += besideTheRule(*osc);
  } else {
    const double hz = value(dunes, "f_hz"), hzErr = value(dunes, "f_hz_error"), softer = value(dunes, "softening_for_90hz");
    answer = fmt::format("Steady flows at the paper's stiffness near their own angle of repose ring in their lowest vertical mode "
                         "(detected at every distance run). ");
    if (std::isfinite(hz)) {
      answer += fmt::format("Carried to a 500-layer bed with the paper's Hertz stiffness (`dunes` above, at its grain diameter), "
                            "that mode sounds at {:.0f} +- {:.0f} Hz, {:.1f} times the ~90 Hz of singing dunes: contacts {:.0f} "
                            "times softer would be needed. ",
                            hz, hzErr, hz / 90.0, softer);
    } else {
      answer += "Too few detected flows to carry the mode to a dune yet. ";
    }
    const double glassHz = value(glass, "f_hz");
    if (std::isfinite(glassHz)) {
      answer += fmt::format("With the Hertz law simulated (not assumed), real glass at H/d = 500 rings near {:.0f} Hz. ", glassHz);
    }
    answer += "So the vibrations of a flowing bed are a real mode, but at the stiffness of real grains they are far above the "
              "booming frequency: they can be its sound only if the grains' contacts are much softer than Hertz's (a soft surface "
              "layer), as the paper concludes.";
  }
  return answer;
}

namespace {

// The closing section: which claims hold, which do not, which could not be tested and why, and what that means
// for the question. Every word follows from the verdicts and the values of the statements.
std::string whatWeKnow(const Plan& plan, const Report& rep) {
  std::map<Verdict, std::string> lists;
  for (const auto* list : {&rep.statements, &rep.beyond}) {
    for (const Statement& s : *list) lists[s.verdict] += fmt::format("- {} (`{}`): {}\n", briefOf(s.id), s.id, s.measured);
  }
  const auto section = [&](Verdict v, const char* title) {
    return lists.count(v) ? fmt::format("**{}**\n\n{}\n", title, lists.at(v)) : fmt::format("**{}**: none.\n\n", title);
  };
  return fmt::format("## What the paper says, and what we now know{}\n\n{}{}{}{}**The question**: can the vibrations of a flowing "
                     "sand bed be the sound of booming dunes? {}\n",
                     plan.name == "quick" ? " (from a quick run)" : "", section(Verdict::Agrees, "Holds"),
                     section(Verdict::Disagrees, "Does not hold"),
                     section(Verdict::NotDetected, "Not detected (the statement rests on a mode our rule did not detect)"),
                     section(Verdict::NotRun, "Not tested yet"), closingAnswer(rep));
}

// The figures beside the report, each under what it shows (filled dots: detected modes; rings: peaks that are not).
std::string figuresSection(const std::vector<std::string>& figures) {
  static const std::map<std::string, std::string> captions = {
      {"repose.png", "Each repose trial's vx_bed per window at its candidate angle (blue stops, red flows, gray undecided)"},
      {"flows.png", "Each flow's vx_bed per window at its distance above repose (red steady, blue stopped, gray undecided or "
                    "drifted): how near repose the flows settle, stop or run away"},
      {"frequency_kn.png", "f_v against kn, the paper's sqrt(kn) through the detected points"},
      {"amplitude_kn.png", "The band r.m.s. of vz_bed against kn, the paper's 1/kn through the detected points"},
      {"frequency_depth.png", "f_v against the bed's depth nL at the depth series' kn, the paper's 1/nL beside it"},
      {"mode_shape_rest.png", "The beds at rest's measured mode shapes against the quarter wave"}};
  if (figures.empty()) return "";
  std::string out = "## Figures\n\n";
  for (const std::string& f : figures) {
    const auto c = captions.find(f);
    out += fmt::format("{}\n\n![{}]({})\n\n", c != captions.end() ? c->second : f, f, f);
  }
  return out;
}

std::string markdownOf(const Plan& plan, const Survey& sv, const Report& rep) {
  std::string arithmetic;
  for (const auto& s : rep.arithmetic) arithmetic += fmt::format("| {} | {} |\n", s.paper, s.measured);
  const auto [wall, work] = totalsOf(sv);
  const std::size_t done = static_cast<std::size_t>(std::count_if(sv.points.begin(), sv.points.end(), [](const PointStatus& p) { return p.done(); }));
  const bool quick = !plan.shipped.empty();
  std::string made;
  if (quick) {
    std::string unsettled;
    for (const auto& s : rep.statements) {
      if (s.verdict == Verdict::NotRun) unsettled += fmt::format("{}`{}` ({})", unsettled.empty() ? "" : ", ", s.id, briefOf(s.id));
    }
    made = fmt::format("Made by `booming reproduce --quick`: one record of each of the {} steady states the full study shipped "
                       "(assets/reproduce/steady/: flows at the paper's stiffness, equilibrated at their own kn and theta and settled "
                       "at the default accuracy), each {:g} periods of the expected mode long, the shortest record the detection rule "
                       "resolves; {:.3g} grain-steps in {:.1f} hours of one-thread runs. **What a quick run cannot settle**: {}: "
                       "those need the full study (`booming reproduce`, hours on 2 cores; docs/reproduce/report.md).\n\n"
                       "## The shipped steady states\n\n| point | kn | theta | repose (full study) | offset | equilibrated | trend | "
                       "friction | full study's f_v | quick f_v |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n{}\n",
                       plan.shipped.size(), (plan.detection.segments + 1) * plan.detection.periodsPerSegment, work, wall / 3600.0,
                       unsettled.empty() ? "none" : unsettled, shippedTable(plan, sv));
  } else {
    made = fmt::format(
        "Made by `booming reproduce{}`: {} points known, {} done; {:.3g} grain-steps in {:.1f} hours of one-thread runs so far. "
        "Frequencies in cycles per sqrt(d/g), speeds in sqrt(g d), angles in degrees. Each flow is equilibrated at its own kn and "
        "theta in windows of {:g} sqrt(d/g) at the {} accuracy, then {:g} sqrt(d/g) at the default accuracy before its record "
        "(the default accuracy); records last {:g} periods of the expected mode (0.4 x chain model for flows, 0.5 at rest), "
        "between {:g} and {:g} sqrt(d/g). A record whose halves' mean vx_bed differ by more than {:g}% was a transient: the "
        "flow equilibrates on at the default accuracy until steady again and is recorded again, up to {} records; a flow "
        "whose every record drifted is \"drifted\", and its mode is no steady flow's.\n\n",
        plan.name == "smoke" ? " --smoke" : "", sv.points.size(), done, work, wall / 3600.0, plan.window, plan.equilibrationAccuracy,
        plan.settle, plan.recordPeriods, plan.recordMin, plan.recordMax, 100.0 * plan.steady.halvesTolerance,
        plan.steady.recordAttempts);
  }
  return fmt::format(
      "# The paper's flowing-bed claims, measured{}\n\n{}"
      "## The statements\n\n| the paper says | we measured | rule | verdict |\n| --- | --- | --- | --- |\n{}\n"
      "## Beyond the paper: Hertz contacts and a soft surface layer\n\n| statement | we measured | rule | verdict |\n"
      "| --- | --- | --- | --- |\n{}\n"
      "## The paper's arithmetic, checked\n\n| the paper says | computed |\n| --- | --- |\n{}\n"
      "{}\n"
      "{}"
      "## The runs\n\nState: stops / flows (steady) / undecided (neither by the cap) / drifted (steady windows, but every record "
      "drifted) / running. Trend: of the window means over the "
      "last {} windows, per window; friction: the bulk's -sigma_xz/sigma_zz over tan theta - 1, over the same windows; halves: the "
      "last record's second half against its first.\n\n"
      "| point | N | kn | theta | state | equilibrated | vx_bed | trend | friction | halves | f_v | f_KE/f_v | detected | wall s |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n{}",
      plan.name == "smoke" ? " (smoke test: beds of a few hundred grains, not the paper's numbers)"
      : quick             ? " (quick: the shipped steady states' records)"
                          : "",
      made, statementTable(rep.statements), statementTable(rep.beyond), arithmetic, whatWeKnow(plan, rep), figuresSection(rep.figures),
      plan.steady.trendWindows,
      runsTable(plan, sv));
}

std::string jsonOf(const Plan& plan, const Survey& sv, const Report& rep) {
  const auto [wall, work] = totalsOf(sv);
  json j;
  j["plan"] = plan.name;
  j["figures"] = rep.figures;
  if (!plan.source.empty()) j["shipped_from"] = plan.source;
  j["points_known"] = sv.points.size();
  j["points_done"] = std::count_if(sv.points.begin(), sv.points.end(), [](const PointStatus& p) { return p.done(); });
  j["grain_steps"] = work;
  j["wall_seconds_one_thread_runs"] = wall;
  const auto toJson = [](const Statement& s) {
    json v = json::object();
    for (const auto& [k, x] : s.values) v[k] = std::isfinite(x) ? json(x) : json(nullptr);
    return json{{"id", s.id}, {"paper", s.paper}, {"measured", s.measured}, {"rule", s.rule}, {"verdict", toString(s.verdict)},
                {"values", v}, {"points", s.points}};
  };
  for (const auto& s : rep.statements) j["statements"].push_back(toJson(s));
  for (const auto& s : rep.beyond) j["beyond"].push_back(toJson(s));
  for (const auto& s : rep.arithmetic) j["arithmetic"].push_back(toJson(s));
  for (const auto& p : sv.points) {
    const Measured m = measuredOf(plan, &p);
    json r = {{"point", p.spec.name},        {"kind", toString(p.spec.kind)}, {"group", p.spec.group},
              {"grains", p.spec.bed.grains}, {"sigma", p.spec.bed.sigma},     {"kn", p.spec.kn},
              {"theta", p.spec.theta},       {"seed", p.spec.seed},           {"state", stateOf(p)},
              {"equilibrated", p.windows.size() * plan.window}, {"wall_seconds", p.wallSeconds}, {"grain_steps", p.grainSteps}};
    if (p.spec.steadyStart) r["from_shipped_state"] = p.spec.source.filename().string();
    if (m.recorded) {
      r["f_v"] = m.mode()->fv;
      r["f_v_error"] = m.mode()->fvError;
      r["f_ke"] = m.mode()->fke;
      r["prominence"] = m.mode()->prominence;
      r["coherence"] = m.mode()->coherence;
      r["chain"] = m.mode()->chain;
      r["record_length"] = m.mode()->recordLength;
      r["detected"] = m.detection.detected;
      r["detection"] = m.detection.why();
    }
    j["runs"].push_back(r);
  }
  return j.dump(1) + "\n";
}

}  // namespace

Report makeReport(const Plan& plan, const Survey& sv, double diameter, const std::vector<std::string>& figures) {
  Report rep;
  rep.planName = plan.name;
  rep.figures = figures;
  FlowsAt flowsAt = flowsOf(plan, sv);
  rep.statements = {reposeStatement(plan, sv),
                    oscillationStatement(plan, sv, flowsAt),
                    scalingStatement(plan, flowsAt, false),
                    scalingStatement(plan, flowsAt, true),
                    chainStatement(plan, flowsAt),
                    depthStatement(plan, sv, flowsAt),
                    restStatement(plan, sv, flowsAt),
                    sigmaStatement(plan, sv),
                    dunesStatement(flowsAt, diameter)};
  rep.beyond = beyondStatements(plan, sv, diameter);
  rep.arithmetic = arithmeticStatements(diameter);
  if (!plan.shipped.empty()) {
    // A quick run says plainly what it cannot settle, and why.
    for (auto* list : {&rep.statements, &rep.beyond}) {
      for (Statement& s : *list) {
        // The shipped states are flows at the paper's stiffness: they settle whether such flows ring, where, and what that
        // means for dunes; a law over kn, depth or sigma, the repose angle and the beds at rest need the full study.
        const bool settles = s.id == "oscillation" || s.id == "f_over_chain" || s.id == "dunes";
        if (!settles) {
          s.measured = "a quick run cannot settle this: " + quickCannotSettle(plan, s.id);
          s.verdict = Verdict::NotRun;
        } else if (s.verdict == Verdict::NotRun) {
          s.measured += "; a quick run cannot settle this yet: not all its points are among the shipped steady states (the "
                        "full study ships each once it is steady)";
        }
      }
    }
  }
  rep.markdown = markdownOf(plan, sv, rep);
  rep.json = jsonOf(plan, sv, rep);
  return rep;
}

void writeReport(const Report& report, const fs::path& root) {
  io::writeTextAtomically(root / "report.md", report.markdown);
  io::writeTextAtomically(root / "report.json", report.json);
}

}  // namespace booming::study
