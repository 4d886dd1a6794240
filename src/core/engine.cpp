#include "core/engine.hpp"

#include <cmath>
#include <sstream>

#include "core/contact_laws.hpp"
#include "core/units.hpp"

namespace booming::core {

Eigen::Vector3d chuteGravity(double thetaDegrees) {
  const double theta = thetaDegrees * kPi / 180.0;
  return {std::sin(theta), 0.0, -std::cos(theta)};
}

namespace {

void validateSetup(const Particles& particles, const Box& box, const EngineConfig& config) {
  validate(config.contact);
  if (!(config.dt > 0.0) || !std::isfinite(config.dt)) {
    throw ParameterError("the time step dt must be a positive number");
  }
  if (!(config.skin >= 0.0) || !std::isfinite(config.skin)) {
    throw ParameterError("the neighbour skin must be a non-negative number of grain diameters");
  }
  if (!(box.lx > 0.0) || !(box.ly > 0.0) || !(box.lz >= 0.0)) {
    throw ParameterError("the periodic box lengths lx and ly must be positive (and lz >= 0, 0 for an open z)");
  }
  if (config.threads < 1) {
    throw ParameterError("threads must be at least 1");
  }
  const std::size_t n = particles.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(particles.radius[i] > 0.0) || !(particles.mass[i] > 0.0)) {
      std::ostringstream message;
      message << "grain " << particles.id[i] << " has a non-positive radius or mass";
      throw ParameterError(message.str());
    }
    if (!std::isfinite(particles.x[i]) || !std::isfinite(particles.y[i]) || !std::isfinite(particles.z[i])) {
      std::ostringstream message;
      message << "grain " << particles.id[i] << " has a non-finite position";
      throw ParameterError(message.str());
    }
  }
}

}  // namespace

Engine::Engine(Particles particles, Box box, EngineConfig config)
    : m_particles(std::move(particles)), m_box(box), m_config(std::move(config)) {
  validateSetup(m_particles, m_box, m_config);
  for (std::size_t i = 0; i < m_particles.size(); ++i) {
    if (m_particles.fixed[i]) {
      m_particles.vx[i] = m_particles.vy[i] = m_particles.vz[i] = 0.0;
      m_particles.wx[i] = m_particles.wy[i] = m_particles.wz[i] = 0.0;
    }
  }
  if (m_config.neighbors == NeighborMethod::VerletList) {
    m_backend = makeVerletBackend(m_config.skin, m_config.threads);
  } else {
    m_backend = makeBruteForceBackend();
  }
}

Engine::~Engine() = default;

void Engine::setup() {
  computeForces(false);
  m_forcesCurrent = true;
  if (m_config.energyAudit) {
    const double now = translationalKineticEnergy() + rotationalKineticEnergy() + normalEnergy(m_config.contact);
    if (!m_ledgerStarted) {
      m_ledger = EnergyLedger{};
      m_ledger.start = now;
      m_ledgerStarted = true;
    } else if (m_pendingEdit) {
      // The grains were edited (fixed, removed, moved): the energy that changed counts as put in.
      m_ledger.parameters += now - *m_pendingEdit;
    }
    m_pendingEdit.reset();
  }
}

ContactEnergy Engine::storedEnergy(const ContactParams& contact) const {
  ContactEnergy energy = m_backend->elasticEnergy(m_particles, contact);
  if (m_config.floorZ) {
    const Particles& p = m_particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double overlap = *m_config.floorZ + p.radius[i] - p.z[i];
      if (overlap > 0.0 && !p.fixed[i]) energy.normal += normalElasticEnergy(contact, overlap, p.radius[i]);
    }
  }
  return energy;
}

EnergyLedger Engine::energyLedger() const {
  if (!m_config.energyAudit) throw std::logic_error("the energy ledger needs EngineConfig::energyAudit");
  EnergyLedger l = m_ledger;
  l.settled = !m_pendingEdit && m_forcesCurrent && m_backend->energyReady() && m_ledgerStarted;
  l.kinetic = translationalKineticEnergy() + rotationalKineticEnergy();
  const ContactEnergy held = storedEnergy(m_config.contact);
  l.normalElastic = held.normal;
  l.tangentialElastic = held.tangential;
  return l;
}

void Engine::restoreEnergyLedger(const EnergyLedger& ledger) {
  m_ledger = ledger;
  m_ledgerStarted = m_config.energyAudit;
  m_pendingEdit.reset();
}

