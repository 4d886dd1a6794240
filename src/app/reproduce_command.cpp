#include "app/reproduce_command.hpp"

#include <numbers>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/fit.hpp"
#include "analysis/hertz.hpp"
#include "app/analysis_outputs.hpp"
#include "study/point_pool.hpp"
#include "study/segment_runner.hpp"
#include "app/study.hpp"
#include "run/stop_request.hpp"
#include "study/figures.hpp"
#include "study/point_pool.hpp"
#include "study/segment_runner.hpp"
#include "study/report.hpp"
#include "study/study.hpp"
#include "core/protocol.hpp"
#include "core/contact_model.hpp"
#include "io/h5md.hpp"
#include "io/text_file.hpp"
#include "scene/scene.hpp"

#ifdef BOOMING_WITH_RENDER
#include "ui/figure.hpp"
#include "ui/plot.hpp"
#endif

namespace booming::app {

namespace fs = std::filesystem;
using study::PointPool;
using study::pointCost;

namespace {

constexpr double kPi = std::numbers::pi;

// A study's settings: the quick one and the paper's, both from prepared steady flows at kn = 2e4 and theta = 20
// (assets/reproduce: five shipped, N = 24000 and 32000 made by scripts/prepare-reproduce for the full study),
// or the smoke test's tiny beds through the whole protocol.
struct Plan {
  bool quick = true;
  bool smoke = false;
  std::vector<double> kn;          // the stiffness series at theta = 20 (N = 8000)
  std::vector<double> grains;      // the depth series at theta = 20
  double depthKn = 2e4;            // the depth series' kn
  std::vector<double> sigma = {0.05, 0.2};
  int bisection = 5;
  double record = 40.0;            // sqrt(d/g)
  double bisectionRecord = 10.0;   // after the ramp
  double ramp = 10.0;
  // Beyond the paper (issue 9): beds at rest with Hertz contacts (assets/scenes/hertz-depth.toml) over
  // depth, and with a soft surface layer (soft-layer.toml) over its thickness delta_s.
  std::vector<double> hertzGrains = {500, 1000, 2000};
  std::vector<double> softOverlaps = {4e-3, 1.6e-2};
  double softGrains = 1000;
};

Plan planFor(bool quick, bool smoke) {
  Plan p;
  p.quick = quick && !smoke;
  p.smoke = smoke;
  if (smoke) {
    p.kn = {2e4, 8e4, 3.2e5};
    p.grains = {400, 600, 800};
    p.bisection = 2;
    p.record = 4.0;
    p.bisectionRecord = 3.0;
    p.hertzGrains = {300, 600};
    p.softOverlaps = {1.6e-2};
    p.softGrains = 300;
  } else if (quick) {
    p.kn = {2e4, 6.3e4, 2e5};
    p.grains = {8000, 12000, 16000};
  } else {
    p.kn = {2e4, 6.3e4, 2e5, 6.3e5, 2e6};
    p.grains = {8000, 12000, 16000, 24000, 32000};
    p.depthKn = 2e6;
    p.bisection = 8;
    p.record = 200.0;
    p.bisectionRecord = 100.0;
    p.hertzGrains = {500, 1000, 2000, 4000, 8000};
    p.softOverlaps = {0.0, 1e-3, 2e-3, 4e-3, 8e-3, 1.6e-2};
    p.softGrains = 2000;
  }
  return p;
}

// A prepared state (or its steadiness, ext ".json") beside the shipped scenes: assets/reproduce/NAME.
fs::path preparedFile(const std::string& name, const std::string& ext = ".h5") {
  return scene::sceneDirectory().parent_path() / "reproduce" / (name + ext);
}

std::string stateName(double grains, double sigma) {
  if (sigma > 0.0) return sigma < 0.1 ? "sigma005" : "sigma02";
  return fmt::format("n{}", static_cast<long>(grains));
}

// One point: the paper's defaults with `sets`; from the prepared steady state of (grains, sigma) at kn = 2e4,
// ramped to the point's kn and held at its theta for the ramp time where either differs.
scene::Scene pointScene(const Plan& plan, const std::string& name, double grains, double sigma, double kn, double theta,
                        double record, int threads) {
  scene::Scene s;
  std::vector<std::string> sets = {fmt::format("grains.count={}", static_cast<long>(grains)), fmt::format("grains.sigma={}", sigma),
                                   fmt::format("contact.kn={:e}", kn), "pour.kn=2e4", fmt::format("run.theta={}", theta),
                                   fmt::format("run.time={}", record), fmt::format("ramp.time={}", plan.ramp),
                                   "output.checkpoint_interval=50", "integration.energy_audit=off"};
  if (plan.smoke) {
    // Beds of a few hundred grains on 8 d x 8 d, poured and tilted briefly: every stage, few seconds each.
    sets.insert(sets.end(), {"box.lx=8", "box.ly=8", "pour.time=4", "tilt.time=2"});
    if (grains == 8000) sets[0] = "grains.count=400";
  } else {
    const std::string stateFile = stateName(grains, sigma);
    const fs::path state = preparedFile(stateFile);
    if (!fs::exists(state)) {
      throw std::invalid_argument(state.string() + " is missing: booming reproduce starts from prepared steady flows; "
                                  "make it with scripts/prepare-reproduce " + stateFile + " (the full study's N = 24000 and "
                                  "32000 are not shipped: about 1 and 1.5 hours on 2 cores)");
    }
    // The states flow at kn = 2e4 and theta = 20: a point at those values starts its record at once; any other
    // ramps for ramp.time first (kn geometrically, theta at once), so its record starts as long after the change.
    const bool unchanged = kn == 2e4 && theta == 20.0;
    sets.insert(sets.end(), {"start.from=state", "start.file=" + state.string(), unchanged ? "start.stage=run" : "start.stage=ramp"});
  }
  for (const auto& a : sets) scene::applyOverride(s, a);
  if (threads > 0) s.threads = threads;
  s.name = "reproduce/" + name;
  scene::validate(s, "reproduce point " + name);
  return s;
}

// A point of the beyond-the-paper section: a shipped scene (its sweep cleared) with overrides.
scene::Scene shippedPoint(const Plan& plan, const std::string& sceneName, const std::string& name,
                          const std::vector<std::string>& sets, int threads) {
  scene::Scene s = scene::loadScene(scene::resolveScenePath(sceneName));
  s.sweepKey.clear();
  s.sweepValues.clear();
  s.sweepSeeds.clear();
  for (const auto& a : sets) scene::applyOverride(s, a);
  scene::applyOverride(s, "integration.energy_audit=off");
  // The quick study's beds are shipped prepared (scripts/prepare-reproduce): only their records run.
  const fs::path state = preparedFile(name);
  if (plan.quick && fs::exists(state)) {
    for (const std::string& a : std::vector<std::string>{"start.from=state", "start.file=" + state.string(), "start.stage=run"}) {
      scene::applyOverride(s, a);
    }
  }
  if (plan.smoke) {
    for (const char* a : {"pour.time=4", "tilt.time=2", "ramp.time=1", "run.time=4"}) scene::applyOverride(s, a);
  }
  if (threads > 0) s.threads = threads;
  s.name = "reproduce/" + name;
  scene::validate(s, "reproduce point " + name);
  return s;
}

double num(const fs::path& dir, const std::string& key) {
  return io::readJsonNumber(dir / "analysis.json", key).value_or(std::nan(""));
}
double summaryNum(const fs::path& dir, const std::string& key) {
  return io::readJsonNumber(dir / "summary.json", key).value_or(std::nan(""));
}

io::SeriesColumn downslopeSpeed(const fs::path& dir) { return io::readSeries(dir / "series.h5", "vx_bed"); }

// Is the bed still flowing at the end of its record? Mean |vx_bed| over the last 2 sqrt(d/g) against the
// analysis' stop threshold 1e-2 sqrt(gd).
double finalSpeed(const io::SeriesColumn& vx) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < vx.time.size(); ++k) {
    if (vx.time[k] >= vx.time.back() - 2.0) {
      sum += std::abs(vx.value[k]);
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : std::nan("");
}

// Relative change of the mean vx_bed between the record's two halves: the steadiness of its flow.
double drift(const io::SeriesColumn& vx) {
  const std::size_t h = vx.value.size() / 2;
  double a = 0.0, b = 0.0;
  for (std::size_t k = 0; k < h; ++k) a += vx.value[k] / static_cast<double>(h);
  for (std::size_t k = h; k < 2 * h; ++k) b += vx.value[k] / static_cast<double>(h);
  return std::abs(a) > 1e-12 ? (b - a) / a : 0.0;
}

// The bulk's -sigma_xz / sigma_zz over tan theta of a run ("-" on the level or without the balance).
std::string frictionText(const fs::path& dir) {
  const double ratio = num(dir, "friction") / num(dir, "tan_theta");
  return std::isfinite(ratio) ? fmt::format("{:.3f}", ratio) : "-";
}

std::string verdict(bool ok) { return ok ? "agrees" : "**disagrees**"; }

std::string exponentText(const analysis::PowerLaw& p) {
  if (p.points == 0) return "not fitted (fewer than 2 measured points)";
  return fmt::format("{:.3f} +- {:.3f} ({} points)", p.exponent, p.exponentError, p.points);
}

}  // namespace

int reproduceCommand(const ReproduceOptions& o) {
  if (study::serveSegmentsIfWorker()) return 0;  // an MPI rank other than 0: it ran what rank 0 sent
  if (!o.quick) {
    // The study that settles the paper's flowing-bed claims (src/study/): resumable, derived from its folders.
    const study::Plan plan = o.smoke ? study::smokePlan() : study::fullPlan();
    study::StudyOptions options;
    options.jobs = std::max(1, o.jobs);
    options.dryRun = o.dryRun;
    study::Survey survey;
    try {
      survey = o.reportOnly ? study::survey(plan, o.output) : study::runStudy(plan, o.output, options);
    } catch (const study::SegmentRunner::Stopped& stop) {
      // What was done so far is reported; the study goes on with the same command.
      study::writeReport(study::makeReport(plan, study::survey(plan, o.output), o.diameter), o.output);
      fmt::print(stderr, "reproduce: {}; the report so far is in {}; resume with: booming reproduce{} -o {}\n", stop.what(),
                 (o.output / "report.md").string(), o.smoke ? " --smoke" : "", o.output.string());
      return run::stopExitCode(stop.signal);
    }
    if (o.dryRun) return 0;
#ifdef BOOMING_WITH_RENDER
    study::writeFigures(plan, survey, o.output);
    // The beds at rest whose mode was detected: their mode shapes (the quarter wave) beside their records.
    for (const auto& p : survey.points) {
      if (p.spec.kind == study::PointKind::Rest && p.record && study::detect(*p.record, plan.detection).detected) {
        analysis::AnalysisWindow ringing;
        ringing.afterStop = 2.0;
        const fs::path dir = o.output / p.spec.name / "record";
        try {
          writeAnalysisPlots(dir, analysis::analyseBed(dir, ringing));
        } catch (const std::runtime_error&) {
          writeAnalysisPlots(dir, analysis::analyseBed(dir));  // it never came to rest: the whole record, as judged
        }
      }
    }
#endif
    const study::Report report = study::makeReport(plan, survey, o.diameter);
    study::writeReport(report, o.output);
    fmt::print("wrote {} and report.json\n", (o.output / "report.md").string());
    return 0;
  }
  const Plan plan = planFor(o.quick, o.smoke);
  if (!plan.smoke) {
    // Every prepared state the plan starts from, checked before hours of runs.
    std::vector<std::string> missing;
    std::vector<std::pair<double, double>> needed = {{8000, 0.0}};
    for (double n : plan.grains) needed.push_back({n, 0.0});
    for (double sg : plan.sigma) needed.push_back({8000, sg});
    for (const auto& [n, sg] : needed) {
      const std::string name = stateName(n, sg);
      if (!fs::exists(preparedFile(name)) &&
          std::find(missing.begin(), missing.end(), name) == missing.end()) {
        missing.push_back(name);
      }
    }
    if (!missing.empty()) {
      std::string names;
      for (const auto& m : missing) names += " " + m;
      throw std::invalid_argument(fmt::format("booming reproduce{} starts from prepared steady flows and{} {} missing: make {} "
                                              "with scripts/prepare-reproduce{} (N = 24000 and 32000 take about 1 and 1.5 "
                                              "hours on 2 cores; only the quick study's five are shipped)",
                                              plan.quick ? " --quick" : "", names, missing.size() == 1 ? "is" : "are",
                                              missing.size() == 1 ? "it" : "them", names));
    }
  }
  const fs::path root = o.output;
  fs::create_directories(root);
  const auto started = std::chrono::steady_clock::now();
  const analysis::AnalysisWindow whole;
  std::vector<std::string> problems;
  // The independent points, in the order the report lists them; the bisection's steps follow each other.
  std::vector<std::pair<std::string, scene::Scene>> points;
  const auto add = [&](const std::string& name, scene::Scene sc) { points.emplace_back(name, std::move(sc)); };
  // 1. Stiffness: kn series at theta = 20, N = 8000.
  std::vector<std::string> knRuns;
  for (double kn : plan.kn) {
    const std::string name = fmt::format("kn-{:g}", kn);
    add(name, pointScene(plan, name, 8000, 0.0, kn, 20.0, plan.record, o.threads));
    knRuns.push_back(name);
  }
  // 2. Depth: N series at theta = 20 (the kn series' point at N = 8000 serves when the kn matches).
  std::vector<std::string> depthRuns;
  for (double n : plan.grains) {
    std::string name = fmt::format("kn-{:g}", plan.depthKn);
    const double base = plan.smoke ? 400 : 8000;
    if (n != base || std::find(plan.kn.begin(), plan.kn.end(), plan.depthKn) == plan.kn.end()) {
      name = fmt::format("n-{:g}", n);
      add(name, pointScene(plan, name, n, 0.0, plan.depthKn, 20.0, plan.record, o.threads));
    }
    depthRuns.push_back(name);
  }
  // 3. Polydispersity at kn = 2e4.
  std::vector<std::string> sigmaRuns;
  for (double sg : plan.sigma) {
    const std::string name = fmt::format("sigma-{:g}", sg);
    add(name, pointScene(plan, name, 8000, sg, 2e4, 20.0, plan.record, o.threads));
    sigmaRuns.push_back(name);
  }
  // 4. A bed at rest: the protocol with a final theta = 0.
  add("theta-0", pointScene(plan, "theta-0", 8000, 0.0, 2e4, 0.0, plan.record, o.threads));
  // 6. Beyond the paper: Hertz contacts over depth, a soft surface layer over its thickness (beds at rest).
  std::vector<std::string> hertzRuns, softRuns;
  for (double n : plan.hertzGrains) {
    const std::string name = fmt::format("hertz-n-{:g}", n);
    add(name, shippedPoint(plan, "hertz-depth", name, {fmt::format("grains.count={}", static_cast<long>(n))}, o.threads));
    hertzRuns.push_back(name);
  }
  for (double ds : plan.softOverlaps) {
    const std::string name = fmt::format("soft-{:g}", ds);
    add(name, shippedPoint(plan, "soft-layer", name,
                           {fmt::format("grains.count={}", static_cast<long>(plan.softGrains)), fmt::format("contact.soft_overlap={:e}", ds)},
                           o.threads));
    softRuns.push_back(name);
  }
  // 5. The angle of repose: bisection on theta between a bed that stops and one that flows. A step "stops" when
  // its flow is at rest at the record's end (|vx_bed| < 1e-2) or decelerates: the mean vx_bed of the record's
  // second half below that of its first half by more than kStopping (a flow held at its angle of repose or
  // above keeps its speed; the shipped states' own trend is below 1% per 25 sqrt(d/g)).
  constexpr double kStopping = 0.05;
  double lo = 15.0, hi = 25.0;
  struct Step {
    double theta, speed, drift;
    bool stops;
  };
  std::vector<Step> tried;
  const auto bisectionPoint = [&] {
    const double theta = 0.5 * (lo + hi);
    const std::string name = fmt::format("repose-{:.4f}", theta);
    return std::make_pair(name, pointScene(plan, name, 8000, 0.0, 2e4, theta, plan.bisectionRecord, o.threads));
  };
  const auto bisectionDone = [&](const std::string& name) {
    const double theta = 0.5 * (lo + hi);
    const io::SeriesColumn vx = downslopeSpeed(root / name);
    const double v = finalSpeed(vx), change = drift(vx);
    const bool stops = v < 1e-2 || change < -kStopping;
    tried.push_back({theta, v, change, stops});
    (stops ? lo : hi) = theta;
  };

  const int total = static_cast<int>(points.size()) + plan.bisection;
  int step = 0;
  // Runs the point here unless it has run (with --force: again), then analyses it; after the pool ran a point
  // (forced or not) only the analysis is left, so the pool's calls pass force = false.
  const auto analyse = [&](const std::string& name, const scene::Scene& sc, bool force) {
    const std::string problem = runAndAnalyse(sc, root / name, whole, force, "reproduce: " + name);
    if (!problem.empty()) problems.push_back(name + ": " + problem);
  };
  const auto announce = [&](const std::string& name) {
    ++step;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    fmt::print("reproduce: {} ({} of {}; {:.0f} s so far)\n", name, step, total, elapsed);
  };
  if (o.jobs <= 1) {
    for (const auto& [name, sc] : points) {
      announce(name);
      analyse(name, sc, o.force);
    }
    for (int k = 0; k < plan.bisection; ++k) {
      const auto [name, sc] = bisectionPoint();
      announce(name);
      analyse(name, sc, o.force);
      bisectionDone(name);
    }
  } else {
    // Points in processes of their own, the costliest first; the bisection's chain runs beside them, each step
    // started as soon as the last one is analysed.
    PointPool pool(o.jobs, o.force);
    std::vector<std::size_t> order(points.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::vector<double> costs;
    for (const auto& p : points) {
      costs.push_back(pointCost(p.second));
      pool.expect(costs.back());
    }
    // The bisection's steps (the first, at the states' own theta, records at once; the others ramp first).
    pool.expect(plan.bisection * pointCost(pointScene(plan, "cost", 8000, 0.0, 2e4, 17.5, plan.bisectionRecord, o.threads)));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return costs[a] > costs[b]; });
    std::size_t next = 0;
    int bisectionSteps = 0;
    std::optional<std::pair<std::string, scene::Scene>> chain;  // the running bisection step
    std::map<std::string, std::size_t> runningPoint;
    std::vector<std::string> failures;  // points whose run failed: nothing new starts, the running ones finish
    while (true) {
      while (failures.empty() && pool.idleWorker()) {
        if (!chain && bisectionSteps < plan.bisection) {
          auto point = bisectionPoint();
          ++bisectionSteps;
          announce(point.first);
          if (pool.start(point.first, point.second, root / point.first, pointCost(point.second))) {
            chain = std::move(point);
          } else {
            analyse(point.first, point.second, false);
            bisectionDone(point.first);
          }
        } else if (next < order.size()) {
          const auto& [name, sc] = points[order[next]];
          announce(name);
          if (pool.start(name, sc, root / name, costs[order[next]])) {
            runningPoint[name] = order[next];
          } else {
            analyse(name, sc, false);
          }
          ++next;
        } else {
          break;
        }
      }
      if (!pool.busy()) break;
      const PointPool::Finished finished = pool.waitOne();
      const std::string& done = finished.name;
      if (!finished.failure.empty()) {
        failures.push_back(finished.failure);
        fmt::print(stderr, "reproduce: {}; no new point starts, the running ones finish\n", finished.failure);
        if (chain && done == chain->first) chain.reset();
        continue;
      }
      if (chain && done == chain->first) {
        analyse(chain->first, chain->second, false);
        bisectionDone(chain->first);
        chain.reset();
      } else {
        analyse(done, points[runningPoint.at(done)].second, false);
      }
    }
    if (!failures.empty()) {
      std::string all;
      for (const auto& f : failures) all += "\n  " + f;
      throw std::runtime_error(fmt::format("{} point(s) failed (a rerun continues from their checkpoints):{}", failures.size(), all));
    }
  }
  const double repose = 0.5 * (lo + hi), reposeError = 0.5 * (hi - lo);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  // --- the measurements ----------------------------------------------------------------------------------
  std::vector<double> kn, fKn, fKnErr, aKn;
  for (std::size_t k = 0; k < knRuns.size(); ++k) {
    const fs::path d = root / knRuns[k];
    kn.push_back(plan.kn[k]);
    fKn.push_back(num(d, "refined_frequency"));
    fKnErr.push_back(std::max(num(d, "frequency_uncertainty"), 1e-6));
    aKn.push_back(num(d, "amplitude"));
  }
  std::vector<double> nl, fN, fNErr;
  for (const auto& name : depthRuns) {
    const fs::path d = root / name;
    nl.push_back(summaryNum(d, "layers"));
    fN.push_back(num(d, "refined_frequency"));
    fNErr.push_back(std::max(num(d, "frequency_uncertainty"), 1e-6));
  }
  // Fits over the points that were measured (a failed analysis leaves NaN); none (points = 0) with too few.
  const auto fit = [](const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& e) {
    std::vector<double> gx, gy, ge;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (!(x[k] > 0.0) || !(y[k] > 0.0) || (!e.empty() && !(e[k] > 0.0))) continue;
      gx.push_back(x[k]);
      gy.push_back(y[k]);
      if (!e.empty()) ge.push_back(e[k]);
    }
    try {
      return analysis::fitPowerLaw(gx, gy, ge);
    } catch (const std::invalid_argument&) {
      return analysis::PowerLaw{};
    }
  };
  const analysis::PowerLaw fOfKn = fit(kn, fKn, fKnErr);
  const analysis::PowerLaw aOfKn = fit(kn, aKn, {});
  const analysis::PowerLaw fOfN = fit(nl, fN, fNErr);
  const fs::path shapeRun = root / knRuns.back();
  const double shapeDeviation = num(shapeRun, "mode_shape_deviation");
  const double restF = num(root / "theta-0", "refined_frequency"), restChain = num(root / "theta-0", "chain_frequency");
  const double sigmaSmall = num(root / sigmaRuns[0], "peak_ratio"), sigmaLarge = num(root / sigmaRuns[1], "peak_ratio");
  const double knTop = plan.kn.back();
  const fs::path top = root / knRuns.back();
  // The measured prefactor C of f = C sqrt(kn) / nL over every kn and depth point (the chain model: 1/4).
  std::vector<double> prefactors;
  for (std::size_t k = 0; k < knRuns.size(); ++k) prefactors.push_back(fKn[k] * summaryNum(root / knRuns[k], "layers") / std::sqrt(plan.kn[k]));
  for (std::size_t k = 0; k < depthRuns.size(); ++k) prefactors.push_back(fN[k] * nl[k] / std::sqrt(plan.depthKn));
  double c = 0.0;
  std::size_t prefactorCount = 0;
  for (double p : prefactors) {
    if (std::isfinite(p) && p > 0.0) {
      c += p;
      ++prefactorCount;
    }
  }
  c = prefactorCount ? c / static_cast<double>(prefactorCount) : std::nan("");
  // The paper's chain of argument at d, with both Hertz prefactors.
  const analysis::Material glass;
  const double unitHz = std::sqrt(glass.gravity / o.diameter);
  const double kPaper = analysis::hertzK(glass, analysis::HertzContact::Paper);
  const double kSpheres = analysis::hertzK(glass, analysis::HertzContact::SphereSphere);
  const double knPaper = analysis::hertzStiffness(kPaper, 500.0, o.diameter);
  const double knSpheres = analysis::hertzStiffness(kSpheres, 500.0, o.diameter);
  const double fPaper = c * std::sqrt(knPaper) / 500.0 * unitHz, fSpheres = c * std::sqrt(knSpheres) / 500.0 * unitHz;

  // Beyond the paper: the Hertz beds over depth, each against the chain model of its own law, and the deepest
  // carried by that chain model to glass at d and H/d = 500; the soft layer over delta_s.
  std::vector<double> hnl, hf, hfErr, hRatio, hChain;
  for (const auto& name : hertzRuns) {
    const fs::path d = root / name;
    hnl.push_back(summaryNum(d, "layers"));
    hf.push_back(num(d, "refined_frequency"));
    hfErr.push_back(std::max(num(d, "frequency_uncertainty"), 1e-6));
    hRatio.push_back(num(d, "refined_frequency") / num(d, "chain_frequency"));
    hChain.push_back(num(d, "chain_frequency"));
  }
  const analysis::PowerLaw fOfHertzDepth = fit(hnl, hf, hfErr);
  // The Hertz chain's own exponent over the same depths (it reaches -5/6 only deep down).
  const analysis::PowerLaw chainOfHertzDepth = fit(hnl, hChain, {});
  const scene::Scene hertzScene = shippedPoint(plan, "hertz-depth", "hertz", {}, 0);
  const double glassKn = core::hertzStiffnessOf(core::materialPreset("glass"), o.diameter, glass.gravity);
  const core::ContactParams hertzSimulated = hertzScene.contact(), hertzGlass = hertzScene.contactAt(glassKn);
  std::size_t deepest = 0;
  for (std::size_t k = 0; k < hf.size(); ++k) {
    if (std::isfinite(hf[k]) && hnl[k] > hnl[deepest]) deepest = k;
  }
  const double hertzChain500 = core::chainModeFrequency(hertzGlass, 500.0);
  const double hertz500 = hf.empty() ? std::nan("")
                                     : hf[deepest] * hertzChain500 / core::chainModeFrequency(hertzSimulated, hnl[deepest]) * unitHz;
  const double hertz500Measured = hf.empty() || fOfHertzDepth.points == 0
                                      ? std::nan("")
                                      : hf[deepest] * std::cbrt(glassKn / hertzScene.kn) * std::pow(500.0 / hnl[deepest], fOfHertzDepth.exponent) * unitHz;
  const scene::Scene softScene = shippedPoint(plan, "soft-layer", "soft", {fmt::format("grains.count={}", static_cast<long>(plan.softGrains))}, 0);
  std::vector<double> sds, sf, sChain, snl;
  for (std::size_t k = 0; k < softRuns.size(); ++k) {
    const fs::path d = root / softRuns[k];
    sds.push_back(plan.softOverlaps[k]);
    sf.push_back(num(d, "refined_frequency"));
    sChain.push_back(num(d, "chain_frequency"));
    snl.push_back(summaryNum(d, "layers"));
  }
  // The thickest layer's bed, if its deepest chain contact (load nL mg) stays within the layer, is a linear
  // bed of stiffness ks: its C = f nL / sqrt(ks) gives the ks that sounds 90 Hz at nL = 500, and that bed
  // needs a layer at least as thick as its own deepest overlap 500 mg / ks.
  const double ks = softScene.softKn;
  const double cSoft = sf.empty() ? std::nan("") : sf.back() * snl.back() / std::sqrt(ks);
  const bool withinLayer = !sds.empty() && snl.back() / ks < sds.back();
  const double ksFor90 = std::pow(90.0 / unitHz * 500.0 / cSoft, 2.0);
  const double grainMass = glass.density * kPi / 6.0 * std::pow(o.diameter, 3.0);
  const double ksFor90Si = ksFor90 * grainMass * glass.gravity / o.diameter;  // N/m
  const double layerFor90Nm = 500.0 / ksFor90 * o.diameter * 1e9;
  const double hertzContactSi = analysis::hertzStiffness(kPaper, 500.0, o.diameter) * grainMass * glass.gravity / o.diameter;

  // --- plots -------------------------------------------------------------------------------------------------
