// The paper's protocol on a small cell (8 d x 8 d, 600 grains, kn = 2e4): after the pour the fixed base
// covers the floor; at 30 degrees the flow keeps accelerating; at 15 degrees it stops within 50 sqrt(d/g),
// and then its contacts carry its weight (the stress profile's balance).
// The flows start from the state.h5 that the pour and tilt left (a stage started from a saved state).

#include <numbers>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "io/h5md.hpp"
#include "run/runner.hpp"
#include "scene/scene.hpp"

namespace booming {
namespace {

namespace fs = std::filesystem;

scene::Scene smallCell() {
  scene::Scene s;
  s.name = "small-cell";
  s.count = 600;
  s.lx = 8.0;
  s.ly = 8.0;
  s.kn = 2e4;
  s.pourTime = 15.0;
  s.tiltTime = 10.0;
  s.threads = 2;
  s.checkpointInterval = 1000.0;
  return s;
}

class Protocol : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = fs::temp_directory_path() / ("booming-protocol-" + std::to_string(::getpid()));
    fs::remove_all(root);
    // Pour and tilt only: a zero-length run leaves state.h5 at the start of the run stage.
    scene::Scene s = smallCell();
    s.runSteps = 1;
    run::Runner(s, root / "prepared", nullptr).run();
  }
  static void TearDownTestSuite() { fs::remove_all(root); }

  static io::SeriesColumn flow(double theta, double time, const std::string& folder) {
    scene::Scene s = smallCell();
    s.from = scene::StartFrom::State;
    s.file = (root / "prepared" / "state.h5").string();
    s.stage = "run";
    s.theta = theta;
    s.runTime = time;
    s.sampleInterval = 0.5;
    run::Runner(s, root / folder, nullptr).run();
    return io::readSeries(root / folder / "series.h5", "vx_bed");
  }

  static fs::path root;
};

fs::path Protocol::root;

// The largest empty circle among the base grains' centres (periodic in x and y), bounded from above: the
// distance from every node of a grid of spacing h to its nearest centre, maximised, plus h / sqrt(2) (a
// circle's centre is within h / sqrt(2) of a node). Equivalent to the largest Delaunay circumradius.
double largestEmptyCircleBound(const std::vector<Eigen::Vector2d>& centres, double lx, double ly, double h) {
  double worst = 0.0;
  const int nx = static_cast<int>(std::ceil(lx / h));
  const int ny = static_cast<int>(std::ceil(ly / h));
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const Eigen::Vector2d node(i * lx / nx, j * ly / ny);
      double nearest = 1e9;
      for (const auto& c : centres) {
        Eigen::Vector2d d = node - c;
        d.x() -= lx * std::round(d.x() / lx);
        d.y() -= ly * std::round(d.y() / ly);
        nearest = std::min(nearest, d.squaredNorm());
      }
      worst = std::max(worst, std::sqrt(nearest));
    }
  }
  return worst + h / std::sqrt(2.0);
}

TEST_F(Protocol, BaseCoversTheFloor) {
  const io::SavedState state = io::readState(root / "prepared" / "state.h5");
  std::vector<Eigen::Vector2d> base;
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    if (state.particles.fixed[i]) {
      base.emplace_back(state.particles.x[i], state.particles.y[i]);
      // Base grains lie on the floor (gap below 0.01 d).
      EXPECT_LT(state.particles.z[i] - state.particles.radius[i], 0.01);
    }
  }
  ASSERT_GT(base.size(), 30u);
  const double radius = largestEmptyCircleBound(base, state.box.lx, state.box.ly, 0.02);
  EXPECT_LT(radius, 1.0) << base.size() << " base grains";
  RecordProperty("largest_empty_circle_bound", std::to_string(radius));
  std::cout << "base: " << base.size() << " grains, largest empty circle <= " << radius << " d\n";
}

