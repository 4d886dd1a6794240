#include "app/sweep_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "analysis/fit.hpp"
#include "app/analysis_outputs.hpp"
#include "run/progress.hpp"
#include "app/study.hpp"
#include "study/point_pool.hpp"
#include "study/segment_runner.hpp"
#include "io/h5.hpp"
#include "io/json.hpp"
#include "io/text_file.hpp"
#include "run/runner.hpp"
#include "scene/scene.hpp"

#ifdef BOOMING_WITH_RENDER
#include "ui/figure.hpp"
#include "ui/palette.hpp"
#include "ui/plot.hpp"
#endif

namespace booming::app {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The table's columns: one row per run, in the order of the sweep's expansion.
const std::vector<std::string> kColumns = {
    "value", "seed", "kn", "grains", "mobile", "layers", "theta_deg", "chain_frequency", "f_v", "f_v_error",
    "amplitude", "band_rms", "peak_ratio", "coherence", "f_ke", "ke_over_vz", "stop_time", "wall_seconds", "ok"};

double number(const fs::path& file, const std::string& key) { return io::readJsonNumber(file, key).value_or(kNaN); }

// Runs (or resumes, or skips) one point and returns its row.
// One table row from a run's folder (its summary.json and analysis.json).
std::vector<double> rowOf(const scene::SweepRun& run, const fs::path& dir, std::string& problem) {
  problem = fs::exists(dir / "analysis.json") ? "" : "no analysis.json";
  const fs::path a = dir / "analysis.json", s = dir / "summary.json";
  const bool ok = problem.empty() && fs::exists(a);
  return {run.value,
          static_cast<double>(run.seed),
          run.scene.kn,
          number(s, "grains"),
          number(s, "mobile"),
          number(s, "layers"),
          run.scene.finalTheta(),
          number(s, "chain_mode_frequency"),
          ok ? number(a, "refined_frequency") : kNaN,
          ok ? number(a, "frequency_uncertainty") : kNaN,
          ok ? number(a, "amplitude") : kNaN,
          ok ? number(a, "band_rms") : kNaN,
          ok ? number(a, "peak_ratio") : kNaN,
          ok ? number(a, "coherence_bottom_top") : kNaN,
          ok ? number(a, "ke_frequency") : kNaN,
          ok ? number(a, "ke_over_vz_frequency") : kNaN,
          number(a, "stop_time"),
          number(s, "wall_seconds"),
          ok ? 1.0 : 0.0};
}

struct Point {
  double x = 0.0;                   // the swept value (or nL)
  double mean = 0.0, error = 0.0;   // of the quantity over the point's seeds
  std::size_t runs = 0;
};

// The rows grouped by the `by` column (the swept value: a point's seeds together): x the group's mean of
// column `x`, y the mean of `y` over its good runs, and its error (the standard error over seeds when there
// are 2 or more, else the run's own `yError` column when given).
std::vector<Point> group(const std::vector<std::vector<double>>& rows, std::size_t by, std::size_t x, std::size_t y,
                         std::ptrdiff_t yError) {
  std::map<double, std::vector<const std::vector<double>*>> byX;
  for (const auto& r : rows) {
    if (r.back() > 0.5 && std::isfinite(r[y]) && r[y] > 0.0 && r[x] > 0.0) byX[r[by]].push_back(&r);
  }
  std::vector<Point> points;
  for (const auto& [value, members] : byX) {
    Point p;
    for (const auto* r : members) p.x += (*r)[x] / static_cast<double>(members.size());
    p.runs = members.size();
    for (const auto* r : members) p.mean += (*r)[y] / static_cast<double>(members.size());
    if (members.size() >= 2) {
      double var = 0.0;
      for (const auto* r : members) var += ((*r)[y] - p.mean) * ((*r)[y] - p.mean);
      p.error = std::sqrt(var / static_cast<double>(members.size() - 1) / static_cast<double>(members.size()));
    } else if (yError >= 0) {
      p.error = (*members.front())[static_cast<std::size_t>(yError)];
    }
    points.push_back(p);
  }
  return points;
}

struct Fit {
  std::string name, law;
  std::vector<Point> points;
  analysis::PowerLaw p;
  bool ok = false;
  std::string why;
};

Fit fitOf(const std::string& name, const std::string& law, std::vector<Point> points) {
  Fit f;
  f.name = name;
  f.law = law;
  f.points = std::move(points);
  std::vector<double> x, y, e;
  bool errors = true;
  for (const auto& p : f.points) {
    x.push_back(p.x);
    y.push_back(p.mean);
    e.push_back(p.error);
    errors = errors && p.error > 0.0;
  }
  try {
    if (x.size() < (errors ? 2u : 3u)) throw std::invalid_argument(fmt::format("{} points: too few", x.size()));
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    if (*hi < 1.2 * *lo) throw std::invalid_argument("the points span less than 20% in x");
    f.p = analysis::fitPowerLaw(x, y, errors ? e : std::vector<double>{});
    f.ok = true;
  } catch (const std::invalid_argument& ex) {
    f.why = ex.what();
  }
  return f;
}

#ifdef BOOMING_WITH_RENDER
void plotFits(const fs::path& path, const std::vector<Fit>& fits) {
  std::vector<const Fit*> shown;
  for (const auto& f : fits) {
    if (f.ok) shown.push_back(&f);
  }
  if (shown.empty()) return;
  const int height = 360 * static_cast<int>(shown.size());
  ui::writeFigure(path, 960, height, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    const float h = size.y / static_cast<float>(shown.size());
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const Fit& f = *shown[k];
      double x0 = 1e300, x1 = 0.0, y0 = 1e300, y1 = 0.0;
      for (const auto& p : f.points) {
        x0 = std::min(x0, p.x);
        x1 = std::max(x1, p.x);
        y0 = std::min(y0, p.mean - p.error);
        y1 = std::max(y1, p.mean + p.error);
      }
      const ui::Axis ax{std::pow(10.0, std::floor(std::log10(x0 * 0.8))), std::pow(10.0, std::ceil(std::log10(x1 * 1.25))), true, f.law};
      const ui::Axis ay{std::pow(10.0, std::floor(std::log10(std::max(y0, 1e-300) * 0.8))),
                        std::pow(10.0, std::ceil(std::log10(y1 * 1.25))), true, ""};
      ui::Plot plot(list, ImVec2(10, 10 + h * static_cast<float>(k)), ImVec2(size.x - 20, h - 20), ax, ay,
                    fmt::format("{}: exponent {:.3f} +- {:.3f} ({} points)", f.name, f.p.exponent, f.p.exponentError,
                                f.points.size()));
      std::vector<double> lx, ly;
      for (double x = ax.min; x <= ax.max * 1.0001; x *= std::pow(ax.max / ax.min, 0.01)) {
        lx.push_back(x);
        ly.push_back(f.p.prefactor * std::pow(x, f.p.exponent));
      }
      plot.line(lx, ly, ui::palette::kModel, 2.0f);
      for (const auto& p : f.points) {
        const ImVec2 c = plot.toScreen(p.x, p.mean);
        list->AddCircleFilled(c, 5.0f, ui::palette::kVz);
        if (p.error > 0.0) {
          list->AddLine(plot.toScreen(p.x, p.mean - p.error), plot.toScreen(p.x, p.mean + p.error), ui::palette::kVz, 2.0f);
        }
      }
    }
  });
}
#endif

