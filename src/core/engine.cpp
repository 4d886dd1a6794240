#include "core/engine.hpp"

#include <cmath>
#include <sstream>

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
}

void Engine::computeForces(bool updateHistory) {
  m_backend->compute(m_particles, m_box, m_config.contact, m_config.gravity, m_config.dt, updateHistory);
  if (!m_config.floorZ) return;
  const double floor = *m_config.floorZ;
  const ContactParams& c = m_config.contact;
  Particles& p = m_particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double overlap = floor + p.radius[i] - p.z[i];
    if (overlap <= 0.0 || p.fixed[i]) continue;
    // A flat floor is a sphere of infinite radius and mass: R_eff = r_i, m_eff = m_i.
    p.fz[i] += normalContactForce(c, overlap, p.vz[i], p.radius[i], p.mass[i]);
  }
}

void Engine::run(std::int64_t steps) {
  if (!m_forcesCurrent) {
    setup();
  }
  if (steps <= 0) return;
  initialIntegrate();
  for (std::int64_t s = 0; s < steps; ++s) {
    computeForces(true);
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
  for (std::int64_t s = 0; s < steps; ++s) {
    initialIntegrate();
    computeForces(true);
    finalIntegrate();
    ++m_step;
    m_time += m_config.dt;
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
  m_config.floorZ = floorZ;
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
  // Keep the history by grain id across whatever the caller does to the arrays.
  m_backend->setHistory(m_particles, m_backend->history(m_particles));
  m_forcesCurrent = false;
  return m_particles;
}

void Engine::restoreState(Particles particles, const std::vector<ContactHistory>& history, std::int64_t step,
                          double time) {
  validateSetup(particles, m_box, m_config);
  m_particles = std::move(particles);
  m_backend->setHistory(m_particles, history);
  m_step = step;
  m_time = time;
  m_forcesCurrent = true;
}

std::vector<ContactHistory> Engine::history() const { return m_backend->history(m_particles); }

void Engine::setHistory(const std::vector<ContactHistory>& history) {
  m_backend->setHistory(m_particles, history);
  m_forcesCurrent = false;
}

EngineStats Engine::stats() const { return m_backend->stats(); }

double Engine::elasticEnergy() const {
  double energy = m_backend->elasticEnergy(m_particles, m_config.contact);
  if (m_config.floorZ) {
    const Particles& p = m_particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double overlap = *m_config.floorZ + p.radius[i] - p.z[i];
      if (overlap <= 0.0 || p.fixed[i]) continue;
      energy += normalElasticEnergy(m_config.contact, overlap, p.radius[i]);
    }
  }
  return energy;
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
