#pragma once
// The protocol's stiffness ramp, one definition for the runner's ramp stage and the explorer's steering (and
// the rules both start an engine and sample a bed by): kn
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

// An engine's configuration at kn (mg/d), as every stage and a live run start one: the contact parameters and
// time step as the scene gives them at that kn (lightest grain `lightest`, m), the scene's skin and threads.
// The runner adds its floor and energy audit, a live run its threads and gravity.
core::EngineConfig engineConfigAt(const scene::Scene& scene, double kn, double lightest);

// The series' sampling interval, sqrt(d/g): the scene's, or 40 rows per period of the bed's chain model
// (`chainFrequency`, sqrt(g/d)).
double sampleIntervalOf(const scene::Scene& scene, double chainFrequency);

// Engine steps between the bed observer's observations in a sampling interval of `sampleSteps` steps of this
// engine (core::observerStride of its collision resolution t_c / dt; 1 if the scene cannot state it).
std::int64_t observerStrideOf(const scene::Scene& scene, const core::Engine& engine, double lightest,
                              std::int64_t sampleSteps);

}  // namespace booming::run
