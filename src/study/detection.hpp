#pragma once
// What counts as a detected mode, and what a statement's verdict is: the rules of the study, stated once
// (with their numbers, which are ours) and applied by code. Pure functions of data: unit-tested on synthetic
// spectra and fits. Frequencies in cycles per sqrt(d/g).

#include <string>
#include <vector>

#include "analysis/bed_modes.hpp"
#include "analysis/fit.hpp"

namespace booming::study {

// What the study keeps of one record's analysis.
struct ModeMeasurement {
  double fv = 0.0, fvError = 0.0;   // the vz_bed peak (refined) and its standard error
  double fke = 0.0, fkeError = 0.0; // the kinetic energy's peak near f_v or 2 f_v
  double prominence = 0.0;          // peak PSD over its background
  double coherence = 0.0;           // bottom-top coherence at the peak
  double chain = 0.0;               // the chain model sqrt(kn)/(4 nL) (Hooke) or its law's chain
  double bandLow = 0.0, bandHigh = 0.0;  // the peak's search band
  double peakBin = 0.0;             // the Welch bin's frequency of the peak
  double resolution = 0.0;          // Welch bin width
  double segmentDuration = 0.0;     // sqrt(d/g) per Welch segment
  int segments = 0;                 // Welch segments in the record
  double recordLength = 0.0;        // sqrt(d/g)
  double amplitude = 0.0, bandRms = 0.0;  // sqrt(g d)
  double shapeDeviation = 0.0;      // r.m.s. off the quarter wave
  double from = 0.0;                // the analysed window's start, sqrt(d/g)
  double stopTime = -1.0;           // when the bed came to rest for good (-1: never)
  double layers = 0.0;              // nL
};
ModeMeasurement measurementOf(const analysis::BedModeReport& r);

struct DetectionRule {
  double prominence = 10.0;        // ours: peak at least this many times its background
  double coherence = 0.8;          // ours: bottom and top layers move together at the peak
  double edgeBins = 1.0;           // the peak lies more than this many Welch bins inside the search band
  int segments = 8;                // resolved: at least this many Welch segments ...
  double periodsPerSegment = 10.0; // ... of at least this many periods each
};

struct Detection {
  bool detected = false;
  std::vector<std::string> failed;  // each criterion that failed, with its numbers ("" when detected)
  std::string why() const;           // the failures joined, or "detected"
};
Detection detect(const ModeMeasurement& m, const DetectionRule& rule = {});

// A statement's verdict. "not detected": the statement rests on a mode that was not detected (or on fewer
// than three detected points for a scaling law); "not run": its points were not run.
enum class Verdict { Agrees, Disagrees, NotDetected, NotRun };
std::string toString(Verdict v);

// Agreement of a measured exponent with the expected one: within k standard errors plus a systematic
// allowance (ours: 2 and 0.05), from at least minimumPoints detected points (else NotDetected).
struct ExponentRule {
  double sigmas = 2.0;
  double systematic = 0.05;
  int minimumPoints = 3;
};
Verdict exponentVerdict(const analysis::PowerLaw& fit, double expected, const ExponentRule& rule = {});
std::string describe(const ExponentRule& rule);
std::string describe(const DetectionRule& rule);

}  // namespace booming::study
