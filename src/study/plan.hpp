#pragma once
// A study is a plan (data: beds, stiffnesses, angles relative to the measured repose, rules), points derived
// from it and from what has been measured so far, and the segments each point runs as, one process each.
//
//   repose  a steady flow lowered to a candidate angle (at the point's kn), run in windows of 25 sqrt(d/g) at
//           the draft accuracy until it stops or is steady (criteria.hpp) or reaches the cap
//   flow    the same at repose + offset, then 25 sqrt(d/g) at the default accuracy and the record
//   rest    the bed brought to theta = 0 at the point's kn, recorded at the default accuracy as it rings
//
// Everything a point has done lives in its folder (root/POINT/SEGMENT with the segment's scene and log beside
// it), so the study is derived again from the folders at any time: a stopped study goes on where it stopped,
// no segment is ever run twice, and every later point starts from the states its earlier ones left.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "study/criteria.hpp"
#include "study/detection.hpp"
#include "study/repose.hpp"

namespace booming::study {

// A bed: a shipped prepared state (assets/reproduce/STATE.h5: a steady flow at kn 2e4 and theta 20) or, with
// no state, one the study prepares itself through the protocol (the smoke plan's small beds).
struct Bed {
  std::string name;           // n8000, n12000, sigma005, ...
  std::int64_t grains = 8000;
  double sigma = 0.0;
  std::string state;          // shipped state name ("" : prepared by the study from `prepare`)
  std::string scene;          // a shipped scene as every segment's base ("": the paper's defaults)
  std::vector<std::string> sets;  // its overrides (the soft layer's thickness)
};

enum class PointKind { Prepare, Repose, Flow, Rest };
std::string toString(PointKind k);

struct PointSpec {
  std::string name;  // its folder under the root, e.g. repose/kn2e+06-n8000/theta18.50
  PointKind kind = PointKind::Flow;
  Bed bed;
  double kn = 2e4;       // mg/d
  double theta = 20.0;   // degrees
  std::int64_t seed = 1; // > 1: the first segment jitters the source state (start.jitter, scene.seed)
  std::filesystem::path source;  // state.h5 it starts from (empty for Prepare)
  double sourceKn = 2e4;         // the source's kn: the first segment ramps from it
  double record = 0.0;           // sqrt(d/g) of the record (flow, rest)
  bool ramp = true;              // the first segment ramps kn from sourceKn (false: a bed at rest recorded as it is)
  int priority = 0;              // lower runs first
  std::string group;             // what it measures: "repose kn=2e+06 n8000", "flow kn=...", ...
  bool steadyStart = false;      // the source is already steady at kn and theta (a shipped steady state): only the
                                 // record runs, from it as it is
};

// A steady state the full study shipped (assets/reproduce/steady/): the point it came from, the state its
// settle segment left (equilibrated at the point's kn and theta, then settled at the default accuracy: where
// the point's record starts), and the evidence that it was steady when shipped.
struct ShippedState {
  PointSpec spec;                // the full study's point (its source: the shipped file)
  std::string file;              // its state, relative to the manifest's folder
  double equilibrated = 0.0;     // sqrt(d/g) of equilibration windows before the settle
  double trend = 0.0;            // the steady rule's trend per window over its last windows (fraction)
  double friction = 0.0;         // the bulk's friction over tan theta - 1 over the same windows
  double reposeAngle = 0.0, reposeHalfWidth = 0.0;  // the bracket its theta was set from
  double offset = 0.0;           // theta - repose angle
  double fullRecordFv = 0.0;     // the full study's own record of the point (NaN: not recorded when shipped)
  double fullRecordLength = 0.0;
};

struct Plan {
  std::string name = "full";
  SteadyRule steady;
  DetectionRule detection;
  ExponentRule exponent;
  double window = 25.0;        // sqrt(d/g) per equilibration segment
  double settle = 25.0;        // sqrt(d/g) at the default accuracy after equilibrating, before the record
  double ramp = 10.0;          // sqrt(d/g): a point's first segment ramps kn (and sets theta) over this
  std::string equilibrationAccuracy = "draft";  // t_c/dt = 20 (docs/accuracy.md); settle and record: default
  Bed main{"n8000", 8000, 0.0, "n8000", "", {}};
  std::vector<double> kn = {2e4, 2e5, 2e6};       // repose, flows and rests at each
  std::vector<double> offsets = {0.4, 0.9};       // flows at repose + these, degrees (the paper's distances)
  double reposeFirst = 18.5;                      // degrees: the first candidates (kn 2e4), then that bracket's
  double reposeStep = 0.5;
  double depthKn = 2e6;
  std::vector<Bed> depthBeds = {{"n12000", 12000, 0.0, "n12000", "", {}}, {"n16000", 16000, 0.0, "n16000", "", {}}};
  double sigmaKn = 2e5;
  std::vector<Bed> sigmaBeds = {{"sigma005", 8000, 0.05, "sigma005", "", {}}, {"sigma02", 8000, 0.2, "sigma02", "", {}}};
  double sigmaOffset = 0.5;
  // Beyond the paper: beds at rest with Hertz contacts over depth and a soft surface layer on a Hertz core over
  // its thickness (shipped prepared at rest: assets/reproduce/hertz-n-*.h5, soft-*.h5), recorded as they ring.
  std::vector<Bed> hertzBeds = {{"hertz-n-500", 500, 0.0, "hertz-n-500", "hertz-depth", {}},
                                {"hertz-n-1000", 1000, 0.0, "hertz-n-1000", "hertz-depth", {}},
                                {"hertz-n-2000", 2000, 0.0, "hertz-n-2000", "hertz-depth", {}}};
  std::vector<Bed> softBeds = {{"soft-0.004", 1000, 0.0, "soft-0.004", "soft-layer", {"contact.soft_overlap=4e-3"}},
                               {"soft-0.016", 1000, 0.0, "soft-0.016", "soft-layer", {"contact.soft_overlap=1.6e-2"}}};
  double secondSeedJitter = 1e-4;  // d
  std::vector<double> secondSeedOffsets = {0.4};  // flows at the stiffest kn run again from a second ensemble member (ours)
  std::vector<double> paperAngles = {20.0};       // flows at the stiffest kn at the paper's own angles, degrees (ours)
  std::vector<std::string> sets;   // overrides of every segment's scene (the smoke plan's small box)
  double prepareTime = 0.0;        // sqrt(d/g) at theta 20 for the beds the study prepares itself
  double recordPeriods = 100.0;    // a record lasts this many periods of the expected mode ...
  double recordMin = 25.0, recordMax = 300.0;  // ... within these bounds, sqrt(d/g)
  // The quick plan: only these points, each one record from a steady state the full study shipped (no repose
  // search, no equilibration); `source` names the plan they were shipped from.
  std::vector<ShippedState> shipped;
  std::string source;
};

// The full plan, or the smoke test's (beds of a few hundred grains prepared by the study: seconds per segment).
Plan fullPlan();
Plan smokePlan();
// The quick plan: one record of each steady state shipped in `folder` (its steady.json, written by
// shipSteadyStates), as long as the detection rule needs for the mode expected there (its minimum Welch
// segments of its minimum periods), under the rules of the plan they were shipped from. Throws, naming the
// file and the fix, when the manifest is missing or damaged.
Plan quickPlan(const std::filesystem::path& folder);
// The shipped steady states' folder (assets/reproduce/steady).
std::filesystem::path shippedSteadyFolder();

// The record length for a mode expected near `frequency`.
double recordLength(const Plan& plan, double frequency);

// A point's segment: its folder name and scene.
struct Segment {
  std::string name;  // eq-00, eq-01, ..., settle, record, protocol; after a drifted record: re1-00, ..., record-1
  bool equilibration = false;
  bool draft = true;  // an equilibration window at the plan's equilibration accuracy (false: the default accuracy)
  bool fromSource = false;  // starts from the point's source as its first segment did (a bed at rest recorded again)
  int window = 0;           // an equilibration window's index in its series (eq-07, re1-07: 7)
};

// The scene a segment of `point` runs (its source: the point's source or the previous segment's state).
struct SegmentScene;
std::filesystem::path shippedState(const std::string& name);

}  // namespace booming::study
