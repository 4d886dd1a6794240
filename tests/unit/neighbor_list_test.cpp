// The fast backend (cell-binned Verlet list, compact contacts, vectorised kernel) against the plain
// O(N^2) reference on random dense periodic packings: forces, torques and history, step after step,
// across periodic images and through neighbour rebuilds.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "core/engine.hpp"
#include "core/packing.hpp"

using namespace booming::core;

namespace {

// A dense periodic packing made polydisperse (sigma = 0.2), with some fixed grains, random spins.
Particles randomPacking(std::uint64_t seed, Box& box, double fixedFraction) {
  Particles p = makeDensePeriodicPacking(7, 0.97, 0.12, 0.6, seed, box);
  std::mt19937_64 rng(seed + 17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = 0.85 + 0.3 * unit(rng);
    p.radius[i] = d / 2.0;
    p.mass[i] = d * d * d;
    if (unit(rng) < fixedFraction) {
      p.fixed[i] = 1;
    }
  }
  return p;
}

std::map<std::int64_t, std::size_t> indexById(const Particles& p) {
  std::map<std::int64_t, std::size_t> out;
  for (std::size_t i = 0; i < p.size(); ++i) out[p.id[i]] = i;
  return out;
}

// Scale of the check for each grain: the sum over its contacts of the normal force magnitudes, spring plus
// dashpot, kn delta + m_eff gamma_n |v_n| (with the end-of-step velocities), by id, from an O(N^2)
// minimum-image search written here.
std::map<std::int64_t, double> contactForceScale(const Particles& p, const Box& box, const ContactParams& contact) {
  std::map<std::int64_t, double> scale;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (p.fixed[i] && p.fixed[j]) continue;
      double d[3] = {p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
      const double l[3] = {box.lx, box.ly, box.lz};
      for (int k = 0; k < 3; ++k) d[k] -= l[k] * std::round(d[k] / l[k]);
      const double overlap = p.radius[i] + p.radius[j] - std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (overlap > 0) {
        const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double vn = ((p.vx[i] - p.vx[j]) * d[0] + (p.vy[i] - p.vy[j]) * d[1] + (p.vz[i] - p.vz[j]) * d[2]) / r;
        double meff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
        if (p.fixed[i]) meff = p.mass[j];
        if (p.fixed[j]) meff = p.mass[i];
        const double magnitude = contact.kn * overlap + meff * contact.gammaN * std::fabs(vn);
        scale[p.id[i]] += magnitude;
        scale[p.id[j]] += magnitude;
      }
    }
  }
  return scale;
}

struct Comparison {
  double force = 0.0;
  double torque = 0.0;
  double velocity = 0.0;
};

Comparison compare(const Engine& fast, const Engine& reference) {
  Comparison worst;
  const auto fastIndex = indexById(fast.particles());
  const Particles& r = reference.particles();
  const Particles& f = fast.particles();
  const auto scales = contactForceScale(r, reference.box(), reference.config().contact);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const std::size_t k = fastIndex.at(r.id[i]);
    const auto found = scales.find(r.id[i]);
    if (found == scales.end()) {
      // No contact: both must give exactly gravity (or zero for a fixed grain).
      EXPECT_EQ(f.fx[k], r.fx[i]);
      EXPECT_EQ(f.fz[k], r.fz[i]);
      EXPECT_EQ(f.tx[k], r.tx[i]);
      continue;
    }
    const double scale = found->second;
    const double df = std::hypot(f.fx[k] - r.fx[i], f.fy[k] - r.fy[i], f.fz[k] - r.fz[i]) / scale;
    const double dt = std::hypot(f.tx[k] - r.tx[i], f.ty[k] - r.ty[i], f.tz[k] - r.tz[i]) / (scale * r.radius[i]);
    const double dv = std::hypot(f.vx[k] - r.vx[i], f.vy[k] - r.vy[i], f.vz[k] - r.vz[i]);
    worst.force = std::max(worst.force, df);
    worst.torque = std::max(worst.torque, dt);
    worst.velocity = std::max(worst.velocity, dv);
  }
  return worst;
}

EngineConfig frictionalConfig(NeighborMethod method, double skin) {
  EngineConfig config;
  config.contact = paperContact(2e4, 0.7, 0.5);
  config.contact.gammaT = 3.0;  // exercise the tangential dashpot too
  config.gravity = Eigen::Vector3d(0.3, -0.1, -1.0);
  config.dt = chooseTimeStep(config.contact, 0.6).dt;
  config.skin = skin;
  config.neighbors = method;
  config.threads = 2;
  return config;
}

}  // namespace

