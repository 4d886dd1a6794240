#pragma once
// The DEM engine: spheres in a box periodic in x (downslope) and y (across), open in z, under a tilted
// gravity, with LAMMPS gran/hooke/history (or gran/hertz/history) contacts, integrated by velocity Verlet
// for spheres (LAMMPS nve/sphere: half kick, drift, forces from the half-step velocities, half kick).
//
// Units: d, sqrt(d/g), m (units.hpp).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/contact_model.hpp"
#include "core/particles.hpp"

namespace booming::core {

struct Box {
  double lx = 20.0;  // periodic length down the slope (x), d
  double ly = 10.0;  // periodic length across the slope (y), d
  double lz = 0.0;   // periodic length in z, d; 0 (the chute) leaves z open: a floor is a layer of fixed grains
  bool periodicZ() const { return lz > 0.0; }
};

// Gravity of magnitude g for a chute tilted by theta: (sin theta, 0, -cos theta), in units of g.
Eigen::Vector3d chuteGravity(double thetaDegrees);

enum class NeighborMethod {
  VerletList,  // cell-binned half Verlet list with a skin, rebuilt after half-skin displacements
  BruteForce,  // O(N^2) reference, every pair checked every step (tests only)
};

struct EngineConfig {
  ContactParams contact;
  Eigen::Vector3d gravity{0.0, 0.0, -1.0};  // acceleration, g
  double dt = 1e-4;                         // time step, sqrt(d/g)
  double skin = 0.25;                       // Verlet skin, d (the list is exact at any skin; 0.25 measured the fastest)
  int threads = 1;                          // worker threads; results do not depend on it
  NeighborMethod neighbors = NeighborMethod::VerletList;
  // A flat frictionless floor at this height (the pour's floor), d; the grains meet it with the normal law
  // of the contacts (m_eff = the grain's mass, LAMMPS fix wall/gran conventions without friction).
  std::optional<double> floorZ;
  // Keep the energy ledger (energyLedger()): the contacts' dissipation and work per step and gravity's work.
  // Costs a few per cent of a step; the forces and trajectory are bit-identical either way.
  bool energyAudit = false;
};

// Energy held by the contacts' springs, m g d.
struct ContactEnergy {
  double normal = 0.0;
  double tangential = 0.0;  // Hooke contacts only (a scaled tangential spring stores no potential)
};

// Energy exchanged by the contacts in one audited force pass, m g d.
struct ContactWork {
  double normalDamping = 0.0;  // dissipated by the normal dashpots over the step (>= 0)
  double tangential = 0.0;     // work taken from the motion by the tangential forces (springs, sliding, dashpot)
  double maxOverlap = 0.0;     // the deepest overlap, d
};

// The energy balance since the ledger started (construction or resetEnergyLedger()), m g d, all grains:
//   gravity + parameters = (kinetic + normalElastic) - start + normalDamping + tangential + residual.
// Every term is measured directly: gravity's work as m g . dx per step, the dashpots' dissipation and the
// tangential forces' work per contact and step (their springs, the energy lost to sliding and the history
// dropped when contacts open; tangentialElastic is what the Hooke springs hold now), parameters the jumps
// of the stored normal energy when contact parameters change. The residual is the integrator's error.
struct EnergyLedger {
  double start = 0.0;          // kinetic + normal elastic energy when the ledger started
  double kinetic = 0.0;        // translational + rotational, now
  double normalElastic = 0.0;  // normal springs (and the floor), now
  double tangentialElastic = 0.0;  // Hooke tangential springs, now (part of `tangential`)
  double gravity = 0.0;        // work done by gravity
  double parameters = 0.0;     // energy added by changes of the contact law (a kn ramp)
  double normalDamping = 0.0;
  double tangential = 0.0;
  double maxOverlap = 0.0;     // the deepest overlap seen by the last force pass, d
  bool settled = true;         // false while an edit of the grains awaits its force pass (the balance is then open)
  double residual() const { return gravity + parameters - (kinetic + normalElastic - start) - normalDamping - tangential; }
  // The energy that flowed through the grains (not the stock they hold): the scale of the residual.
  double throughput() const {
    return std::abs(gravity) + std::abs(parameters) + normalDamping + std::abs(tangential) + 1e-300;
  }
  // What the residual is judged against: the energy that flowed plus the energy held now (velocity Verlet's
  // bounded O(dt^2) error is relative to the held energy, any drift relative to the flow).
  double scale() const { return throughput() + kinetic + normalElastic; }
};

// The tangential history of one touching pair: the elastic tangential displacement of grain idA relative
// to grain idB (d). The same contact seen from idB has the opposite sign.
struct ContactHistory {
  std::int64_t idA = 0;
  std::int64_t idB = 0;
  std::array<double, 3> shear{0.0, 0.0, 0.0};
};

// One touching pair of the last force computation, as the force pass saw it: grains i and j (indices in the
// particles' current order), their separation x_i - x_j across the periodic image of the contact (d) and the
// contact's whole force on i (normal spring and dashpot, tangential; mg). Positions do not change between a
// step's force pass and its end, so the separation is the current one.
struct ContactForce {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  std::array<double, 3> separation{0.0, 0.0, 0.0};
  std::array<double, 3> force{0.0, 0.0, 0.0};
};

// The Verlet backend's neighbour list as its last rebuild left it (grains in the particles' current order),
// for a checkpoint taken where a run stops: a run restored with it steps exactly as the uninterrupted one,
// where a rebuild would re-sort the grains and change the order of every force sum.
struct NeighbourList {
  std::vector<std::uint32_t> rowStart;  // N + 1: grain i's pairs are the slots [rowStart[i], rowStart[i + 1])
  std::vector<std::uint32_t> partner;   // each slot's second grain j (> i)
  std::vector<std::uint8_t> image;      // each slot's periodic image of j, code (ix + 1) 9 + (iy + 1) 3 + (iz + 1)
  std::vector<float> hold;              // 3 per grain: the positions at the rebuild (the skin criterion's reference), d
  double holdScale = 0.0;               // the largest |coordinate| then, d
  double skin = 0.0;                    // the skin it was built with, d (0: unknown, a file from before 2026-12-22)
};

struct EngineStats {
  std::uint64_t rebuilds = 0;  // neighbour-list builds so far
  std::uint64_t listScans = 0;  // steps that tested the whole list for contacts (the others tested the near list)
  std::size_t pairs = 0;       // pairs in the current neighbour list
  std::size_t contacts = 0;    // pairs touching at the last force computation
  std::size_t bytes = 0;       // heap bytes held by the force backend (lists, history, buffers)
};

// Computes contact forces and torques into the particles' force arrays (contacts plus m g).
class ForceBackend {
 public:
  virtual ~ForceBackend() = default;
  // updateHistory = false is LAMMPS's setup pass: forces from the stored history, which stays unchanged.
  // `audit`: keep what contactWork() needs (an audited step).
  virtual void compute(Particles& particles, const Box& box, const ContactParams& contact,
                       const Eigen::Vector3d& gravity, double dt, bool updateHistory, bool audit) = 0;
  // The energy the last audited pass's contact forces exchanged over one step of length dt. Called after the
  // force pass, before the final half kick: it uses the step's final velocities v_n = v + dt f / 2m (velocity
  // Verlet: the work of the forces of step n is F_n . v_n dt, which makes the discrete balance close to
  // O(dt^2)).
  // `finalVelocity` holds v_n (vx, vy, vz, wx, wy, wz: six arrays of the grains' count, one after another).
  virtual void contactWork(const Particles& particles, const std::vector<double>& finalVelocity, double dt,
                           ContactWork& work) const = 0;
  virtual std::vector<ContactHistory> history(const Particles& particles) const = 0;
  // Every contact of the last force computation (grain pairs; not the pour's floor), into `out` (resized).
  // Empty when no force pass has run since the neighbour list was last dropped.
  virtual void contactForces(const Particles& particles, std::vector<ContactForce>& out) const = 0;
  // Replaces the history (by grain id); the next compute rebuilds the neighbour list.
  virtual void setHistory(const Particles& particles, const std::vector<ContactHistory>& history) = 0;
  virtual EngineStats stats() const = 0;
  // Elastic energy stored in the contacts of the last force computation at the current positions, with the
  // law `contact`: the normal springs, and the tangential springs of Hooke contacts, m g d.
  virtual ContactEnergy elasticEnergy(const Particles& particles, const ContactParams& contact) const = 0;
  // Worker threads from the next computation on (results do not depend on it).
  virtual void setThreads(int /*threads*/) {}
  // Whether elasticEnergy() can be evaluated now (a deferred rebuild may have dropped the contact list).
  virtual bool energyReady() const { return true; }
  // The current neighbour list; none for a backend without one, or while a rebuild is pending.
  virtual std::optional<NeighbourList> neighbourList() const { return std::nullopt; }
  // Takes a list saved by neighbourList() for the same grains in the same order, and the history (by grain id),
  // instead of rebuilding at the next compute. Throws ParameterError when the list does not fit the grains.
  virtual void restoreNeighbourList(const Particles& particles, const Box&, const NeighbourList&,
                                    const std::vector<ContactHistory>& history) {
    setHistory(particles, history);
  }
};

class Engine {
 public:
  // Throws ParameterError on invalid parameters or a box too small for the neighbour search.
  Engine(Particles particles, Box box, EngineConfig config);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // Initial force computation (does not advance the tangential history), done by run() if needed.
  void setup();
  // Advances `steps` time steps.
  void run(std::int64_t steps);
  // The same, calling `observe` after every step with the step's final state (read-only). The final half
  // kick and the next initial half kick then run as two passes, with the same bits as the fused one.
  void run(std::int64_t steps, const std::function<void(const Engine&)>& observe);
  // The same, calling `observe` after every `every`-th step only, counted back from the last (the last step is
  // always observed); the steps in between fuse their passes as run(steps) does. every <= 1: every step.
  void run(std::int64_t steps, std::int64_t every, const std::function<void(const Engine&)>& observe);
  // Makes the next step rebuild (and re-sort) its neighbour list, exactly as a restored checkpoint does.
  void requestRebuild();