// Runs every point not done yet (the study's segment runner: local processes, one engine thread each, or the MPI
// ranks under mpirun) and analyses each as it ends; returns the analyses' problems.
std::vector<std::string> runPoints(const SweepOptions& o, const std::vector<scene::SweepRun>& runs, const fs::path& root) {
  std::vector<std::string> problems;
  const auto analyse = [&](std::size_t i) {
    const std::string problem = runAndAnalyse(runs[i].scene, root / runs[i].folder, o.window, false, "sweep: " + runs[i].folder);
    if (!problem.empty()) problems.push_back(runs[i].folder + ": " + problem);
  };
  const std::unique_ptr<study::SegmentRunner> runner = study::makeSegmentRunner(o.jobs, o.force, "sweep");
  std::vector<std::size_t> waiting;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const fs::path dir = root / runs[i].folder;
    if (!o.force && fs::exists(dir / "summary.json") && fs::exists(dir / "analysis.json")) {
      analyse(i);  // done: says so and skips
      continue;
    }
    waiting.push_back(i);
    runner->expect(study::pointCost(runs[i].scene));
  }
  std::map<std::string, std::size_t> byName;
  std::size_t next = 0;
  std::vector<std::string> failures;
  while (true) {
    while (failures.empty() && next < waiting.size() && runner->idleWorker()) {
      const std::size_t i = waiting[next++];
      const fs::path dir = root / runs[i].folder;
      fs::create_directories(dir.parent_path());
      fmt::print("sweep: {} ({} of {})\n", runs[i].folder, i + 1, runs.size());
      if (runner->start(runs[i].folder, runs[i].scene, dir, study::pointCost(runs[i].scene))) byName[runs[i].folder] = i;
      else analyse(i);
    }
    if (!runner->busy()) break;
    const study::SegmentRunner::Finished f = runner->waitOne();
    if (!f.failure.empty()) {
      failures.push_back(f.failure);
      continue;
    }
    analyse(byName.at(f.name));
  }
  if (!failures.empty()) {
    std::string all;
    for (const auto& f : failures) all += "\n  " + f;
    throw std::runtime_error(fmt::format("{} run(s) failed (a rerun continues from their checkpoints):{}", failures.size(), all));
  }
  return problems;
}

