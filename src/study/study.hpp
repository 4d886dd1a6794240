#pragma once
// The study derived from its folders (survey), run point by point in processes (runStudy), and what it
// measured (the survey's points and brackets, which the report renders).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "study/plan.hpp"

namespace booming::study {

// One point as its folders show it.
struct PointStatus {
  PointSpec spec;
  std::vector<Window> windows;          // its equilibration windows so far
  FlowState state = FlowState::Running; // judged on the windows (Prepare and Rest: Steady once done)
  bool settled = false;                 // the default-accuracy settle segment is done
  std::optional<Window> recordWindow;   // the record's window
  std::optional<ModeMeasurement> record;  // the record's analysis (the last record, after a drifted one)
  int records = 0;                      // records made (more than one: the earlier ones drifted)
  std::filesystem::path recordStart;    // the state the last record started from
  std::filesystem::path recordFolder;   // the last record's folder (record, record-1, ...)
  double nextRecord = 0.0;              // sqrt(d/g) of the next record when it differs from spec.record (0: the same)
  std::string analysisProblem;          // why the record's analysis failed ("" if it did not)
  std::optional<Segment> next;          // the segment to run next (none: done)
  std::filesystem::path lastState;      // the state its last finished segment left
  double wallSeconds = 0.0;             // its segments' run time
  double grainSteps = 0.0;              // their work
  bool done() const { return !next.has_value(); }
};

struct Survey {
  std::vector<PointStatus> points;   // in the plan's order
  std::map<std::string, std::vector<Trial>> trials;  // per repose group ("kn=2e+04 n8000"), seed 1
  std::map<std::string, Bracket> brackets;           // per repose group, when found
  const PointStatus* find(const std::string& name) const;
};

// The plan's points and their state, from the folders under root.
Survey survey(const Plan& plan, const std::filesystem::path& root);
// The detection rule on a point's record and, for a flow, its steadiness: a flow's peak is a steady flow's mode only
// once the point is done and steady (not undecided at the cap, drifted, or equilibrating on after a drifted record);
// otherwise it is not detected, and the reason is named. No record: not detected ("no record").
Detection detectionOf(const Plan& plan, const PointStatus& point);
// One point's state from its folder under root (what survey() does for each point).
PointStatus pointStatus(const Plan& plan, const PointSpec& spec, const std::filesystem::path& root);

// The scene of a point's next segment.
scene::Scene segmentScene(const Plan& plan, const PointStatus& point);

// After a segment's run: what the study keeps of it (window.json; a record's analysis.json and spectrum.h5).
void finishSegment(const Plan& plan, const PointStatus& point, const std::filesystem::path& dir);

// The repose group's key for a bed and kn.
std::string reposeGroup(const Bed& bed, double kn);
// The group of the main bed's flows at `kn` and `offset` degrees above its repose (the statements' own), and of their
// second ensemble member.
std::string flowGroup(double kn, double offset);
std::string secondSeedGroup(double kn, double offset);
// The group of the main bed's flow at `kn` and the paper's own angle `theta`.
std::string paperAngleGroup(double kn, double theta);

struct StudyOptions {
  int jobs = 2;
  int threads = 1;      // engine threads per segment (local processes; the engine's results do not depend on it)
  bool dryRun = false;  // print what would run next and the estimate, run nothing
};
// Runs every point of the plan to its end (resumable); returns the final survey.
Survey runStudy(const Plan& plan, const std::filesystem::path& root, const StudyOptions& options);

// At most the grain-steps a point still runs: its next segment, the rest of its windows up to the cap, then (a flow)
// its settle and record. A bound, since flows near repose often run to the cap; a drifted record's new windows and
// record, and a repose search's later trials, are not known in advance. The survey's: every pending point's.
double remainingAtMost(const Plan& plan, const PointStatus& point);
double remainingAtMost(const Plan& plan, const Survey& survey);

// The estimated grain-steps of the whole plan (for the progress line's ETA): stated, not measured.
double planEstimate(const Plan& plan);

// The mode a flow of `bed` at `kn` is expected near (0.4 x its chain model), sqrt(g/d): it sets record lengths.
double expectedFlowFrequency(const Plan& plan, const Bed& bed, double kn);
// The quick plan's record for a mode near `frequency`: the shortest that the detection rule resolves.
double quickRecordLength(const Plan& plan, double frequency);
// Copies the state each steady flow at the plan's stiffest kn on its main bed recorded from (its settle segment's, or
// the last window's after a drifted record) into `folder`, with steady.json: the points, their rules' evidence that
// they were steady, the repose bracket their angle came from. Returns how many it shipped.
int shipSteadyStates(const Plan& plan, const Survey& survey, const std::filesystem::path& folder);

}  // namespace booming::study