// Skin 0.05 (near gap 0.01) and 0.25 (the default: near gap 0.02, the near list scanned alone between its
// rescans): the same contacts as the O(N^2) search at every step.
TEST(NeighborList, VerletForcesEqualBruteForceAcrossImagesAndRebuildsWithHistory) {
  for (const double skin : {0.05, 0.25})
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("skin " + std::to_string(skin));
    Box box;
    const Particles start = randomPacking(seed, box, 0.1);
    Engine fast(start, box, frictionalConfig(NeighborMethod::VerletList, skin));
    Engine reference(start, box, frictionalConfig(NeighborMethod::BruteForce, skin));
    fast.setup();
    reference.setup();
    double worstForce = compare(fast, reference).force;
    std::size_t touching = 0;
    for (int s = 0; s < 300; ++s) {
      // Both advance one step from the same state (the reference is re-synchronised to the fast engine,
      // history included), so round-off cannot accumulate into chaotic divergence.
      reference.restoreState(fast.particles(), fast.history(), fast.stepCount(), fast.time());
      fast.run(1);
      reference.run(1);
      const Comparison c = compare(fast, reference);
      worstForce = std::max(worstForce, c.force);
      EXPECT_LT(c.force, 1e-12) << "seed " << seed << " step " << s;
      EXPECT_LT(c.torque, 1e-12) << "seed " << seed << " step " << s;
      EXPECT_LT(c.velocity, 1e-12) << "seed " << seed << " step " << s;
      touching = std::max(touching, fast.stats().contacts);
      ASSERT_EQ(fast.stats().contacts, reference.stats().contacts) << "seed " << seed << " step " << s;
    }
    // The test is meaningful only if the list was rebuilt (history carried) and grains touched across
    // the periodic faces.
    EXPECT_GE(fast.stats().rebuilds, skin < 0.1 ? 3u : 1u) << "seed " << seed;
    // ... and that the near list was both rescanned without a rebuild and scanned alone.
    EXPECT_GT(fast.stats().listScans, fast.stats().rebuilds) << "seed " << seed;
    EXPECT_LT(fast.stats().listScans, 250u) << "seed " << seed;
    EXPECT_GT(touching, start.size()) << "seed " << seed;
    // History agrees pair by pair.
    std::map<std::pair<std::int64_t, std::int64_t>, std::array<double, 3>> refHistory;
    for (const auto& h : reference.history()) refHistory[{h.idA, h.idB}] = h.shear;
    std::size_t nonzero = 0;
    for (const auto& h : fast.history()) {
      const bool ordered = h.idA < h.idB;
      const auto key = ordered ? std::make_pair(h.idA, h.idB) : std::make_pair(h.idB, h.idA);
      ASSERT_TRUE(refHistory.count(key)) << h.idA << "-" << h.idB;
      const auto& r = refHistory[key];
      const double sign = ordered ? 1.0 : -1.0;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(h.shear[k], sign * r[k], 1e-12);
      }
      nonzero += (h.shear[0] != 0.0 || h.shear[1] != 0.0 || h.shear[2] != 0.0);
    }
    EXPECT_GT(nonzero, 0u);
    EXPECT_EQ(fast.history().size(), refHistory.size());
    EXPECT_LT(worstForce, 1e-12);
  }
}

