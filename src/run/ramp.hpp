#pragma once
// The protocol's stiffness ramp, one definition for the runner's ramp stage and the explorer's steering: kn
// moves geometrically in sub-stages, each at most kRampFactor stiffer (or softer) than the one before and at
// most a given time long; at every kn the contact's gamma_n and the time step follow from the scene
// (scene::Scene::contactAt, timeStepAt), so the bed never sees a sudden jump.
#include <cstdint>

#include "core/engine.hpp"
#include "scene/scene.hpp"

namespace booming::run {

inline constexpr double kRampFactor = 1.05;  // largest kn ratio between two sub-stages

// kn from `from` to `to` (mg/d) over `time` (sqrt(d/g)), in sub-stages of equal duration.
struct RampPlan {
  double from = 0.0, to = 0.0;
  double time = 0.0;       // sqrt(d/g)
  std::int64_t parts = 1;  // sub-stages
  // The kn of sub-stage `part` (0-based): from * (to / from)^((part + 1) / parts).
  double knOf(std::int64_t part) const;
};

// The plan whose sub-stages are at most `longest` sqrt(d/g) long and at most kRampFactor apart.
RampPlan planRamp(double from, double to, double time, double longest);

// Sets the engine's kn (mg/d): its contact parameters and time step as the scene gives them at that kn, for
// grains whose lightest has mass `lightest` (m).
void applyStiffness(core::Engine& engine, const scene::Scene& scene, double kn, double lightest);

}  // namespace booming::run
