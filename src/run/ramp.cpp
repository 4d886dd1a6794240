#include "run/ramp.hpp"

#include <algorithm>
#include <cmath>

#include "core/observables.hpp"

namespace booming::run {

double RampPlan::knOf(std::int64_t part) const {
  return from * std::pow(to / from, static_cast<double>(part + 1) / static_cast<double>(parts));
}

RampPlan planRamp(double from, double to, double time, double longest) {
  RampPlan plan;
  plan.from = from;
  plan.to = to;
  plan.time = time;
  const double byFactor = std::ceil(std::abs(std::log(to / from)) / std::log(kRampFactor));
  plan.parts = std::max<std::int64_t>(static_cast<std::int64_t>(std::ceil(time / longest)),
                                      static_cast<std::int64_t>(byFactor));
  plan.parts = std::max<std::int64_t>(1, plan.parts);
  return plan;
}

void applyStiffness(core::Engine& engine, const scene::Scene& scene, double kn, double lightest) {
  engine.setContact(scene.contactAt(kn));
  engine.setTimeStep(scene.timeStepAt(kn, lightest).dt);
}

core::EngineConfig engineConfigAt(const scene::Scene& scene, double kn, double lightest) {
  core::EngineConfig c;
  c.contact = scene.contactAt(kn);
  c.dt = scene.timeStepAt(kn, lightest).dt;
  c.skin = scene.skin;
  c.threads = static_cast<int>(scene.threads);
  return c;
}

double sampleIntervalOf(const scene::Scene& scene, double chainFrequency) {
  return scene.sampleInterval > 0.0 ? scene.sampleInterval : 1.0 / (40.0 * chainFrequency);
}

std::int64_t observerStrideOf(const scene::Scene& scene, const core::Engine& engine, double lightest,
                              std::int64_t sampleSteps) {
  try {
    const double resolution = scene.stepFor(engine.config().contact, lightest, engine.config().dt).stepsPerCollision;
    return core::observerStride(resolution, sampleSteps);
  } catch (const core::ParameterError&) {
    return 1;
  }
}

}  // namespace booming::run