#ifdef BOOMING_WITH_RENDER
  writeAnalysisPlots(shapeRun, analysis::analyseBed(shapeRun, whole));
  const auto scaling = [&](const fs::path& path, const std::string& title, const std::string& xLabel,
                           const std::vector<double>& xAll, const std::vector<double>& yAll, const std::vector<double>& eAll,
                           const analysis::PowerLaw& law, double expected, const std::string& expectedName) {
    std::vector<double> x, y, e;  // the measured points only
    for (std::size_t k = 0; k < xAll.size(); ++k) {
      if (!(xAll[k] > 0.0) || !(yAll[k] > 0.0)) continue;
      x.push_back(xAll[k]);
      y.push_back(yAll[k]);
      if (!eAll.empty()) e.push_back(eAll[k]);
    }
    if (x.empty()) return;
    ui::writeFigure(path, 960, 480, [&](ImVec2 size) {
      ImDrawList* list = ImGui::GetForegroundDrawList();
      const auto [x0, x1] = std::minmax_element(x.begin(), x.end());
      const auto [y0, y1] = std::minmax_element(y.begin(), y.end());
      const ui::Axis ax{std::pow(10.0, std::floor(std::log10(*x0 * 0.7))), std::pow(10.0, std::ceil(std::log10(*x1 * 1.4))), true, xLabel};
      const ui::Axis ay{std::pow(10.0, std::floor(std::log10(*y0 * 0.5))), std::pow(10.0, std::ceil(std::log10(*y1 * 2.0))), true, ""};
      ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20), ax, ay,
                    fmt::format("{}: exponent {} ({} {:.3g})", title, exponentText(law), expectedName, expected));
      std::vector<double> lx, fitted, paper;
      for (double v = ax.min; v <= ax.max * 1.0001; v *= std::pow(ax.max / ax.min, 0.02)) {
        lx.push_back(v);
        fitted.push_back(law.prefactor * std::pow(v, law.exponent));
        paper.push_back(y[0] * std::pow(v / x[0], expected));
      }
      if (law.points > 0) plot.line(lx, fitted, IM_COL32(120, 190, 255, 255), 2.0f);
      plot.line(lx, paper, IM_COL32(160, 230, 140, 255), 1.5f);
      for (std::size_t k = 0; k < x.size(); ++k) {
        list->AddCircleFilled(plot.toScreen(x[k], y[k]), 5.0f, IM_COL32(255, 190, 90, 255));
        if (!e.empty()) list->AddLine(plot.toScreen(x[k], y[k] - e[k]), plot.toScreen(x[k], y[k] + e[k]), IM_COL32(255, 190, 90, 255), 2.0f);
      }
      plot.legend({{"measured", IM_COL32(255, 190, 90, 255)}, {"fit", IM_COL32(120, 190, 255, 255)},
                   {fmt::format("{} {:.3g}", expectedName, expected), IM_COL32(160, 230, 140, 255)}});
    });
  };
  scaling(root / "frequency_kn.png", "f_v against kn d/mg", "kn d/mg", kn, fKn, fKnErr, fOfKn, 0.5, "paper");
  scaling(root / "amplitude_kn.png", "amplitude of vz_bed against kn d/mg", "kn d/mg", kn, aKn, {}, aOfKn, -1.0, "paper");
  scaling(root / "frequency_depth.png", "f_v against nL", "nL", nl, fN, fNErr, fOfN, -1.0, "paper");
  scaling(root / "hertz_depth.png", "Hertz contacts, bed at rest: f_v against nL", "nL", hnl, hf, hfErr, fOfHertzDepth,
          -5.0 / 6.0, "Hertz argument");
  if (!sf.empty()) {
    ui::writeFigure(root / "soft_layer.png", 960, 440, [&](ImVec2 size) {
      ImDrawList* list = ImGui::GetForegroundDrawList();
      const double xMax = std::max(1e-3, *std::max_element(sds.begin(), sds.end()) * 1.15);
      double yMax = 0.0;
      for (std::size_t k = 0; k < sf.size(); ++k) yMax = std::max({yMax, std::isfinite(sf[k]) ? sf[k] : 0.0, sChain[k]});
      ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20), ui::Axis{0.0, xMax, false, "delta_s, d"},
                    ui::Axis{0.0, yMax * 1.2, false, ""},
                    fmt::format("soft layer (ks = {:g}) on a Hertz core (kn = {:g}), nL = {:.0f}, at rest: f_v against delta_s", ks,
                                softScene.kn, snl.empty() ? 0.0 : snl.back()));
      std::vector<double> cx, cy;
      core::ContactParams law = softScene.contact();
      for (int k = 0; k <= 40; ++k) {
        law.softOverlap = xMax * k / 40.0;
        cx.push_back(law.softOverlap);
        cy.push_back(core::chainModeFrequency(law, snl.empty() ? 1.0 : snl.back()));
      }
      plot.line(cx, cy, IM_COL32(160, 230, 140, 255), 1.5f);
      for (std::size_t k = 0; k < sf.size(); ++k) {
        if (std::isfinite(sf[k])) list->AddCircleFilled(plot.toScreen(sds[k], sf[k]), 6.0f, IM_COL32(255, 190, 90, 255));
      }
      plot.legend({{"measured", IM_COL32(255, 190, 90, 255)}, {"chain model of the law", IM_COL32(160, 230, 140, 255)}});
    });
  }
  ui::writeFigure(root / "repose.png", 960, 400, [&](ImVec2 size) {
    ui::Plot plot(ImGui::GetForegroundDrawList(), ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20),
                  ui::Axis{14.0, 26.0, false, "theta, degrees"}, ui::Axis{1e-4, 10.0, true, ""},
                  fmt::format("bisection: mean |vx_bed| over the last 2 sqrt(d/g) (blue: stops or decelerates); repose {:.2f} +- {:.2f}",
                              repose, reposeError));
    for (const auto& t : tried) {
      ImGui::GetForegroundDrawList()->AddCircleFilled(plot.toScreen(t.theta, std::max(t.speed, 1e-4)), 6.0f,
                                                      t.stops ? IM_COL32(120, 190, 255, 255) : IM_COL32(255, 110, 110, 255));
    }
    plot.line({14.0, 26.0}, {1e-2, 1e-2}, IM_COL32(200, 200, 200, 255), 1.0f);
    plot.marker(repose, IM_COL32(160, 230, 140, 255), "repose", true, 0.0f);
  });
