#pragma once
// The run's files in the H5MD 1.1 layout (/h5md, /particles/all/..., /observables/...), in reduced units (d,
// sqrt(d/g), m) stated by each dataset's "reduced_unit" attribute and by /parameters (not by H5MD's "unit", which
// takes SI symbols):
//   state.h5       a complete checkpoint, written under a temporary name and renamed
//   series.h5      time series of bed observables, grown sample by sample, readable while written (SWMR)
//   trajectory.h5  float32 positions and velocities of every grain (by id) at chosen times, + an XDMF file

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "core/observables.hpp"
#include "io/errors.hpp"
#include "io/h5.hpp"

namespace booming::io {

// state.h5: /particles/all/{position, velocity, angular_velocity, force, torque}/{value (1, N, 3), step, time}
// (time-dependent elements of one sample, as H5MD readers expect them), {id, species, fixed, radius, mass} and
// the box; /booming/contacts and /booming/{numbers, strings}. Everything a run needs to continue exactly: the grains (in the engine's current order, with the forces
// and torques of the step they were saved at), the contact history, and the run's own bookkeeping.
struct SavedState {
  core::Particles particles;
  core::Box box;
  std::vector<core::ContactHistory> history;
  std::int64_t step = 0;
  double time = 0.0;
  std::string scene;                           // the resolved scene, TOML
  std::map<std::string, double> numbers;       // the runner's counters (stage step, kn, dt, rows written, ...)
  std::map<std::string, std::string> strings;  // the runner's words (stage, RNG state, ...)
  // The engine's neighbour list, saved where a run stops between two checkpoints (the resumed run continues
  // with it, bit for bit); none in a periodic checkpoint, after which the running engine rebuilds as a
  // resumed one does.
  std::optional<core::NeighbourList> neighbours;
};

// Writes `path` atomically: path.tmp, synced to the disk, then renamed over `path`; the checkpoint it
// replaces is kept as previousCheckpoint(path) (state.h5 -> state.prev.h5), so that both names hold a whole
// checkpoint at every moment and a damaged last checkpoint costs one interval. Throws io::SystemError when
// the system refuses (the temporary file is removed, the earlier checkpoints kept).
void writeState(const std::filesystem::path& path, const SavedState& state);
// The same with the grains taken from `particles` (state.particles is not read): a running engine's checkpoint
// written from its own columns, without a copy of them (17 doubles a grain).
void writeState(const std::filesystem::path& path, const SavedState& state, const core::Particles& particles);
// Whether the file a write replaces is kept as previousCheckpoint(path) (a checkpoint's) or dropped (a scratch state's,
// the watchdog's last good one).
enum class Previous { Keep, Drop };
void writeState(const std::filesystem::path& path, const SavedState& state, const core::Particles& particles, Previous previous);
// Renames `from` over `to`, keeping the file it replaces as previousCheckpoint(to), as writeState does; synced.
void replaceKeepingPrevious(const std::filesystem::path& from, const std::filesystem::path& to);
std::filesystem::path previousCheckpoint(const std::filesystem::path& path);
// Throws DamagedFileError (truncated, a failing checksum, a missing or misshapen dataset, non-finite or
// impossible values) or FormatError (not a booming state, an unknown format) naming the file.
SavedState readState(const std::filesystem::path& path);

// What to do about a damaged file of ours, from its name and folder (a run's checkpoints, its record, a
// shipped prepared state, an analysis' spectrum.h5).
std::string damageAdvice(const std::filesystem::path& file);

// series.h5: /observables/<name>/{value, step, time}, in SWMR mode so readers can follow it. Resuming
// from a checkpoint rewrites it with its first `keepRows` rows (a killed SWMR writer leaves a file that
// reads but cannot be reopened for writing), under a temporary name that is then renamed.
class SeriesWriter {
 public:
  SeriesWriter(const std::filesystem::path& path, std::size_t layers, double layerWidth, bool resume,
               std::size_t keepRows);
  // Writes the rows still held (an error there is lost: flush() first, as the runner does before every
  // checkpoint and at the end).
  ~SeriesWriter();
  SeriesWriter(const SeriesWriter&) = delete;
  SeriesWriter& operator=(const SeriesWriter&) = delete;
  // Rows are held in memory and written kBlockRows at a time (one HDF5 write per dataset instead of one per
  // dataset and row: a run stage appends a row every ~90 steps) and at every flush().
  void append(std::int64_t step, double time, const core::BedSample& sample);
  void flush();
  std::size_t rows() const { return m_rows; }  // the rows appended, held ones included