void Engine::resetEnergyLedger() {
  m_ledgerStarted = false;
  m_pendingEdit.reset();
  // Without a current contact list (a deferred rebuild) the ledger starts after the next step instead.
  if (m_forcesCurrent && m_config.energyAudit && m_backend->energyReady()) {
    m_ledger = EnergyLedger{};
    m_ledger.start = translationalKineticEnergy() + rotationalKineticEnergy() + normalEnergy(m_config.contact);
    m_ledgerStarted = true;
  }
}

void Engine::computeForces(bool updateHistory) {
  const bool audit = m_config.energyAudit && updateHistory && m_ledgerStarted;
  m_backend->compute(m_particles, m_box, m_config.contact, m_config.gravity, m_config.dt, updateHistory, audit);
  if (audit) m_floorDashpot.clear();
  if (!m_config.floorZ) return;
  const double floor = *m_config.floorZ;
  const ContactParams& c = m_config.contact;
  Particles& p = m_particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double overlap = floor + p.radius[i] - p.z[i];
    if (overlap <= 0.0 || p.fixed[i]) continue;
    // A flat floor is a sphere of infinite radius and mass: R_eff = r_i, m_eff = m_i.
    const double force = normalContactForce(c, overlap, p.vz[i], p.radius[i], p.mass[i]);
    p.fz[i] += force;
    if (audit) m_floorDashpot.push_back({i, normalContactForce(c, overlap, 0.0, p.radius[i], p.mass[i]) - force});
  }
}

void Engine::auditStep() {
  if (!m_config.energyAudit || !m_ledgerStarted) return;
  const Particles& p = m_particles;
  const double halfDt = 0.5 * m_config.dt;
  // The step's final velocities v_n = v + dt f / 2m and w_n (before the final half kick, which makes them),
  // and gravity's power m g . v_n, in fixed blocks of grains summed in order (the same for any thread count).
  const double gx = m_config.gravity.x(), gy = m_config.gravity.y(), gz = m_config.gravity.z();
  constexpr std::int64_t kBlock = 2048;
  const std::int64_t n = static_cast<std::int64_t>(p.size()), blocks = (n + kBlock - 1) / kBlock;
  m_finalVelocity.resize(6 * static_cast<std::size_t>(n));
  m_blockPower.assign(static_cast<std::size_t>(blocks), 0.0);
  double* __restrict ux = m_finalVelocity.data();
  double* __restrict uy = ux + n;
  double* __restrict uz = uy + n;
  double* __restrict ox = uz + n;
  double* __restrict oy = ox + n;
  double* __restrict oz = oy + n;
  double* __restrict sums = m_blockPower.data();
  const double* __restrict mass = p.mass.data();
  const double* __restrict radius = p.radius.data();
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict vz = p.vz.data();
  const double* __restrict wx = p.wx.data();
  const double* __restrict wy = p.wy.data();
  const double* __restrict wz = p.wz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
#pragma omp parallel for schedule(static) num_threads(m_config.threads)
  for (std::int64_t b = 0; b < blocks; ++b) {
    double sum = 0.0;
    const std::int64_t end = std::min(n, (b + 1) * kBlock);
#pragma omp simd reduction(+ : sum)
    for (std::int64_t i = b * kBlock; i < end; ++i) {
      const double h = halfDt / mass[i];
      const double a = h / (kInertiaFactor * radius[i] * radius[i]);
      ux[i] = vx[i] + h * fx[i];
      uy[i] = vy[i] + h * fy[i];
      uz[i] = vz[i] + h * fz[i];
      ox[i] = wx[i] + a * tx[i];
      oy[i] = wy[i] + a * ty[i];
      oz[i] = wz[i] + a * tz[i];
      sum += mass[i] * (gx * ux[i] + gy * uy[i] + gz * uz[i]);
    }
    sums[b] = sum;
  }
  double power = 0.0;
  for (std::int64_t b = 0; b < blocks; ++b) power += sums[b];
  ContactWork work;
  m_backend->contactWork(m_particles, m_finalVelocity, m_config.dt, work);
  for (const FloorDashpot& f : m_floorDashpot) {
    work.normalDamping += f.resistance * uz[f.grain] * m_config.dt;
    work.maxOverlap = std::max(work.maxOverlap, *m_config.floorZ + p.radius[f.grain] - p.z[f.grain]);
  }
  m_ledger.gravity += power * m_config.dt;
  m_ledger.normalDamping += work.normalDamping;
  m_ledger.tangential += work.tangential;
  m_ledger.maxOverlap = work.maxOverlap;
}

