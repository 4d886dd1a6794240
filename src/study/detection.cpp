#include "study/detection.hpp"

#include <fmt/format.h>

#include <cmath>

namespace booming::study {

ModeMeasurement measurementOf(const analysis::BedModeReport& r) {
  ModeMeasurement m;
  m.fv = r.refinedFrequency;
  m.fvError = r.frequencyUncertainty;
  m.fke = r.keFrequency;
  m.fkeError = r.keFrequencyUncertainty;
  m.prominence = r.peakRatio;
  m.coherence = r.coherence;
  m.chain = r.chainFrequency;
  // bed_modes.cpp searches the peak in [0.1, 3] x the chain model.
  m.bandLow = 0.1 * r.chainFrequency;
  m.bandHigh = 3.0 * r.chainFrequency;
  m.peakBin = r.peakFrequency;
  m.resolution = r.resolution;
  m.segmentDuration = static_cast<double>(r.segment) * r.sampleInterval;
  m.segments = static_cast<int>(r.vzSpectrum.segments);
  m.recordLength = static_cast<double>(r.samples) * r.sampleInterval;
  m.amplitude = r.amplitude;
  m.bandRms = r.bandRms;
  m.shapeDeviation = r.modeShapeDeviation;
  m.from = r.from;
  m.stopTime = r.stopTime;
  m.layers = r.layers;
  return m;
}

std::string Detection::why() const {
  if (detected) return "detected";
  std::string s;
  for (const auto& f : failed) s += (s.empty() ? "" : "; ") + f;
  return s;
}

Detection detect(const ModeMeasurement& m, const DetectionRule& rule) {
  Detection d;
  if (!(m.prominence >= rule.prominence)) {
    d.failed.push_back(fmt::format("not prominent: peak {:.3g} x background (needs {:g})", m.prominence, rule.prominence));
  }
  if (!(m.coherence >= rule.coherence)) {
    d.failed.push_back(fmt::format("not coherent: bottom-top coherence {:.3f} (needs {:g})", m.coherence, rule.coherence));
  }
  const double margin = rule.edgeBins * m.resolution;
  if (!(m.peakBin > m.bandLow + margin && m.peakBin < m.bandHigh - margin)) {
    d.failed.push_back(fmt::format("at the edge of the search band: {:.3g} in [{:.3g}, {:.3g}]", m.peakBin, m.bandLow, m.bandHigh));
  }
  const double periods = m.fv * m.segmentDuration;
  if (m.segments < rule.segments || !(periods >= rule.periodsPerSegment)) {
    d.failed.push_back(fmt::format("not resolved: {} Welch segments of {:.1f} periods (needs {} of {:g}: a record of at least "
                                   "{:.0f} sqrt(d/g) at this frequency)",
                                   m.segments, periods, rule.segments, rule.periodsPerSegment,
                                   m.fv > 0.0 ? (rule.segments + 1) * 0.5 * rule.periodsPerSegment / m.fv * 2.0 : 0.0));
  }
  d.detected = d.failed.empty();
  return d;
}

std::string toString(Verdict v) {
  switch (v) {
    case Verdict::Agrees: return "agrees";
    case Verdict::Disagrees: return "disagrees";
    case Verdict::NotDetected: return "not detected";
    case Verdict::NotRun: return "not run";
  }
  return "?";
}

Verdict exponentVerdict(const analysis::PowerLaw& fit, double expected, const ExponentRule& rule) {
  if (static_cast<int>(fit.points) < rule.minimumPoints) return Verdict::NotDetected;
  return std::abs(fit.exponent - expected) <= rule.sigmas * fit.exponentError + rule.systematic ? Verdict::Agrees
                                                                                                : Verdict::Disagrees;
}

std::string describe(const ExponentRule& r) {
  return fmt::format("an exponent agrees when it lies within {:g} standard errors plus {:g} of the paper's, fitted over at "
                     "least {} detected points (ours); fewer detected points: not detected",
                     r.sigmas, r.systematic, r.minimumPoints);
}

std::string describe(const DetectionRule& r) {
  return fmt::format("a peak is a mode when it is at least {:g} times its background, the bottom and top layers' coherence at it "
                     "is at least {:g}, it lies more than {:g} Welch bin inside the search band [0.1, 3] x chain model, and the "
                     "record holds at least {} Welch segments of at least {:g} periods each (thresholds ours)",
                     r.prominence, r.coherence, r.edgeBins, r.segments, r.periodsPerSegment);
}

}  // namespace booming::study
