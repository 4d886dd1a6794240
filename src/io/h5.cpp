#include "io/h5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "io/errors.hpp"

namespace booming::io::h5 {

namespace fs = std::filesystem;

namespace {

// HDF5 prints its own error stack by default; we report through exceptions instead.
struct SilenceErrors {
  SilenceErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceErrors kSilence;

// What HDF5's error stack says about the call that just failed: the reason in words and, when the operating
// system refused, its errno and the file it named.
struct Failure {
  std::string reason;
  int error = 0;
  std::string file;
};

herr_t collect(unsigned, const H5E_error2_t* entry, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(entry->desc ? entry->desc : "");
  return 0;
}

std::string quoted(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return {};
  const std::size_t from = at + key.size();
  const std::size_t to = text.find('\'', from);
  return to == std::string::npos ? std::string() : text.substr(from, to - from);
}

Failure currentFailure() {
  std::vector<std::string> stack;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect, &stack);
  H5Eclear2(H5E_DEFAULT);
  Failure f;
  auto any = [&](const char* word) {
    return std::any_of(stack.begin(), stack.end(), [&](const std::string& d) { return d.find(word) != std::string::npos; });
  };
  for (const auto& d : stack) {
    const std::size_t at = d.find("errno = ");
    if (at == std::string::npos) continue;
    const int code = std::atoi(d.c_str() + at + 8);
    if (code <= 0) continue;
    f.error = code;
    f.file = quoted(d, "filename = '");
    if (f.file.empty()) f.file = quoted(d, "name = '");
  }
  if (any("Fletcher32")) {
    f.reason = "the checksum of its data fails (bytes were overwritten)";
  } else if (any("metadata checksum") || any("checksum verification")) {
    f.reason = "a checksum of its metadata fails (bytes were overwritten)";
  } else if (any("truncated file")) {
    f.reason = "it is truncated (shorter than HDF5 wrote it)";
  } else if (any("signature")) {
    f.reason = "it is not an HDF5 file (no HDF5 signature)";
  } else if (any("inflate") || any("filter returned failure")) {
    f.reason = "its compressed data do not decompress (bytes were overwritten)";
  } else if (any("bad object header") || any("bad version") || any("wrong B-tree signature") ||
             any("bad heap") || any("unable to decode")) {
    f.reason = "its structure does not decode (bytes were overwritten): " + stack.back();
  } else if (!stack.empty()) {
    f.reason = stack.back();
  } else {
    f.reason = "HDF5 gave no reason";
  }
  return f;
}

[[noreturn]] void fail(const std::string& what) {
  const Failure f = currentFailure();
  if (f.error > 0) {
    const fs::path file = f.file;
    const std::string message = file.empty() || what.find(f.file) != std::string::npos
                                    ? fmt::format("{} failed: {}", what, systemReason(f.error, file))
                                    : fmt::format("{} failed on {}: {}", what, f.file, systemReason(f.error, file));
    throw SystemError(file, f.error, what, message);
  }
  throw H5Error(what + " failed: " + f.reason);
}

void check(herr_t status, const std::string& what) {
  if (status < 0) fail(what);
}

// A file about to be read: it must exist, carry an HDF5 signature (at 0, or after a user block of 512 B,
// 1 kB, 2 kB, ...) and be no shorter than the end-of-file address its superblock records.
void checkBeforeReading(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw FormatError(path.string() + ": no such file");
  if (fs::is_directory(status)) throw FormatError(path.string() + " is a folder, not an HDF5 file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw SystemError(path, ec.value(), "reading the size of");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SystemError(path, errno != 0 ? errno : EACCES, "opening");
  static constexpr unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  std::array<unsigned char, 64> b{};
  std::uintmax_t at = 0;
  for (;;) {
    if (at + 8 > size) {
      throw H5Error(size == 0 ? "it is empty (0 bytes)" : "it is not an HDF5 file (no HDF5 signature)");
    }
    in.seekg(static_cast<std::streamoff>(at));
    in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(std::min<std::uintmax_t>(b.size(), size - at)));
    if (std::memcmp(b.data(), kSignature, 8) == 0) break;
    at = at == 0 ? 512 : 2 * at;
  }
  // Superblock versions 0 and 1: the offsets' size at byte 13, the base and end-of-file addresses after 24
  // (28 for version 1) bytes; versions 2 and 3: the size at byte 9, the addresses after 12 bytes.
  const unsigned version = b[8];
  const unsigned offsetSize = version >= 2 ? b[9] : b[13];
  const std::size_t addresses = version >= 2 ? 12 : version == 1 ? 28 : 24;
  if (version > 3 || (offsetSize != 2 && offsetSize != 4 && offsetSize != 8)) return;  // HDF5 judges it
  if (size - at < addresses + 3 * offsetSize) throw H5Error(fmt::format("it is truncated: {} bytes, not even a whole superblock", size));
  auto address = [&](std::size_t from) {
    std::uint64_t v = 0;
    for (unsigned k = 0; k < offsetSize; ++k) v |= static_cast<std::uint64_t>(b[from + k]) << (8 * k);
    return v;
  };
  const std::uint64_t undefined = offsetSize == 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * offsetSize)) - 1;
  const std::uint64_t end = address(addresses + 2 * offsetSize);
  if (end != undefined && size < end) {
    throw H5Error(fmt::format("it is truncated: it holds {} bytes of the {} its superblock records", size, end));
  }
}