 private:
  struct Element {
    h5::Appendable value, step, time;
    std::vector<double> held;  // the values of the rows not yet written
  };
  void writeHeld();
  static constexpr std::size_t kBlockRows = 64;
  std::unique_ptr<h5::File> m_file;
  std::map<std::string, Element> m_elements;
  std::vector<std::int64_t> m_heldSteps;
  std::vector<double> m_heldTimes;
  std::size_t m_layers = 0;
  std::size_t m_rows = 0;
};

// trajectory.h5: /particles/all/{position, velocity}/{value (frames, N, 3) float32, step, time} and the box's
// edges per frame, grains in id order. Readable while written (SWMR); resumes like SeriesWriter, keeping
// `keepFrames` frames. finish() adds /booming/frames/{position, velocity}/<k> (each frame as its own dataset,
// virtual: no copy) and writes trajectory.xdmf beside it, which ParaView opens with any of its XDMF readers.
class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::filesystem::path& path, const core::Particles& particles, const core::Box& box,
                   bool resume, std::size_t keepFrames);
  void append(std::int64_t step, double time, const core::Particles& particles);
  void flush();
  // Closes the file (no append after it) and writes the frames' views and trajectory.xdmf.
  void finish();
  std::size_t frames() const { return m_frames; }

 private:
  void appendEdges(const float* position);
  void writeXdmf() const;
  std::filesystem::path m_path;
  core::Box m_box;
  std::unique_ptr<h5::File> m_file;
  h5::Appendable m_position, m_step, m_time, m_velocity, m_edges;
  std::vector<double> m_radius;  // d, in id order
  std::size_t m_grains = 0;
  std::size_t m_frames = 0;
  std::vector<double> m_times;
  std::vector<float> m_buffer;
  std::vector<std::uint32_t> m_byId;
};

// Reads trajectory.h5 frame by frame (grains in id order). Throws DamagedFileError when the file (or, in
// frame(), that frame) does not read.
class TrajectoryReader {
 public:
  explicit TrajectoryReader(const std::filesystem::path& path);
  std::size_t frames() const { return m_times.size(); }
  std::size_t grains() const { return m_radius.size(); }
  const std::vector<double>& times() const { return m_times; }
  const std::vector<std::int64_t>& steps() const { return m_steps; }
  const std::vector<double>& radius() const { return m_radius; }
  const std::vector<std::int64_t>& fixed() const { return m_fixed; }  // at the first frame
  const core::Box& box() const { return m_box; }
  // Positions and velocities of frame k, 3 floats per grain.
  void frame(std::size_t k, std::vector<float>& position, std::vector<float>& velocity) const;

 private:
  static h5::Handle openFrames(hid_t file, const char* name);
  std::filesystem::path m_path;
  std::unique_ptr<h5::File> m_file;
  h5::Handle m_position, m_velocity;  // the frames' datasets, open for the reader's life (after m_file: closed first)
  std::vector<double> m_times;
  std::vector<std::int64_t> m_steps;
  std::vector<double> m_radius;
  std::vector<std::int64_t> m_fixed;
  core::Box m_box;
};

// Reads one observable's values of series.h5 (rows x columns, flattened) and its times (whole rows only).
// Throws DamagedFileError, or FormatError when the observable is not there.
struct SeriesColumn {
  std::vector<double> value;
  std::vector<double> time;
  std::size_t columns = 1;
};
SeriesColumn readSeries(const std::filesystem::path& path, const std::string& name);
// Every observable booming writes that `path` holds, read with the file opened once, by name.
std::map<std::string, SeriesColumn> readSeriesFile(const std::filesystem::path& path);

// A run's folder read once: its state and its series, for the analysis (which takes this data, not the folder).
struct RunRecord {
  std::filesystem::path dir;  // where it was read from, for messages
  SavedState state;           // state.h5
  std::map<std::string, SeriesColumn> series;  // series.h5, by observable name
  bool has(const std::string& name) const { return series.count(name) > 0; }
  // The observable `name`; throws FormatError naming series.h5 when the run's series lacks it.
  const SeriesColumn& column(const std::string& name) const;
};
// Reads `dir`/series.h5 and `dir`/state.h5; throws std::runtime_error when the folder holds no series.h5.
RunRecord loadRun(const std::filesystem::path& dir);

}  // namespace booming::io