TEST_F(Protocol, FlowAtThirtyDegreesKeepsAccelerating) {
  const io::SeriesColumn vx = flow(30.0, 20.0, "thirty");
  ASSERT_GE(vx.value.size(), 40u);
  // Means over successive 5 sqrt(d/g) windows grow, each by a clear margin.
  std::vector<double> means;
  for (std::size_t k = 0; k + 10 <= vx.value.size(); k += 10) {
    double sum = 0.0;
    for (std::size_t j = k; j < k + 10; ++j) sum += vx.value[j];
    means.push_back(sum / 10.0);
  }
  for (std::size_t k = 1; k < means.size(); ++k) {
    EXPECT_GT(means[k], means[k - 1] * 1.02 + 0.01) << "window " << k;
  }
  std::cout << "30 degrees: mean downslope velocity " << means.front() << " -> " << means.back() << " sqrt(gd)\n";
}

TEST_F(Protocol, FlowAtFifteenDegreesStops) {
  const io::SeriesColumn vx = flow(15.0, 50.0, "fifteen");
  ASSERT_FALSE(vx.value.empty());
  double stopped = -1.0;
  for (std::size_t k = 0; k < vx.value.size(); ++k) {
    if (std::abs(vx.value[k]) < 1e-2 && stopped < 0.0) stopped = vx.time[k] - (vx.time[0] - 0.5);
  }
  EXPECT_GE(stopped, 0.0) << "still flowing after 50 sqrt(d/g): vx = " << vx.value.back();
  EXPECT_LT(std::abs(vx.value.back()), 1e-2);
  std::cout << "15 degrees: mean downslope velocity below 1e-2 after " << stopped << " sqrt(d/g)\n";
}

// A bed at rest on a slope holds itself up by its contacts alone: across every horizontal plane the material
// above presses down with its weight times cos theta and pulls downslope with its weight times sin theta.
// The stopped 15-degree bed's stress profile (the last sample, averaged over 0.5 sqrt(d/g)) against the
// weight of the grains whose centres lie above each height, averaged over each bin, from its final state.
TEST_F(Protocol, StoppedBedCarriesItsWeightThroughItsContacts) {
  if (!fs::exists(root / "fifteen" / "series.h5")) flow(15.0, 50.0, "fifteen");
  const io::SavedState state = io::readState(root / "fifteen" / "state.h5");
  const io::SeriesColumn zz = io::readSeries(root / "fifteen" / "series.h5", "stress_zz_layers");
  const io::SeriesColumn xz = io::readSeries(root / "fifteen" / "series.h5", "stress_xz_layers");
  const std::size_t bins = zz.columns, last = zz.value.size() / bins - 1;
  const double area = state.box.lx * state.box.ly, theta = 15.0 * std::numbers::pi / 180.0;
  double base = 0.0, surface = 0.0;
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    if (state.particles.fixed[i]) base = std::max(base, state.particles.z[i]);
    else surface = std::max(surface, state.particles.z[i]);
  }
  std::size_t checked = 0;
  double worstWeight = 0.0, worstFriction = 0.0;
  for (std::size_t b = 0; b < bins; ++b) {
    const double z0 = static_cast<double>(b), z1 = z0 + 1.0;  // the default layer width is 1 d
    if (z0 < base + 1.0 || z1 > surface - 2.0) continue;
    // The weight above height z, averaged over the bin: each mobile grain above contributes m times the part
    // of the bin below its centre.
    double weight = 0.0;
    for (std::size_t i = 0; i < state.particles.size(); ++i) {
      if (state.particles.fixed[i]) continue;
      weight += state.particles.mass[i] * std::clamp(state.particles.z[i] - z0, 0.0, 1.0);
    }
    weight /= area;
    const double sigmaZz = zz.value[last * bins + b], sigmaXz = xz.value[last * bins + b];
    EXPECT_NEAR(sigmaZz / (weight * std::cos(theta)), 1.0, 0.005) << "bin " << b;
    EXPECT_NEAR(-sigmaXz / sigmaZz, std::tan(theta), 0.003) << "bin " << b;
    worstWeight = std::max(worstWeight, std::abs(sigmaZz / (weight * std::cos(theta)) - 1.0));
    worstFriction = std::max(worstFriction, std::abs(-sigmaXz / sigmaZz - std::tan(theta)));
    ++checked;
  }
  EXPECT_GE(checked, 3u);
  std::cout << "15 degrees at rest: the stress balance in " << checked << " bins: sigma_zz / weight within "
            << worstWeight << " of 1, -sigma_xz / sigma_zz within " << worstFriction << " of tan theta\n";
}

}  // namespace
}  // namespace booming