void Engine::run(std::int64_t steps) {
  if (!m_forcesCurrent) {
    setup();
  }
  if (steps <= 0) return;
  if (m_config.energyAudit && !m_ledgerStarted) {
    const std::int64_t before = m_step;
    startLedgerIfNeeded();
    steps -= m_step - before;
    if (steps == 0) return;
  }
  initialIntegrate();
  for (std::int64_t s = 0; s < steps; ++s) {
    computeForces(true);
    auditStep();
    if (s + 1 < steps) {
      finalThenInitialIntegrate();  // this step's final half kick and the next step's first half
    } else {
      finalIntegrate();
    }
    ++m_step;
    m_time += m_config.dt;
  }
}

void Engine::run(std::int64_t steps, const std::function<void(const Engine&)>& observe) {
  if (!m_forcesCurrent) {
    setup();
  }
  if (steps > 0 && m_config.energyAudit && !m_ledgerStarted) {
    const std::int64_t before = m_step;
    startLedgerIfNeeded();
    if (m_step != before) {
      observe(*this);
      --steps;
    }
  }
  for (std::int64_t s = 0; s < steps; ++s) {
    initialIntegrate();
    computeForces(true);
    auditStep();
    finalIntegrate();
    ++m_step;
    m_time += m_config.dt;
    observe(*this);
  }
}

void Engine::run(std::int64_t steps, std::int64_t every, const std::function<void(const Engine&)>& observe) {
  if (every <= 1) {
    run(steps, observe);
    return;
  }
  // The observed steps are the last and every `every`-th before it: a first block of steps % every (or every).
  std::int64_t block = steps % every == 0 ? every : steps % every;
  for (std::int64_t done = 0; done < steps; done += block, block = every) {
    run(block);
    observe(*this);
  }
}

void Engine::requestRebuild() { m_backend->setHistory(m_particles, m_backend->history(m_particles)); }

namespace {

// The velocity Verlet updates of LAMMPS fix nve/sphere: initial_integrate = half kick + drift,
// final_integrate = half kick. Between two steps of one run the final half kick of a step and the initial
// half kick and drift of the next use the same forces, so they run in one pass over memory
// (KickKickDrift) with the same floating-point operations in the same order: the results are
// bit-identical to two passes. Fixed grains never move: they carry zero velocity (set in the Engine
// constructor) and zero force and torque (set by every backend), so the same branch-free update leaves
// them exactly where they are.
enum class Update { Kick, KickDrift, KickKickDrift };

template <Update Mode>
void halfKick(Particles& p, double dt, int threads) {
  const double dtf = 0.5 * dt;
  const double dtfRotate = dtf / kInertiaFactor;
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict z = p.z.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict mass = p.mass.data();
  const double* __restrict radius = p.radius.data();
#pragma omp parallel for simd schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    const double dtfm = dtf / mass[i];
    double ux = vx[i] + dtfm * fx[i];
    double uy = vy[i] + dtfm * fy[i];
    double uz = vz[i] + dtfm * fz[i];
    if constexpr (Mode == Update::KickKickDrift) {
      ux += dtfm * fx[i];
      uy += dtfm * fy[i];
      uz += dtfm * fz[i];
    }
    vx[i] = ux;
    vy[i] = uy;
    vz[i] = uz;
    if constexpr (Mode != Update::Kick) {
      x[i] += dt * ux;
      y[i] += dt * uy;
      z[i] += dt * uz;
    }
    const double dtiRotate = dtfRotate / (radius[i] * radius[i] * mass[i]);
    double ox = wx[i] + dtiRotate * tx[i];
    double oy = wy[i] + dtiRotate * ty[i];
    double oz = wz[i] + dtiRotate * tz[i];
    if constexpr (Mode == Update::KickKickDrift) {
      ox += dtiRotate * tx[i];
      oy += dtiRotate * ty[i];
      oz += dtiRotate * tz[i];
    }
    wx[i] = ox;
    wy[i] = oy;
    wz[i] = oz;
  }
}

}  // namespace

void Engine::initialIntegrate() { halfKick<Update::KickDrift>(m_particles, m_config.dt, m_config.threads); }

void Engine::finalIntegrate() { halfKick<Update::Kick>(m_particles, m_config.dt, m_config.threads); }

void Engine::finalThenInitialIntegrate() {
  halfKick<Update::KickKickDrift>(m_particles, m_config.dt, m_config.threads);
}

void Engine::setThreads(int threads) {
  if (threads < 1) throw ParameterError("threads must be at least 1");
  m_config.threads = threads;
  m_backend->setThreads(threads);
}