// The contacts each backend reports (for the stress) are the forces it applied: per grain they sum to the
// force less gravity, and the two backends list the same pairs with the same separation and force.
TEST(NeighborList, ReportedContactForcesAreTheAppliedOnesInBothBackends) {
  Box box;
  const Particles start = randomPacking(4, box, 0.1);
  Engine fast(start, box, frictionalConfig(NeighborMethod::VerletList, 0.05));
  Engine reference(start, box, frictionalConfig(NeighborMethod::BruteForce, 0.05));
  fast.run(40);
  reference.restoreState(fast.particles(), fast.history(), fast.stepCount(), fast.time());
  fast.run(1);
  reference.run(1);
  std::map<std::pair<std::int64_t, std::int64_t>, ContactForce> byPair;
  for (Engine* e : {&fast, &reference}) {
    std::vector<ContactForce> contacts;
    e->contactForces(contacts);
    ASSERT_EQ(contacts.size(), e->stats().contacts);
    const Particles& p = e->particles();
    std::vector<Eigen::Vector3d> sum(p.size(), Eigen::Vector3d::Zero());
    for (const auto& c : contacts) {
      const Eigen::Vector3d f(c.force[0], c.force[1], c.force[2]);
      sum[c.i] += f;
      sum[c.j] -= f;
      // The separation is x_i - x_j of a touching pair.
      const Eigen::Vector3d d(c.separation[0], c.separation[1], c.separation[2]);
      EXPECT_LT(d.norm(), p.radius[c.i] + p.radius[c.j]);
      const auto key = std::make_pair(p.id[c.i], p.id[c.j]);
      if (e == &fast) {
        byPair[key] = c;
      } else {
        const auto swapped = std::make_pair(key.second, key.first);
        const bool same = byPair.count(key) > 0;
        ASSERT_TRUE(same || byPair.count(swapped)) << key.first << "-" << key.second;
        const ContactForce& other = same ? byPair[key] : byPair[swapped];
        const double sign = same ? 1.0 : -1.0;
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(c.separation[k], sign * other.separation[k], 1e-12);
          EXPECT_NEAR(c.force[k], sign * other.force[k], 1e-13 * e->config().contact.kn);  // round-off of kn d
        }
      }
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.fixed[i]) continue;
      const Eigen::Vector3d applied = Eigen::Vector3d(p.fx[i], p.fy[i], p.fz[i]) - p.mass[i] * e->config().gravity;
      EXPECT_LT((applied - sum[i]).norm(), 1e-12 * e->config().contact.kn) << "grain " << i;
    }
  }
  EXPECT_GT(byPair.size(), start.size() / 2);
}

TEST(NeighborList, VerletForcesEqualBruteForceForTheNonlinearLaws) {
  // The vectorised kernel's Hertz and soft-layer branches against the reference backend's shared law.
  for (NormalLaw law : {NormalLaw::Hertz, NormalLaw::SoftHertz}) {
    Box box;
    const Particles start = randomPacking(4, box, 0.1);
    const auto configFor = [&](NeighborMethod method) {
      EngineConfig config = frictionalConfig(method, 0.05);
      config.contact.law = law;
      config.contact.kn = 4e5;
      config.contact.kt = 2.0 / 7.0 * config.contact.kn;
      config.contact.gammaN = 40.0;
      config.contact.softKn = 2e3;
      config.contact.softOverlap = 0.005;
      config.contact.softGammaN = 5.0;
      config.dt = chooseTimeStep(config.contact, 0.6, std::nullopt, 50.0, 0.42).dt;
      return config;
    };
    Engine fast(start, box, configFor(NeighborMethod::VerletList));
    Engine reference(start, box, configFor(NeighborMethod::BruteForce));
    fast.setup();
    reference.setup();
    for (int s = 0; s < 200; ++s) {
      reference.restoreState(fast.particles(), fast.history(), fast.stepCount(), fast.time());
      fast.run(1);
      reference.run(1);
      const Comparison c = compare(fast, reference);
      ASSERT_LT(c.force, 1e-12) << "law " << static_cast<int>(law) << " step " << s;
      ASSERT_LT(c.torque, 1e-12) << "law " << static_cast<int>(law) << " step " << s;
      ASSERT_EQ(fast.stats().contacts, reference.stats().contacts);
    }
    EXPECT_GT(fast.stats().contacts, start.size() / 2);
    EXPECT_NEAR(fast.elasticEnergy(), reference.elasticEnergy(), 1e-12 * std::max(1.0, reference.elasticEnergy()));
  }
}

TEST(NeighborList, EnergyLedgersOfBothBackendsAgree) {
  // The ledger's contact terms computed by the vectorised kernel and by the reference backend, and closing.
  Box box;
  const Particles start = randomPacking(5, box, 0.1);
  EngineConfig a = frictionalConfig(NeighborMethod::VerletList, 0.05);
  a.energyAudit = true;
  EngineConfig b = a;
  b.neighbors = NeighborMethod::BruteForce;
  Engine fast(start, box, a);
  Engine reference(start, box, b);
  fast.run(300);
  reference.run(300);
  const EnergyLedger lf = fast.energyLedger(), lr = reference.energyLedger();
  EXPECT_GT(lf.normalDamping, 0.0);
  EXPECT_GT(lf.tangential, 0.0);
  EXPECT_NEAR(lf.normalDamping, lr.normalDamping, 1e-9 * lr.normalDamping);
  EXPECT_NEAR(lf.tangential, lr.tangential, 1e-9 * std::abs(lr.tangential));
  EXPECT_NEAR(lf.gravity, lr.gravity, 1e-9 * std::abs(lr.gravity));
  EXPECT_NEAR(lf.normalElastic, lr.normalElastic, 1e-9 * lr.normalElastic + 1e-12);
  EXPECT_LT(std::abs(lf.residual()), 1e-3 * lf.throughput());
}