template <typename T>
hid_t nativeType();
template <>
hid_t nativeType<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t nativeType<float>() { return H5T_NATIVE_FLOAT; }
template <>
hid_t nativeType<std::int64_t>() { return H5T_NATIVE_INT64; }
template <>
hid_t nativeType<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <>
hid_t nativeType<std::uint8_t>() { return H5T_NATIVE_UINT8; }

std::string shapeText(const std::vector<std::size_t>& shape) {
  std::string out;
  for (std::size_t d : shape) out += (out.empty() ? "" : " x ") + (d == 0 ? std::string("any") : std::to_string(d));
  return out.empty() ? "scalar" : out;
}

// Every dataset with data is chunked and carries a Fletcher32 checksum of each chunk, computed last (on the
// bytes written), so that overwritten bytes are refused rather than read; large ones are also shuffled and
// deflated. Creates a fixed dataset of rows x cols (shape {rows} when cols is 1) of `fileType`; `chunkRows` gets
// its chunk's rows (0 when it has no data).
Handle createFixed(hid_t parent, const std::string& name, hid_t fileType, hsize_t rows, std::size_t cols, hsize_t& chunkRows) {
  const hsize_t dims[2] = {rows, cols};
  const int rank = cols == 1 ? 1 : 2;
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "creating the dataspace of " + name);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "creating properties for " + name);
  chunkRows = 0;
  if (rows > 0) {
    chunkRows = rows >= 1024 ? std::min<hsize_t>(rows, 65536 / cols + 1) : rows;
    const hsize_t chunk[2] = {chunkRows, cols};
    check(H5Pset_chunk(plist.id(), rank, chunk), "chunking " + name);
    if (rows >= 1024) {
      check(H5Pset_shuffle(plist.id()), "shuffle filter for " + name);
      check(H5Pset_deflate(plist.id(), 4), "deflate filter for " + name);
    }
    check(H5Pset_fletcher32(plist.id()), "checksum filter for " + name);
  }
  return Handle(H5Dcreate2(parent, name.c_str(), fileType, space.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT), H5Dclose,
                "creating dataset " + name);
}

