#pragma once
// A small RAII wrapper over the HDF5 C API: every handle closes itself, every failing call throws
// H5Error naming what failed, on which object, and why (from HDF5's error stack); a call the operating system
// refused (no space, no permission, ...) throws io::SystemError with the path and the system's reason.
// Files opened for reading are checked first (an HDF5 signature, no shorter than their superblock records)
// and read with a bounded number of metadata read attempts, so a damaged file fails at once instead of
// HDF5 retrying its checksums for ever. Every dataset written carries a Fletcher32 checksum.

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace booming::io::h5 {

struct H5Error : std::runtime_error {
  // `problem`: what failed and why, in words (the message is "HDF5: " + problem).
  explicit H5Error(const std::string& problem);
  std::string problem;
};

// Metadata read attempts of a reader. HDF5's default for SWMR readers is 100, with a sleep doubling from
// 1 ns between attempts: a checksum that fails because bytes were overwritten is retried for 2^100 ns. 20
// attempts still ride over a writer's torn update (about a millisecond of retries) and refuse a damaged
// file in milliseconds.
constexpr unsigned kMetadataReadAttempts = 20;

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer, const std::string& what);
  ~Handle();
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t id() const { return m_id; }
  explicit operator bool() const { return m_id >= 0; }
  // Gives up ownership: the caller closes the identifier.
  hid_t release() {
    const hid_t id = m_id;
    m_id = -1;
    return id;
  }

 private:
  hid_t m_id = -1;
  Closer m_closer = nullptr;
};

enum class Mode { Create, ReadOnly, ReadWrite };

class File {
 public:
  // Create truncates; the library version is pinned to the latest format (needed for SWMR).
  File(const std::filesystem::path& path, Mode mode);
  hid_t id() const { return m_file.id(); }
  const std::string& path() const { return m_path; }
  // Enters single-writer/multiple-reader mode: readers may open the file while it grows, and a crash
  // leaves it readable up to the last flush. Every dataset must exist before this call.
  void startSwmr();
  void flush();
  // Closes the file, throwing if HDF5 cannot write what it still holds (the destructor cannot report it).
  void close();

 private:
  std::string m_path;
  Handle m_file;
};

// Creates the group at `path` (and its parents) if absent; returns it.
Handle requireGroup(hid_t parent, const std::string& path);
bool exists(hid_t parent, const std::string& path);

void writeAttribute(hid_t object, const std::string& name, const std::string& value);
void writeAttribute(hid_t object, const std::string& name, double value);
void writeAttribute(hid_t object, const std::string& name, std::int64_t value);
void writeAttribute(hid_t object, const std::string& name, const std::vector<int>& value);
void writeAttribute(hid_t object, const std::string& name, const std::vector<std::string>& value);
std::string readStringAttribute(hid_t object, const std::string& name);
std::vector<std::string> readStringsAttribute(hid_t object, const std::string& name);  // a 1-D array of strings
double readDoubleAttribute(hid_t object, const std::string& name);
std::int64_t readIntAttribute(hid_t object, const std::string& name);

// Fixed-size datasets (chunked and deflate-compressed when large): shape {rows} or {rows, cols}.
void writeDataset(hid_t parent, const std::string& name, const std::vector<double>& values, std::size_t cols = 1);
void writeDataset(hid_t parent, const std::string& name, const std::vector<float>& values, std::size_t cols = 1);
void writeDataset(hid_t parent, const std::string& name, const std::vector<std::int64_t>& values, std::size_t cols = 1);
void writeDataset(hid_t parent, const std::string& name, const std::vector<std::uint32_t>& values, std::size_t cols = 1);
void writeDataset(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& values, std::size_t cols = 1);
// The same from `count` doubles in place (a column of the engine's, without a copy): shape {count}.
void writeDataset(hid_t parent, const std::string& name, const double* values, std::size_t count);
// `count` bytes as a dataset of 64-bit integers (converted as they are written, without a widened copy).
void writeWidened(hid_t parent, const std::string& name, const std::uint8_t* values, std::size_t count);
// A fixed dataset (shape {rows, cols}, or {rows}), the same as writeDataset's, written a chunk at a time from what
// `fill(begin, count, out)` puts in a buffer of `count` rows: no copy of the whole dataset in memory.
void writeInSlices(hid_t parent, const std::string& name, std::size_t rows, std::size_t cols,
                   const std::function<void(std::size_t, std::size_t, double*)>& fill);
void writeInSlices(hid_t parent, const std::string& name, std::size_t rows,
                   const std::function<void(std::size_t, std::size_t, std::int64_t*)>& fill);
// Reads a whole dataset; throws H5Error naming it when it is missing or unreadable. `shape`, when given, is
// the shape it must have (0: any length in that dimension).
std::vector<double> readDoubles(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape = {});
std::vector<std::int64_t> readIntegers(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape = {});
std::vector<float> readFloats(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape = {});
std::vector<std::uint32_t> readUnsigned(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape = {});
std::vector<std::uint8_t> readBytes(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape = {});
// The dimensions of a dataset.
std::vector<std::size_t> shapeOf(hid_t parent, const std::string& name);
// The HDF5 path of an object ("/particles/all"), for messages.
std::string nameOf(hid_t object);

// A second name `name` (relative to `location`) for the existing object `target`: a hard link, one object.
void hardLink(hid_t location, const std::string& target, const std::string& name);

// A dataset `name` of shape `rowShape` that shows row `row` of `source` (a dataset of this file, path from the
// root, rows of `rowShape`): an HDF5 virtual dataset, no copy of the data.
void writeRowView(hid_t parent, const std::string& name, hid_t type, const std::string& source, std::size_t row,
                  const std::vector<std::size_t>& rowShape);

// A dataset that grows along its first dimension: rows of shape `rowShape` ({} for scalars, {3} for
// vectors, {N, 3} for per-grain vectors).
class Appendable {
 public:
  Appendable() = default;
  // Creates it (chunked, shuffled and deflated, unlimited first dimension).
  // sliceRows > 0: a chunk spans at most that many of a row's first axis (a large frame in several chunks, written
  // slice by slice with grow() and writeSlice(), so that neither a copy of the frame nor a chunk-sized buffer of it
  // is needed).
  Appendable(hid_t parent, const std::string& name, hid_t type, std::vector<std::size_t> rowShape,
             std::size_t chunkRows, std::size_t sliceRows = 0);
  void append(const void* rows, std::size_t count);
  // Adds one row, its values written by writeSlice: [begin, begin + count) of its first axis (the rest of its shape
  // whole, `values` in C order).
  void grow();
  void writeSlice(std::size_t begin, std::size_t count, const void* values);
  std::size_t rows() const { return m_rows; }
  void flush();
  hid_t id() const { return m_dataset.id(); }

 private:
  Handle m_dataset;
  hid_t m_type = -1;
  std::vector<std::size_t> m_shape;
  std::size_t m_rowSize = 1;
  std::size_t m_rows = 0;
  std::string m_name;
};

}  // namespace booming::io::h5