TEST(NeighborList, PeriodicImagesTouchAcrossEveryFace) {
  // Two grains on opposite faces of the box, overlapping only through the periodic image.
  for (int axis = 0; axis < 3; ++axis) {
    Box box{6.0, 6.0, 6.0};
    Particles p;
    double a[3] = {3.0, 3.0, 3.0};
    double b[3] = {3.0, 3.0, 3.0};
    a[axis] = 0.05;
    b[axis] = 5.15;  // image distance 0.9 < 1
    p.add(1, a[0], a[1], a[2], 0.5, 1.0, false);
    p.add(2, b[0], b[1], b[2], 0.5, 1.0, false);
    EngineConfig config;
    config.contact = paperContact(2e4);
    config.gravity.setZero();
    config.dt = 1e-4;
    Engine engine(p, box, config);
    engine.setup();
    const Particles& q = engine.particles();
    const std::size_t first = q.id[0] == 1 ? 0 : 1;
    const double f[3] = {q.fx[first], q.fy[first], q.fz[first]};
    // Grain 1 is pushed towards +axis: its partner's image sits just below it, at 5.15 - 6 = -0.85.
    EXPECT_NEAR(f[axis], 2e4 * 0.1, 1e-8) << "axis " << axis;
    EXPECT_EQ(engine.stats().contacts, 1u);
  }
}

TEST(NeighborList, NoForceOutsideContactAndEqualOppositePairForces) {
  Box box{5.0, 5.0, 5.0};
  Particles p;
  p.add(1, 1.0, 1.0, 1.0, 0.5, 1.0, false);
  p.add(2, 2.0000001, 1.0, 1.0, 0.5, 1.0, false);  // a gap of 1e-7 d
  p.vx[0] = 1.0;
  EngineConfig config;
  config.contact = paperContact(2e5);
  config.gravity.setZero();
  config.dt = 1e-6;
  Engine engine(p, box, config);
  engine.setup();
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(engine.particles().fx[i], 0.0);
  }
  engine.run(20);  // now overlapping by ~1e-5 d
  const Particles& q = engine.particles();
  ASSERT_GT(std::fabs(q.fx[0]), 0.0);
  EXPECT_EQ(q.fx[0], -q.fx[1]);
  EXPECT_EQ(q.fy[0], -q.fy[1]);
  EXPECT_EQ(q.fz[0], -q.fz[1]);
}

TEST(NeighborList, ResultsAreIdenticalForOneAndTwoThreadsAndRepeatable) {
  Box box;
  const Particles start = randomPacking(7, box, 0.05);
  auto runWith = [&](int threads) {
    EngineConfig config = frictionalConfig(NeighborMethod::VerletList, 0.1);
    config.threads = threads;
    Engine engine(start, box, config);
    engine.run(400);
    return engine.particles();
  };
  const Particles a = runWith(2);
  const Particles b = runWith(2);
  const Particles c = runWith(1);
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]);
    EXPECT_EQ(a.x[i], b.x[i]);
    EXPECT_EQ(a.vx[i], b.vx[i]);
    EXPECT_EQ(a.wz[i], b.wz[i]);
    ASSERT_EQ(a.id[i], c.id[i]);
    EXPECT_EQ(a.x[i], c.x[i]);
    EXPECT_EQ(a.vz[i], c.vz[i]);
    EXPECT_EQ(a.wy[i], c.wy[i]);
  }
}

TEST(NeighborList, RejectsABoxSmallerThanThreeCutoffs) {
  Box box{2.5, 10.0, 0.0};
  Particles p;
  p.add(1, 1.0, 1.0, 1.0, 0.5, 1.0, false);
  EngineConfig config;
  config.contact = paperContact(2e4);
  config.dt = 1e-4;
  Engine engine(p, box, config);
  try {
    engine.setup();
    FAIL() << "a 2.5 d box was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("enlarge the box"), std::string::npos) << e.what();
  }
}