  const Particles& particles() const { return m_particles; }
  const Box& box() const { return m_box; }
  const EngineConfig& config() const { return m_config; }
  std::int64_t stepCount() const { return m_step; }
  double time() const { return m_time; }

  // Edits that keep the run consistent (the next step rebuilds lists where needed).
  void setGravity(const Eigen::Vector3d& gravity);
  void setContact(const ContactParams& contact);
  void setTimeStep(double dt);
  void setFloor(std::optional<double> floorZ);
  // Worker threads from the next step on (the results are the same for every count).
  void setThreads(int threads);
  // Gives direct access to the grains; the neighbour list is rebuilt and forces recomputed before the next
  // step. Contact history is kept by grain id.
  Particles& editParticles();

  // Replaces the whole state with a saved one whose force and torque arrays are those of the step it was
  // saved at (a checkpoint): the run then continues exactly as if never stopped, with no setup pass. Without
  // `list` the next step rebuilds the neighbour list (as requestRebuild() makes a running engine do); with
  // the list the engine held when the state was saved (neighbourList()), it continues with that one.
  void restoreState(Particles particles, const std::vector<ContactHistory>& history, std::int64_t step,
                    double time, const NeighbourList* list = nullptr);
  // The neighbour list now (see NeighbourList); none for the reference backend or while a rebuild is pending.
  std::optional<NeighbourList> neighbourList() const;