// sweep.csv and sweep.h5: a row per run (kColumns); returns how many runs have no analysis.
std::size_t writeTables(const scene::Scene& s, const std::vector<scene::SweepRun>& runs, const std::vector<std::vector<double>>& rows,
                        const fs::path& root) {
  std::string csv = "folder";
  for (const auto& c : kColumns) csv += "," + c;
  csv += "\n";
  std::vector<double> flat;
  std::size_t failed = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    csv += runs[i].folder;
    for (double v : rows[i]) csv += fmt::format(",{:.8g}", v);
    csv += "\n";
    flat.insert(flat.end(), rows[i].begin(), rows[i].end());
    failed += rows[i].back() > 0.5 ? 0 : 1;
  }
  io::writeTextAtomically(root / "sweep.csv", csv);
  const fs::path temporary = root / "sweep.h5.tmp";
  {
    io::h5::File file(temporary, io::h5::Mode::Create);
    io::h5::writeDataset(file.id(), "results", flat, kColumns.size());
    io::h5::writeAttribute(file.id(), "columns", kColumns);
    std::vector<std::string> folders;
    for (const auto& r : runs) folders.push_back(r.folder);
    io::h5::writeAttribute(file.id(), "folders", folders);
    io::h5::writeAttribute(file.id(), "sweep_key", s.sweepKey);
    io::h5::writeAttribute(file.id(), "units", std::string("frequencies sqrt(g/d), amplitudes sqrt(g d), kn mg/d, times sqrt(d/g)"));
    file.close();
  }
  io::renameFile(temporary, root / "sweep.h5");
  return failed;
}

// Power laws: frequency and amplitude against the swept key (when it varies), frequency against nL; fits.json.
std::vector<Fit> writeFits(const scene::Scene& s, const std::vector<std::vector<double>>& rows, const fs::path& root) {
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(kColumns.begin(), kColumns.end(), name) - kColumns.begin());
  };
  std::vector<Fit> fits;
  if (!s.sweepValues.empty()) {
    fits.push_back(fitOf("f_v against " + s.sweepKey, s.sweepKey,
                         group(rows, column("value"), column("value"), column("f_v"), static_cast<std::ptrdiff_t>(column("f_v_error")))));
    fits.push_back(fitOf("amplitude against " + s.sweepKey, s.sweepKey,
                         group(rows, column("value"), column("value"), column("amplitude"), -1)));
  }
  fits.push_back(fitOf("f_v against nL", "nL", group(rows, column("value"), column("layers"), column("f_v"),
                                                      static_cast<std::ptrdiff_t>(column("f_v_error")))));
  io::Json fitList = io::Json::array();
  for (const Fit& f : fits) {
    io::Json j;
    j["name"] = f.name;
    j["points"] = f.points.size();
    if (f.ok) {
      j["exponent"] = io::significant(f.p.exponent, 6);
      j["exponent_error"] = io::significant(f.p.exponentError, 3);
      j["prefactor"] = io::significant(f.p.prefactor, 6);
      j["prefactor_error"] = io::significant(f.p.prefactorError, 3);
      j["chi2_per_dof"] = io::significant(f.p.chi2PerDof, 4);
      fmt::print("fit {}: exponent {:.4f} +- {:.4f} (prefactor {:.4g}, {} points)\n", f.name, f.p.exponent,
                 f.p.exponentError, f.p.prefactor, f.points.size());
    } else {
      j["fitted"] = false;
      j["why"] = f.why;
    }
    fitList.push_back(std::move(j));
  }
  io::Json fitsFile;
  fitsFile["fits"] = std::move(fitList);
  fitsFile["errors"] = "seed ensembles: standard error over seeds; single runs: the peak's own uncertainty "
                       "(frequencies) or none (amplitudes; the fit's errors then come from its residuals)";
  io::writeJsonAtomically(root / "fits.json", fitsFile);
  return fits;
}

}  // namespace

int sweepCommand(const SweepOptions& o) {
  if (study::serveSegmentsIfWorker()) return 0;  // an MPI rank other than 0: it ran what rank 0 sent
  scene::Scene s = scene::loadScene(scene::resolveScenePath(o.scene));
  for (const auto& a : o.overrides) scene::applyOverride(s, a);
  scene::validate(s, "the scene after --set");
  if (s.sweepValues.empty() && s.sweepSeeds.empty()) {
    throw std::invalid_argument("the scene '" + s.name + "' has no [sweep]: give sweep.key and sweep.values (and "
                                "sweep.seeds for error bars), or use booming run");
  }
  const auto runs = scene::expandSweep(s);
  const fs::path root = o.output.empty() ? fs::path("recordings") / s.name : o.output;
  fmt::print("sweep {}: {} runs ({} x {} seeds) into {}\n", s.name, runs.size(), s.sweepValues.empty() ? 1 : s.sweepValues.size(),
             s.sweepSeeds.empty() ? 1 : s.sweepSeeds.size(), root.string());
  for (const auto& p : runPoints(o, runs, root)) fmt::print(stderr, "sweep: the analysis of {}\n", p);
  std::vector<std::vector<double>> rows(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string problem;
    rows[i] = rowOf(runs[i], root / runs[i].folder, problem);
  }
  const std::size_t failed = writeTables(s, runs, rows, root);
  const std::vector<Fit> fits = writeFits(s, rows, root);
#ifdef BOOMING_WITH_RENDER
  plotFits(root / "sweep.png", fits);
#endif
  fmt::print("wrote {}/sweep.csv, sweep.h5, fits.json{} ({} runs, {} without an analysis)\n", root.string(),
#ifdef BOOMING_WITH_RENDER
             ", sweep.png",
#else
             "",
#endif
             runs.size(), failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace booming::app