// A state saved between two chunks with the engine's neighbour list, and restored with it into a new engine,
// continues bit for bit as the engine that never stopped (with an energy audit on); restored without it, the
// new engine rebuilds and re-sorts, which changes the order of the force sums (so the comparison would see
// a lost list).
TEST(NeighborList, StateRestoredWithItsListContinuesBitForBit) {
  Box box;
  const Particles start = randomPacking(11, box, 0.05);
  EngineConfig config = frictionalConfig(NeighborMethod::VerletList, 0.1);
  config.energyAudit = true;
  Engine through(start, box, config);
  through.run(237);
  const std::optional<NeighbourList> list = through.neighbourList();
  ASSERT_TRUE(list.has_value());
  const Particles saved = through.particles();
  const auto history = through.history();
  const EnergyLedger ledger = through.energyLedger();
  const std::int64_t step = through.stepCount();
  const double time = through.time();
  through.run(500);

  auto resumed = [&](bool withList) {
    Engine e(saved, box, config);
    e.restoreState(saved, history, step, time, withList ? &*list : nullptr);
    e.restoreEnergyLedger(ledger);
    e.run(500);
    return e.particles();
  };
  const Particles exact = resumed(true);
  const Particles rebuilt = resumed(false);
  ASSERT_EQ(exact.size(), through.particles().size());
  bool rebuiltDiffers = false;
  std::map<std::int64_t, std::size_t> rebuiltIndex;
  for (std::size_t i = 0; i < rebuilt.size(); ++i) rebuiltIndex[rebuilt.id[i]] = i;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const Particles& p = through.particles();
    ASSERT_EQ(exact.id[i], p.id[i]);
    ASSERT_EQ(exact.x[i], p.x[i]);
    ASSERT_EQ(exact.vz[i], p.vz[i]);
    ASSERT_EQ(exact.wx[i], p.wx[i]);
    ASSERT_EQ(exact.fy[i], p.fy[i]);
    const std::size_t k = rebuiltIndex.at(p.id[i]);
    rebuiltDiffers = rebuiltDiffers || rebuilt.vz[k] != p.vz[i] || rebuilt.x[k] != p.x[i];
  }
  EXPECT_TRUE(rebuiltDiffers) << "a rebuild at the restore left every bit unchanged: this test cannot see a lost list";

  NeighbourList bad = *list;
  bad.partner.front() = static_cast<std::uint32_t>(saved.size());
  Engine e(saved, box, config);
  EXPECT_THROW(e.restoreState(saved, history, step, time, &bad), ParameterError);
}

// A list built at another skin (or a file's list of unknown skin, 0) need not hold every pair the engine's
// skin criterion assumes it holds: it is not restored, the next step rebuilds, exactly as without a list.
TEST(NeighborList, AListOfAnotherSkinIsRebuiltNotRestored) {
  Box box;
  const Particles start = randomPacking(12, box, 0.05);
  Engine through(start, box, frictionalConfig(NeighborMethod::VerletList, 0.1));
  through.run(150);
  std::optional<NeighbourList> list = through.neighbourList();
  ASSERT_TRUE(list.has_value());
  EXPECT_EQ(list->skin, 0.1);
  const EngineConfig wider = frictionalConfig(NeighborMethod::VerletList, 0.25);
  auto resumed = [&](const NeighbourList* restoredList) {
    Engine e(through.particles(), box, wider);
    e.restoreState(through.particles(), through.history(), through.stepCount(), through.time(), restoredList);
    e.run(200);
    return e.particles();
  };
  const Particles rebuilt = resumed(nullptr);
  for (const double skin : {0.1, 0.0}) {
    list->skin = skin;
    const Particles offered = resumed(&*list);
    ASSERT_EQ(offered.size(), rebuilt.size());
    for (std::size_t i = 0; i < rebuilt.size(); ++i) {
      ASSERT_EQ(offered.id[i], rebuilt.id[i]) << "skin " << skin;
      ASSERT_EQ(offered.x[i], rebuilt.x[i]) << "skin " << skin;
      ASSERT_EQ(offered.vz[i], rebuilt.vz[i]) << "skin " << skin;
    }
  }
}