// `fileType`: the dataset's type when it differs from the values' (HDF5 converts them as it writes).
template <typename T>
void writeTyped(hid_t parent, const std::string& name, const T* values, std::size_t count, std::size_t cols,
                hid_t fileType = nativeType<T>()) {
  cols = std::max<std::size_t>(cols, 1);
  hsize_t chunkRows = 0;
  const Handle set = createFixed(parent, name, fileType, count / cols, cols, chunkRows);
  if (chunkRows > 0) {
    check(H5Dwrite(set.id(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values), "writing " + name);
  }
}

// The same dataset written a chunk's rows at a time, each filled by `fill` into a buffer of that many rows.
template <typename T>
void writeTypedInSlices(hid_t parent, const std::string& name, std::size_t rows, std::size_t cols,
                        const std::function<void(std::size_t, std::size_t, T*)>& fill) {
  cols = std::max<std::size_t>(cols, 1);
  hsize_t chunkRows = 0;
  const Handle set = createFixed(parent, name, nativeType<T>(), rows, cols, chunkRows);
  std::vector<T> buffer(static_cast<std::size_t>(chunkRows) * cols);
  for (std::size_t begin = 0; begin < rows; begin += chunkRows) {
    const std::size_t count = std::min<std::size_t>(chunkRows, rows - begin);
    fill(begin, count, buffer.data());
    const hsize_t start[2] = {begin, 0}, extent[2] = {count, cols};
    Handle fileSpace(H5Dget_space(set.id()), H5Sclose, "selecting in " + name);
    check(H5Sselect_hyperslab(fileSpace.id(), H5S_SELECT_SET, start, nullptr, extent, nullptr), "selecting in " + name);
    Handle memSpace(H5Screate_simple(cols == 1 ? 1 : 2, extent, nullptr), H5Sclose, "creating a memory space for " + name);
    check(H5Dwrite(set.id(), nativeType<T>(), memSpace.id(), fileSpace.id(), H5P_DEFAULT, buffer.data()), "writing " + name);
  }
}

std::vector<std::size_t> dimensions(hid_t set, const std::string& name) {
  Handle space(H5Dget_space(set), H5Sclose, "reading the shape of " + name);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) fail("reading the rank of " + name);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr) < 0) fail("reading the shape of " + name);
  return {dims.begin(), dims.end()};
}

template <typename T>
std::vector<T> readTyped(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape) {
  const std::string full = nameOf(parent) + (nameOf(parent) == "/" ? "" : "/") + name;
  if (!exists(parent, name)) throw H5Error("it has no dataset " + full);
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + full);
  const std::vector<std::size_t> dims = dimensions(set.id(), full);
  if (!shape.empty()) {
    bool fits = dims.size() == shape.size();
    for (std::size_t k = 0; fits && k < dims.size(); ++k) fits = shape[k] == 0 || shape[k] == dims[k];
    if (!fits) throw H5Error(fmt::format("its dataset {} has the shape {}, not {}", full, shapeText(dims), shapeText(shape)));
  }
  std::size_t count = 1;
  for (std::size_t d : dims) count *= d;
  std::vector<T> out(count);
  if (count > 0) {
    check(H5Dread(set.id(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + full);
  }
  return out;
}

}  // namespace

H5Error::H5Error(const std::string& what) : std::runtime_error("HDF5: " + what), problem(what) {}

Handle::Handle(hid_t id, Closer closer, const std::string& what) : m_id(id), m_closer(closer) {
  if (id < 0) fail(what);
}

Handle::~Handle() {
  if (m_id >= 0 && m_closer) m_closer(m_id);
}

Handle::Handle(Handle&& other) noexcept : m_id(other.m_id), m_closer(other.m_closer) { other.m_id = -1; }

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    if (m_id >= 0 && m_closer) m_closer(m_id);
    m_id = other.m_id;
    m_closer = other.m_closer;
    other.m_id = -1;
  }
  return *this;
}