#endif

  // --- the report --------------------------------------------------------------------------------------------
  const double fTopRatio = num(top, "peak_ratio"), cohTop = num(top, "coherence_bottom_top");
  std::string table;
  const auto row = [&](const std::string& statement, const std::string& measured, const std::string& v) {
    table += fmt::format("| {} | {} | {} |\n", statement, measured, v);
  };
  row(fmt::format("Oscillations near the angle of repose: theta = 19.5-20 deg, kn d/mg = 2e6, N = 8000{}",
                  plan.quick ? " (quick: kn d/mg = 2e5)" : ""),
      fmt::format("theta = 20, kn = {:g}: peak {:.1f} x background at f_v = {:.3f} sqrt(g/d), bottom-top coherence {:.3f}",
                  knTop, fTopRatio, num(top, "refined_frequency"), cohTop),
      verdict(fTopRatio >= 10.0 && cohTop >= 0.8));
  row("f proportional to kn^(1/2)", fmt::format("exponent {} over kn d/mg = {:g} .. {:g}", exponentText(fOfKn), kn.front(), kn.back()),
      fOfKn.points ? verdict(std::abs(fOfKn.exponent - 0.5) <= 2.0 * fOfKn.exponentError + 0.02) : "not measured");
  row("amplitude proportional to kn^(-1)", fmt::format("exponent {} (least-squares sinusoid of vz_bed)", exponentText(aOfKn)),
      aOfKn.points ? verdict(std::abs(aOfKn.exponent + 1.0) <= 2.0 * aOfKn.exponentError + 0.05) : "not measured");
  row(fmt::format("f proportional to 1/nL (N = 8000 to 32000{})", plan.quick ? "; quick: 8000 to 16000 at kn = 2e4" : ", kn = 2e6"),
      fmt::format("exponent {} over nL = {:.1f} .. {:.1f}", exponentText(fOfN), nl.front(), nl.back()),
      fOfN.points ? verdict(std::abs(fOfN.exponent + 1.0) <= 2.0 * fOfN.exponentError + 0.02) : "not measured");
  row("the mode is the lowest one: a quarter wave sin(pi z / 2H), in phase",
      fmt::format("at kn = {:g}: r.m.s. {:.3f} off the quarter wave (amplitudes relative to the top layer); see {}/mode_shape.png",
                  knTop, shapeDeviation, knRuns.back()),
      verdict(shapeDeviation <= 0.1));
  row("a bed at rest (final theta = 0) vibrates at the chain model's f = sqrt(kn)/(4 nL)",
      fmt::format("f_v = {:.3f} against {:.3f}: ratio {:.2f}", restF, restChain, restF / restChain),
      verdict(std::abs(restF / restChain - 1.0) <= 0.2));
  {
    // The steady-flow balance in the flowing beds at theta = 20 (the stiffness series' first point: kn = 2e4).
    const fs::path d = root / knRuns.front();
    const double friction = num(d, "friction"), spread = num(d, "friction_spread"), tanTheta = num(d, "tan_theta");
    const double weight = num(d, "stress_zz_over_overburden");
    row("(the steady flow the paper's runs assume) the bulk balances gravity: -sigma_xz / sigma_zz = tan theta, sigma_zz = the weight above",
        std::isfinite(friction)
            ? fmt::format("{}: -sigma_xz / sigma_zz = {:.4f} (spread over the bulk's bins {:.4f}) against tan 20 = {:.4f} ({:+.1f}%); "
                          "sigma_zz / weight above = {:.4f}; over the {:g} sqrt(d/g) record, whose vertical oscillation swings the "
                          "stress by tens of per cent (see {}/profiles.png)",
                          knRuns.front(), friction, spread, tanTheta, 100.0 * (friction / tanTheta - 1.0), weight, plan.record,
                          knRuns.front())
            : "not measured (no stress in the series)",
        std::isfinite(friction) ? verdict(std::abs(friction / tanTheta - 1.0) <= 0.03 && std::abs(weight - 1.0) <= 0.03) : "not measured");
  }
  row("oscillations gone at sigma = 0.2 (prominence < 2), present at sigma = 0.05 (>= 10), equal records",
      fmt::format("prominence {:.1f} at sigma = 0.05, {:.1f} at sigma = 0.2 ({:g} sqrt(d/g) each)", sigmaSmall, sigmaLarge, plan.record),
      verdict(sigmaSmall >= 10.0 && sigmaLarge < 2.0));
  std::string steps;
  for (const auto& t : tried) {
    steps += fmt::format("{}{:.3f}: {} (vx_bed {:.3g}, halves {:+.1f}%)", steps.empty() ? "" : "; ", t.theta, t.stops ? "stops" : "flows",
                         t.speed, 100.0 * t.drift);
  }
  row("angle of repose of the default bed: 19.1 deg (the paper's)",
      fmt::format("{:.2f} +- {:.2f} deg: {} bisection steps in the bracket [15, 25] deg (its ends taken as stopping and flowing, "
                  "not run), kn = 2e4, each from the prepared flow at 20 deg, {:g} sqrt(d/g) at its theta (after a {:g} "
                  "sqrt(d/g) ramp where theta is not 20); a step stops if |vx_bed| < 1e-2 sqrt(gd) at the end or the mean vx_bed of the "
                  "record's second half is more than {:.0f}% below the first's (the bed decelerates), else it flows. "
                  "Steps: {}{}",
                  repose, reposeError, plan.bisection, plan.bisectionRecord, plan.ramp, 100.0 * kStopping, steps,
                  std::none_of(tried.begin(), tried.end(), [](const Step& t) { return t.stops; })
                      ? ". No step stopped: an upper bound set by the records' length, not an angle of repose"
                      : ""),
      verdict(std::abs(repose - 19.1) <= reposeError + 0.5));
  row("sqrt(g/d) = 220 Hz at d = 200 um", fmt::format("{:.1f} Hz (g = {:g})", unitHz, glass.gravity), verdict(std::abs(unitHz - 220) < 5));
  row("Hertz: kn d/mg = 5.3e7 at nL = 500, d = 200 um; overlap about 3 nm",
      fmt::format("{:.3g} (paper prefactor) / {:.3g} (sphere-sphere); overlap {:.3g} / {:.3g} nm", knPaper, knSpheres,
                  analysis::hertzOverlap(kPaper, 500, o.diameter) * 1e9, analysis::hertzOverlap(kSpheres, 500, o.diameter) * 1e9),
      verdict(std::abs(knPaper / 5.3e7 - 1.0) < 0.05));
  row("carried to H/d = 500 with Hertz stiffness, the mode is far above the ~90 Hz of singing dunes; much softer contacts would be needed",
      fmt::format("f = C sqrt(kn)/nL with the measured C = {:.3f} (chain model 0.25): {:.0f} Hz (paper prefactor), {:.0f} Hz "
                  "(sphere-sphere); softer by {:.0f} / {:.0f} to reach 90 Hz",
                  c, fPaper, fSpheres, std::pow(fPaper / 90.0, 2), std::pow(fSpheres / 90.0, 2)),
      verdict(fPaper > 90.0));

  // Beyond the paper (issue 9).
  std::string beyond;
  const auto beyondRow = [&](const std::string& statement, const std::string& measured, const std::string& v) {
    beyond += fmt::format("| {} | {} | {} |\n", statement, measured, v);
  };
  const auto range = [](const std::vector<double>& v) {
    double a = INFINITY, b = -INFINITY;
    for (double x : v) {
      if (std::isfinite(x)) a = std::min(a, x), b = std::max(b, x);
    }
    return std::make_pair(a, b);
  };
  beyondRow("Hertz contacts: the paper's Hertz argument predicts f ~ nL^(-5/6) (contact stiffness ~ load^(1/3)), not 1/nL",
            fOfHertzDepth.points
                ? fmt::format("exponent {} over nL = {:.1f} .. {:.1f} (Hertz kn = {:g}, beds at rest); the Hertz chain model over "
                              "the same depths {:.3f} (-5/6 asymptotically); 1/nL is {:.0f} standard errors away",
                              exponentText(fOfHertzDepth), range(hnl).first, range(hnl).second, hertzScene.kn,
                              chainOfHertzDepth.exponent, std::abs(fOfHertzDepth.exponent + 1.0) / fOfHertzDepth.exponentError)
                : "not measured",
            fOfHertzDepth.points && chainOfHertzDepth.points
                ? verdict(std::abs(fOfHertzDepth.exponent - chainOfHertzDepth.exponent) <= 2.0 * fOfHertzDepth.exponentError + 0.02 &&
                          std::abs(fOfHertzDepth.exponent + 1.0) > 3.0 * fOfHertzDepth.exponentError)
                : "not measured");
  beyondRow("the Hertz bed rings at its chain model (contact j carries j mg; f ~ kn^(1/3) nL^(-5/6))",
            fmt::format("measured / chain {:.2f} .. {:.2f} (the linear bed at rest: {:.2f})", range(hRatio).first, range(hRatio).second,
                        restF / restChain),
            "measured");
  beyondRow("real glass (Hertz, E = 50 GPa) at d = 200 um and H/d = 500: far above ~90 Hz?",
            fmt::format("{:.0f} Hz by the Hertz chain model from the nL = {:.1f} bed ({:.0f} Hz with the measured depth exponent and "
                        "f ~ kn^(1/3)); to reach 90 Hz the Hertz kn must be {:.0f} times lower (f ~ kn^(1/3)), i.e. E of {:.2g} GPa",
                        hertz500, hnl.empty() ? 0.0 : hnl[deepest], hertz500Measured, std::pow(hertz500 / 90.0, 3.0),
                        50.0 / std::pow(hertz500 / 90.0, 3.0)),
            verdict(hertz500 > 90.0));
  std::string softText;
  for (std::size_t k = 0; k < sf.size(); ++k) softText += fmt::format("{}delta_s = {:g}: {:.3f} (chain {:.3f})", k ? "; " : "", sds[k], sf[k], sChain[k]);
  beyondRow(fmt::format("a soft surface layer (ks = {:g} on a Hertz core kn = {:g}) lowers the mode towards the layer's linear chain as it thickens", ks, softScene.kn),
            softText.empty() ? "not measured" : softText,
            sf.size() >= 2 && sf.front() > sf.back() ? "agrees" : (sf.size() >= 2 ? "**disagrees**" : "measured"));
  beyondRow("the soft layer that would sound ~90 Hz at d = 200 um, H/d = 500",
            std::isfinite(cSoft)
                ? fmt::format("from the thickest layer's bed ({}; C = f nL / sqrt(ks) = {:.3f}): ks d/mg = {:.3g} ({:.3g} N/m, against "
                              "{:.3g} N/m for Hertz glass linearised at that depth), in a layer at least {:.0f} nm thick (the chain's "
                              "deepest overlap under 500 grains)",
                              withinLayer ? "it rests within its layer" : "**its deepest contacts reach the core: C is only an estimate**",
                              cSoft, ksFor90, ksFor90Si, hertzContactSi, layerFor90Nm)
                : "not measured",
            "measured");

  std::string runs;
  double runWall = 0.0;
  for (const auto& entry : fs::directory_iterator(root)) {
    if (!entry.is_directory() || !fs::exists(entry.path() / "summary.json")) continue;
    const fs::path d = entry.path();
    runWall += summaryNum(d, "wall_seconds");
    runs += fmt::format("| {} | {:.0f} | {:.2f} | {:g} | {:g} | {:.4g} | {:.3g} | {:.3g} | {:+.3f} | {} | {:.1f} |\n", d.filename().string(),
                        summaryNum(d, "grains"), summaryNum(d, "layers"), summaryNum(d, "kn"), summaryNum(d, "final_theta_deg"),
                        num(d, "refined_frequency"), num(d, "peak_ratio"), num(d, "amplitude"), drift(downslopeSpeed(d)),
                        frictionText(d), summaryNum(d, "wall_seconds"));
  }
  std::string notes;
  for (const auto& p : problems) notes += "- analysis failed for " + p + "\n";
  std::string states;
  if (plan.quick) {
    for (const char* name : {"n8000", "n12000", "n16000", "sigma005", "sigma02"}) {
      const fs::path j = preparedFile(name, ".json");
      const double vx = io::readJsonNumber(j, "last_mean_vx_bed").value_or(std::nan(""));
      const double change = io::readJsonNumber(j, "last_change").value_or(std::nan(""));
      const double time = io::readJsonNumber(j, "time_at_theta_20").value_or(std::nan(""));
      states += fmt::format("| {} | {:.0f} | {:.3f} | {:+.1f}% | {} |\n", name, time, vx, 100.0 * change,
                            std::abs(change) < 0.01 || std::abs(vx) < 1e-2 ? "steady" : "**not steady**");
    }
  }
  const std::string report = fmt::format(
      "# The paper, reproduced{}\n\n{}"
      "Made by `booming reproduce{}`: its runs took {:.0f} s of simulation on this machine (this invocation {:.0f} s; "
      "a rerun skips what is done; the energy ledger is off in these runs, 17% faster, docs/energy.md). {} Frequencies in "
      "sqrt(g/d), amplitudes in sqrt(g d).\n"
      "Every statement of the paper beside what we measured; where they disagree the table says so, and no number "
      "was tuned to agree. Agreement: within two standard errors (plus 0.02 on an exponent for the unfitted "
      "systematic), or the paper's own thresholds.\n\n"
      "| the paper says | we measured | |\n| --- | --- | --- |\n{}\n"
      "![frequency against kn](frequency_kn.png)\n![amplitude against kn](amplitude_kn.png)\n"
      "![frequency against depth](frequency_depth.png)\n![mode shape]({}/mode_shape.png)\n![angle of repose](repose.png)\n\n"
      "## Beyond the paper: Hertz contacts and a soft surface layer\n\n"
      "The paper simulates linear springs and argues with the Hertz law on paper; here the Hertz law (LAMMPS "
      "gran/hertz/history) and a soft linear layer in parallel with a Hertz core are simulated (beds at rest on a 10 d x 5 d "
      "base after the protocol, assets/scenes/hertz-depth.toml and soft-layer.toml; e_n = 0.88 for impacts at 1 sqrt(gd)). "
      "Each bed is compared with the chain model of its own law; the extrapolations use the same chain model with glass "
      "at d = {:g} m.\n\n| statement | we measured | |\n| --- | --- | --- |\n{}\n"
      "![Hertz beds against depth](hertz_depth.png)\n![soft layer](soft_layer.png)\n\n"
      "## The runs\n\nEach from {}; the record analysed whole (its series.h5: Welch spectrum of vz_bed, sub-bin "
      "peak with the standard error over 4 pieces, least-squares sinusoid amplitude, cross-spectral mode shape). "
      "Steadiness: the relative change of the mean vx_bed between the record's halves (drift; a bed at rest "
      "shows noise).\n\n"
      "| run | N | nL | kn d/mg | theta | f_v | peak/background | amplitude | drift | bulk friction / tan theta | wall s |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n{}\n{}{}",
      plan.smoke ? " (smoke test)" : plan.quick ? " (quick)" : "",
      plan.smoke ? "**A smoke test of the machinery on beds of a few hundred grains: not the paper's numbers.**\n\n" : "",
      plan.smoke ? " --smoke" : plan.quick ? " --quick" : "", runWall, wall,
      plan.quick ? "Quick: from the shipped states (assets/reproduce: flows at theta = 20 and kn d/mg = 2e4 after the "
                   "protocol, how steady in the last section), each point's record of 40 sqrt(d/g) at once where it keeps "
                   "kn = 2e4 and theta = 20, else after 10 sqrt(d/g) at its theta while kn ramps to its value; 5 bisection "
                   "steps of 10 sqrt(d/g) (after a 10 sqrt(d/g) ramp where theta is not 20); the beds at rest beyond the paper from "
                   "shipped prepared beds."
                 : "Full: from the prepared states (assets/reproduce, N = 24000 and 32000 made by scripts/prepare-reproduce), "
                   "the paper's kn up to 2e6 and N up to 32000, records of 200 sqrt(d/g), 8 bisection steps of 100.",
      table, knRuns.back(), o.diameter, beyond,
      plan.smoke ? "the protocol (pour, 30 deg, ramp)"
                 : "a prepared state (ramped for 10 sqrt(d/g) to its kn and theta where they differ from 2e4 and 20)",
      runs,
      states.empty() ? ""
                     : "## The shipped states\n\nEach poured, tilted to 30 degrees for 50 sqrt(d/g), then flowing at theta = 20 "
                       "and kn d/mg = 2e4 for 300 sqrt(d/g) (150 for the polydisperse beds) and on by 50 at a time until steady "
                       "(scripts/prepare-reproduce). The criterion: the least-squares line through the mean vx_bed of the last four "
                       "25 sqrt(d/g) windows changes by less than 1% of their mean per window, or the bed is at rest. A state "
                       "that is not steady still decelerates: its points measure a slowing flow, and the paper's steady-state "
                       "statements are tested only approximately.\n\n| state | sqrt(d/g) at theta = 20 | last window's mean vx_bed | "
                       "trend per 25 sqrt(d/g) | |\n| --- | --- | --- | --- | --- |\n" + states + "\n",
      notes.empty() ? "" : "## Problems\n\n" + notes);
  io::writeTextAtomically(root / "report.md", report);
  fmt::print("wrote {} ({:.0f} s)\n", (root / "report.md").string(), wall);
  return 0;
}

}  // namespace booming::app