  std::vector<ContactHistory> history() const;
  // The contacts of the last force pass with their forces (see ContactForce); empty before the first step or
  // right after an edit of the grains, until the next force pass.
  void contactForces(std::vector<ContactForce>& out) const;
  void setHistory(const std::vector<ContactHistory>& history);
  EngineStats stats() const;

  // Sums over all grains (fixed grains have zero velocity), m g d.
  double translationalKineticEnergy() const;
  double rotationalKineticEnergy() const;
  Eigen::Vector3d totalMomentum() const;
  // Elastic energy stored in the contacts at the current positions, m g d.
  double elasticEnergy() const;
  // The energy balance (config().energyAudit; throws std::logic_error otherwise).
  EnergyLedger energyLedger() const;
  // Starts the ledger afresh from the current state.
  void resetEnergyLedger();
  // Continues a saved ledger (its start, gravity, parameters, normalDamping and tangential), after
  // restoreState() from the checkpoint it was saved with: the resumed run's ledger is the uninterrupted one's.
  void restoreEnergyLedger(const EnergyLedger& ledger);

 private:
  void initialIntegrate();
  void finalIntegrate();
  void finalThenInitialIntegrate();
  void computeForces(bool updateHistory);
  // The contacts' (and the floor's) stored energy at the current positions with the law `contact`.
  ContactEnergy storedEnergy(const ContactParams& contact) const;
  double normalEnergy(const ContactParams& contact) const { return storedEnergy(contact).normal; }
  void auditStep();
  void startLedgerIfNeeded();

  Particles m_particles;
  Box m_box;
  EngineConfig m_config;
  std::unique_ptr<ForceBackend> m_backend;
  std::int64_t m_step = 0;
  double m_time = 0.0;
  bool m_forcesCurrent = false;
  EnergyLedger m_ledger;
  bool m_ledgerStarted = false;
  std::optional<double> m_pendingEdit;  // kinetic + normal energy before editParticles()
  struct FloorDashpot {
    std::size_t grain;
    double resistance;  // the floor dashpot's force against the grain's normal motion
  };
  std::vector<FloorDashpot> m_floorDashpot;
  std::vector<double> m_blockPower;
  std::vector<double> m_finalVelocity;  // v_n and w_n of every grain for the audit (six arrays)
};

std::unique_ptr<ForceBackend> makeVerletBackend(double skin, int threads);
std::unique_ptr<ForceBackend> makeBruteForceBackend();

}  // namespace booming::core