File::File(const std::filesystem::path& path, Mode mode) : m_path(path.string()) {
  if (mode != Mode::Create) checkBeforeReading(path);
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "creating file access properties");
  check(H5Pset_libver_bounds(access.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "pinning the file format");
  check(H5Pset_metadata_read_attempts(access.id(), kMetadataReadAttempts), "bounding the metadata read attempts");
  hid_t id = -1;
  if (mode == Mode::Create) {
    id = H5Fcreate(m_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id());
  } else {
    // Read-only opens are SWMR reads: they also open a file that is being written, or whose writer was
    // killed (up to its last flush).
    id = H5Fopen(m_path.c_str(), mode == Mode::ReadOnly ? (H5F_ACC_RDONLY | H5F_ACC_SWMR_READ) : H5F_ACC_RDWR,
                 access.id());
  }
  m_file = Handle(id, H5Fclose, (mode == Mode::Create ? "creating " : "opening ") + m_path);
}

void File::startSwmr() { check(H5Fstart_swmr_write(m_file.id()), "starting SWMR writing on " + m_path); }

void File::flush() { check(H5Fflush(m_file.id(), H5F_SCOPE_GLOBAL), "flushing " + m_path); }

void File::close() {
  if (!m_file) return;
  // With a group, dataset or attribute of the file still open, H5Fclose only defers the real close (the last
  // flush, the superblock's final write) to that object's release, where a failure (a full disk) goes unseen:
  // a file whose close is checked must have every other handle closed first.
  const ssize_t open = H5Fget_obj_count(m_file.id(), H5F_OBJ_ALL & ~H5F_OBJ_FILE);
  if (open != 0) {
    throw std::logic_error(fmt::format("closing {}: {} of its objects are still open (close them first, or the "
                                       "close's errors go unseen)", m_path, open));
  }
  // H5Fclose releases the identifier even when its last writes fail: the handle must not close it again.
  check(H5Fclose(m_file.release()), "closing " + m_path);
}

bool exists(hid_t parent, const std::string& path) {
  std::string partial;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    partial = path.substr(0, slash == std::string::npos ? path.size() : slash);
    if (!partial.empty() && partial != "/") {
      const htri_t found = H5Lexists(parent, partial.c_str(), H5P_DEFAULT);
      if (found < 0) fail("looking up " + partial);
      if (found == 0) return false;
      if (slash != std::string::npos) {
        // A path goes on only through a group ("edges/value" where edges is a dataset, as in older files: no).
        const hid_t object = H5Oopen(parent, partial.c_str(), H5P_DEFAULT);
        if (object < 0) fail("opening " + partial);
        const bool group = H5Iget_type(object) == H5I_GROUP;
        H5Oclose(object);
        if (!group) return false;
      }
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

Handle requireGroup(hid_t parent, const std::string& path) {
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = path.find('/', start);
    const std::string partial = path.substr(0, slash == std::string::npos ? path.size() : slash);
    if (!partial.empty() && H5Lexists(parent, partial.c_str(), H5P_DEFAULT) <= 0) {
      Handle g(H5Gcreate2(parent, partial.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "creating group " + partial);
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return Handle(H5Gopen2(parent, path.c_str(), H5P_DEFAULT), H5Gclose, "opening group " + path);
}

void writeAttribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "creating a string type");
  check(H5Tset_size(type.id(), std::max<std::size_t>(value.size(), 1)), "sizing a string type");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "creating a scalar space");
  if (H5Aexists(object, name.c_str()) > 0) check(H5Adelete(object, name.c_str()), "replacing attribute " + name);
  Handle attribute(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   "creating attribute " + name);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attribute.id(), type.id(), padded.data()), "writing attribute " + name);
}

namespace {
template <typename T>
void writeScalarAttribute(hid_t object, const std::string& name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "creating a scalar space");
  if (H5Aexists(object, name.c_str()) > 0) check(H5Adelete(object, name.c_str()), "replacing attribute " + name);
  Handle attribute(H5Acreate2(object, name.c_str(), nativeType<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "creating attribute " + name);
  check(H5Awrite(attribute.id(), nativeType<T>(), &value), "writing attribute " + name);
}
}  // namespace

void writeAttribute(hid_t object, const std::string& name, double value) { writeScalarAttribute(object, name, value); }