void Engine::setFloor(std::optional<double> floorZ) {
  if (floorZ == m_config.floorZ) return;
  const double before = m_config.energyAudit && m_ledgerStarted ? normalEnergy(m_config.contact) : 0.0;
  m_config.floorZ = floorZ;
  if (m_config.energyAudit && m_ledgerStarted) m_ledger.parameters += normalEnergy(m_config.contact) - before;
  m_forcesCurrent = false;
}

void Engine::setGravity(const Eigen::Vector3d& gravity) {
  if (gravity == m_config.gravity) return;  // keep the current forces (a resumed run stays bit-identical)
  m_config.gravity = gravity;
  m_forcesCurrent = false;
}

void Engine::setContact(const ContactParams& contact) {
  validate(contact);
  const ContactParams& c = m_config.contact;
  if (contact.law == c.law && contact.kn == c.kn && contact.kt == c.kt && contact.gammaN == c.gammaN &&
      contact.gammaT == c.gammaT && contact.mu == c.mu && contact.softKn == c.softKn &&
      contact.softOverlap == c.softOverlap && contact.softGammaN == c.softGammaN) {
    return;
  }
  if (m_config.energyAudit && m_ledgerStarted) {
    // The stored normal energy jumps with the law (a kn ramp): energy put in by the change.
    m_ledger.parameters += normalEnergy(contact) - normalEnergy(m_config.contact);
  }
  m_config.contact = contact;
  m_forcesCurrent = false;
}

void Engine::setTimeStep(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw ParameterError("the time step dt must be a positive number");
  }
  m_config.dt = dt;
}

Particles& Engine::editParticles() {
  if (m_config.energyAudit && m_ledgerStarted && !m_pendingEdit) {
    m_pendingEdit = translationalKineticEnergy() + rotationalKineticEnergy() + normalEnergy(m_config.contact);
  }
  // Keep the history by grain id across whatever the caller does to the arrays.
  m_backend->setHistory(m_particles, m_backend->history(m_particles));
  m_forcesCurrent = false;
  return m_particles;
}

void Engine::restoreState(Particles particles, const std::vector<ContactHistory>& history, std::int64_t step,
                          double time, const NeighbourList* list) {
  validateSetup(particles, m_box, m_config);
  m_particles = std::move(particles);
  if (list) {
    m_backend->restoreNeighbourList(m_particles, m_box, *list, history);
  } else {
    m_backend->setHistory(m_particles, history);
  }
  m_step = step;
  m_time = time;
  m_forcesCurrent = true;
  // The ledger restarts one step after a restore (the neighbour list, hence the stored energy, is rebuilt
  // by that step's force pass; the saved forces are kept bit for bit).
  m_ledgerStarted = false;
  m_pendingEdit.reset();
}

void Engine::startLedgerIfNeeded() {
  if (!m_config.energyAudit || m_ledgerStarted || !m_forcesCurrent) return;
  if (m_backend->energyReady()) {
    resetEnergyLedger();
    return;
  }
  initialIntegrate();
  computeForces(true);
  finalIntegrate();
  ++m_step;
  m_time += m_config.dt;
  resetEnergyLedger();
}

std::vector<ContactHistory> Engine::history() const { return m_backend->history(m_particles); }

std::optional<NeighbourList> Engine::neighbourList() const { return m_backend->neighbourList(); }

void Engine::contactForces(std::vector<ContactForce>& out) const {
  out.clear();
  if (m_forcesCurrent) m_backend->contactForces(m_particles, out);
}

void Engine::setHistory(const std::vector<ContactHistory>& history) {
  m_backend->setHistory(m_particles, history);
  m_forcesCurrent = false;
}

EngineStats Engine::stats() const { return m_backend->stats(); }

double Engine::elasticEnergy() const {
  const ContactEnergy held = storedEnergy(m_config.contact);
  return held.normal + held.tangential;
}

double Engine::translationalKineticEnergy() const {
  const Particles& p = m_particles;
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sum += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  }
  return sum;
}

double Engine::rotationalKineticEnergy() const {
  const Particles& p = m_particles;
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double inertia = kInertiaFactor * p.mass[i] * p.radius[i] * p.radius[i];
    sum += 0.5 * inertia * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  }
  return sum;
}

Eigen::Vector3d Engine::totalMomentum() const {
  const Particles& p = m_particles;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    sum += p.mass[i] * Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]);
  }
  return sum;
}

}  // namespace booming::core