void writeAttribute(hid_t object, const std::string& name, std::int64_t value) {
  writeScalarAttribute(object, name, value);
}

void writeAttribute(hid_t object, const std::string& name, const std::vector<int>& value) {
  const hsize_t dims[1] = {value.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "creating an attribute space");
  if (H5Aexists(object, name.c_str()) > 0) check(H5Adelete(object, name.c_str()), "replacing attribute " + name);
  Handle attribute(H5Acreate2(object, name.c_str(), H5T_NATIVE_INT, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   "creating attribute " + name);
  check(H5Awrite(attribute.id(), H5T_NATIVE_INT, value.data()), "writing attribute " + name);
}

void writeAttribute(hid_t object, const std::string& name, const std::vector<std::string>& value) {
  std::size_t width = 1;
  for (const auto& v : value) width = std::max(width, v.size());
  std::string packed(width * value.size(), '\0');
  for (std::size_t k = 0; k < value.size(); ++k) packed.replace(k * width, value[k].size(), value[k]);
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "creating a string type");
  check(H5Tset_size(type.id(), width), "sizing a string type");
  const hsize_t dims[1] = {value.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "creating an attribute space");
  if (H5Aexists(object, name.c_str()) > 0) check(H5Adelete(object, name.c_str()), "replacing attribute " + name);
  Handle attribute(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   "creating attribute " + name);
  check(H5Awrite(attribute.id(), type.id(), packed.data()), "writing attribute " + name);
}

std::string readStringAttribute(hid_t object, const std::string& name) {
  Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "opening attribute " + name);
  Handle type(H5Aget_type(attribute.id()), H5Tclose, "reading the type of attribute " + name);
  const std::size_t size = H5Tget_size(type.id());
  std::string out(size, '\0');
  check(H5Aread(attribute.id(), type.id(), out.data()), "reading attribute " + name);
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

std::vector<std::string> readStringsAttribute(hid_t object, const std::string& name) {
  Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "opening attribute " + name);
  Handle type(H5Aget_type(attribute.id()), H5Tclose, "reading the type of attribute " + name);
  Handle space(H5Aget_space(attribute.id()), H5Sclose, "reading the shape of attribute " + name);
  if (H5Tis_variable_str(type.id()) > 0) throw H5Error("HDF5: attribute " + name + " holds variable-length strings");
  const hssize_t count = H5Sget_simple_extent_npoints(space.id());
  if (count < 0) throw H5Error("HDF5: reading the size of attribute " + name + " failed");
  const std::size_t width = H5Tget_size(type.id());
  std::string packed(width * static_cast<std::size_t>(count), '\0');
  check(H5Aread(attribute.id(), type.id(), packed.data()), "reading attribute " + name);
  std::vector<std::string> out;
  for (hssize_t k = 0; k < count; ++k) {
    std::string v = packed.substr(static_cast<std::size_t>(k) * width, width);
    while (!v.empty() && v.back() == '\0') v.pop_back();
    out.push_back(v);
  }
  return out;
}

double readDoubleAttribute(hid_t object, const std::string& name) {
  Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "opening attribute " + name);
  double value = 0.0;
  check(H5Aread(attribute.id(), H5T_NATIVE_DOUBLE, &value), "reading attribute " + name);
  return value;
}

std::int64_t readIntAttribute(hid_t object, const std::string& name) {
  Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "opening attribute " + name);
  std::int64_t value = 0;
  check(H5Aread(attribute.id(), H5T_NATIVE_INT64, &value), "reading attribute " + name);
  return value;
}

void writeDataset(hid_t parent, const std::string& name, const std::vector<double>& values, std::size_t cols) {
  writeTyped(parent, name, values.data(), values.size(), cols);
}
void writeDataset(hid_t parent, const std::string& name, const double* values, std::size_t count) {
  writeTyped(parent, name, values, count, 1);
}
void writeWidened(hid_t parent, const std::string& name, const std::uint8_t* values, std::size_t count) {
  writeTyped(parent, name, values, count, 1, H5T_NATIVE_INT64);
}
void writeInSlices(hid_t parent, const std::string& name, std::size_t rows, std::size_t cols,
                   const std::function<void(std::size_t, std::size_t, double*)>& fill) {
  writeTypedInSlices<double>(parent, name, rows, cols, fill);
}
void writeInSlices(hid_t parent, const std::string& name, std::size_t rows,
                   const std::function<void(std::size_t, std::size_t, std::int64_t*)>& fill) {
  writeTypedInSlices<std::int64_t>(parent, name, rows, 1, fill);
}
void writeDataset(hid_t parent, const std::string& name, const std::vector<float>& values, std::size_t cols) {
  writeTyped(parent, name, values.data(), values.size(), cols);
}
void writeDataset(hid_t parent, const std::string& name, const std::vector<std::int64_t>& values, std::size_t cols) {
  writeTyped(parent, name, values.data(), values.size(), cols);
}
void writeDataset(hid_t parent, const std::string& name, const std::vector<std::uint32_t>& values, std::size_t cols) {
  writeTyped(parent, name, values.data(), values.size(), cols);
}
void writeDataset(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& values, std::size_t cols) {
  writeTyped(parent, name, values.data(), values.size(), cols);
}
std::vector<double> readDoubles(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape) {
  return readTyped<double>(parent, name, shape);
}
std::vector<float> readFloats(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape) {
  return readTyped<float>(parent, name, shape);
}
std::vector<std::int64_t> readIntegers(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape) {
  return readTyped<std::int64_t>(parent, name, shape);
}
std::vector<std::uint32_t> readUnsigned(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape) {
  return readTyped<std::uint32_t>(parent, name, shape);
}
std::vector<std::uint8_t> readBytes(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape) {
  return readTyped<std::uint8_t>(parent, name, shape);
}

std::vector<std::size_t> shapeOf(hid_t parent, const std::string& name) {
  if (!exists(parent, name)) throw H5Error("it has no dataset " + nameOf(parent) + "/" + name);
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  return dimensions(set.id(), name);
}

std::string nameOf(hid_t object) {
  const ssize_t size = H5Iget_name(object, nullptr, 0);
  if (size <= 0) return "?";
  std::string name(static_cast<std::size_t>(size), '\0');
  H5Iget_name(object, name.data(), name.size() + 1);
  return name;
}

void hardLink(hid_t location, const std::string& target, const std::string& name) {
  check(H5Lcreate_hard(location, target.c_str(), location, name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
        "linking " + name + " to " + target);
}

void writeRowView(hid_t parent, const std::string& name, hid_t type, const std::string& source, std::size_t row,
                  const std::vector<std::size_t>& rowShape) {
  std::vector<hsize_t> viewDims(rowShape.begin(), rowShape.end());
  std::vector<hsize_t> sourceDims{row + 1}, start{row}, count{1};
  for (std::size_t d : rowShape) {
    sourceDims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  Handle view(H5Screate_simple(static_cast<int>(viewDims.size()), viewDims.data(), nullptr), H5Sclose,
              "creating the dataspace of " + name);
  Handle from(H5Screate_simple(static_cast<int>(sourceDims.size()), sourceDims.data(), nullptr), H5Sclose,
              "creating the source dataspace of " + name);
  check(H5Sselect_hyperslab(from.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "selecting row " + std::to_string(row) + " of " + source);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "creating properties for " + name);
  check(H5Pset_virtual(plist.id(), view.id(), ".", source.c_str(), from.id()), "mapping " + name + " to " + source);
  Handle set(H5Dcreate2(parent, name.c_str(), type, view.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT), H5Dclose,
             "creating the view " + name);
}

Appendable::Appendable(hid_t parent, const std::string& name, hid_t type, std::vector<std::size_t> rowShape,
                       std::size_t chunkRows, std::size_t sliceRows)
    : m_type(type), m_shape(std::move(rowShape)), m_name(nameOf(parent) + "/" + name) {
  const int rank = 1 + static_cast<int>(m_shape.size());
  for (std::size_t d : m_shape) m_rowSize *= d;
  std::vector<hsize_t> dims{0}, maxDims{H5S_UNLIMITED}, chunk{std::max<std::size_t>(chunkRows, 1)};
  for (std::size_t d : m_shape) {
    dims.push_back(d);
    maxDims.push_back(d);
    chunk.push_back(d);
  }
  if (sliceRows > 0 && !m_shape.empty()) chunk[1] = std::clamp<hsize_t>(sliceRows, 1, std::max<hsize_t>(m_shape[0], 1));
  Handle space(H5Screate_simple(rank, dims.data(), maxDims.data()), H5Sclose, "creating the dataspace of " + name);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "creating properties for " + name);
  check(H5Pset_chunk(plist.id(), rank, chunk.data()), "chunking " + name);
  check(H5Pset_shuffle(plist.id()), "shuffle filter for " + name);
  check(H5Pset_deflate(plist.id(), 4), "deflate filter for " + name);
  check(H5Pset_fletcher32(plist.id()), "checksum filter for " + name);
  m_dataset = Handle(H5Dcreate2(parent, name.c_str(), type, space.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT),
                     H5Dclose, "creating dataset " + name);
}

void Appendable::append(const void* rows, std::size_t count) {
  if (count == 0) return;
  const int rank = 1 + static_cast<int>(m_shape.size());
  std::vector<hsize_t> newDims{m_rows + count}, start{m_rows}, extent{count};
  for (std::size_t d : m_shape) {
    newDims.push_back(d);
    start.push_back(0);
    extent.push_back(d);
  }
  check(H5Dset_extent(m_dataset.id(), newDims.data()), "growing " + m_name);
  Handle fileSpace(H5Dget_space(m_dataset.id()), H5Sclose, "selecting in " + m_name);
  check(H5Sselect_hyperslab(fileSpace.id(), H5S_SELECT_SET, start.data(), nullptr, extent.data(), nullptr),
        "selecting in " + m_name);
  Handle memSpace(H5Screate_simple(rank, extent.data(), nullptr), H5Sclose, "creating a memory space for " + m_name);
  check(H5Dwrite(m_dataset.id(), m_type, memSpace.id(), fileSpace.id(), H5P_DEFAULT, rows), "appending to " + m_name);
  m_rows += count;
}

void Appendable::grow() {
  std::vector<hsize_t> newDims{m_rows + 1};
  for (std::size_t d : m_shape) newDims.push_back(d);
  check(H5Dset_extent(m_dataset.id(), newDims.data()), "growing " + m_name);
  ++m_rows;
}

void Appendable::writeSlice(std::size_t begin, std::size_t count, const void* values) {
  if (count == 0) return;
  if (m_rows == 0 || m_shape.empty() || begin + count > m_shape[0]) throw H5Error("writing a slice past the end of " + m_name);
  const int rank = 1 + static_cast<int>(m_shape.size());
  std::vector<hsize_t> start{m_rows - 1, begin}, extent{1, count};
  for (std::size_t k = 1; k < m_shape.size(); ++k) {
    start.push_back(0);
    extent.push_back(m_shape[k]);
  }
  Handle fileSpace(H5Dget_space(m_dataset.id()), H5Sclose, "selecting in " + m_name);
  check(H5Sselect_hyperslab(fileSpace.id(), H5S_SELECT_SET, start.data(), nullptr, extent.data(), nullptr),
        "selecting in " + m_name);
  Handle memSpace(H5Screate_simple(rank, extent.data(), nullptr), H5Sclose, "creating a memory space for " + m_name);
  check(H5Dwrite(m_dataset.id(), m_type, memSpace.id(), fileSpace.id(), H5P_DEFAULT, values), "writing a slice of " + m_name);
}

void Appendable::flush() { check(H5Dflush(m_dataset.id()), "flushing " + m_name); }

}  // namespace booming::io::h5
