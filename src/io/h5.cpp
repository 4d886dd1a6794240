#include "io/h5.hpp"

#include <algorithm>

namespace booming::io::h5 {

namespace {

// HDF5 prints its own error stack by default; we report through exceptions instead.
struct SilenceErrors {
  SilenceErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceErrors kSilence;

void check(herr_t status, const std::string& what) {
  if (status < 0) throw H5Error("HDF5: " + what + " failed");
}

template <typename T>
hid_t nativeType();
template <>
hid_t nativeType<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t nativeType<float>() { return H5T_NATIVE_FLOAT; }
template <>
hid_t nativeType<std::int64_t>() { return H5T_NATIVE_INT64; }

template <typename T>
void writeTyped(hid_t parent, const std::string& name, const std::vector<T>& values, std::size_t cols) {
  cols = std::max<std::size_t>(cols, 1);
  const hsize_t rows = values.size() / cols;
  const hsize_t dims[2] = {rows, cols};
  const int rank = cols == 1 ? 1 : 2;
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "creating the dataspace of " + name);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "creating properties for " + name);
  if (rows >= 1024) {
    const hsize_t chunk[2] = {std::min<hsize_t>(rows, 65536 / cols + 1), cols};
    check(H5Pset_chunk(plist.id(), rank, chunk), "chunking " + name);
    check(H5Pset_shuffle(plist.id()), "shuffle filter for " + name);
    check(H5Pset_deflate(plist.id(), 4), "deflate filter for " + name);
  }
  Handle set(H5Dcreate2(parent, name.c_str(), nativeType<T>(), space.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT),
             H5Dclose, "creating dataset " + name);
  if (rows > 0) {
    check(H5Dwrite(set.id(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "writing " + name);
  }
}

template <typename T>
std::vector<T> readTyped(hid_t parent, const std::string& name) {
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  Handle space(H5Dget_space(set.id()), H5Sclose, "reading the shape of " + name);
  const hssize_t count = H5Sget_simple_extent_npoints(space.id());
  if (count < 0) throw H5Error("HDF5: reading the size of " + name + " failed");
  std::vector<T> out(static_cast<std::size_t>(count));
  if (count > 0) {
    check(H5Dread(set.id(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + name);
  }
  return out;
}

}  // namespace

Handle::Handle(hid_t id, Closer closer, const std::string& what) : m_id(id), m_closer(closer) {
  if (id < 0) throw H5Error("HDF5: " + what + " failed");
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
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "creating file access properties");
  check(H5Pset_libver_bounds(access.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "pinning the file format");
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

bool exists(hid_t parent, const std::string& path) {
  std::string partial;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    partial = path.substr(0, slash == std::string::npos ? path.size() : slash);
    if (!partial.empty() && partial != "/" && H5Lexists(parent, partial.c_str(), H5P_DEFAULT) <= 0) return false;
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
  writeTyped(parent, name, values, cols);
}
void writeDataset(hid_t parent, const std::string& name, const std::vector<float>& values, std::size_t cols) {
  writeTyped(parent, name, values, cols);
}
void writeDataset(hid_t parent, const std::string& name, const std::vector<std::int64_t>& values, std::size_t cols) {
  writeTyped(parent, name, values, cols);
}
std::vector<double> readDoubles(hid_t parent, const std::string& name) { return readTyped<double>(parent, name); }
std::vector<float> readFloats(hid_t parent, const std::string& name) { return readTyped<float>(parent, name); }
std::vector<std::int64_t> readIntegers(hid_t parent, const std::string& name) {
  return readTyped<std::int64_t>(parent, name);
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
                       std::size_t chunkRows)
    : m_type(type), m_shape(std::move(rowShape)), m_name(name) {
  const int rank = 1 + static_cast<int>(m_shape.size());
  for (std::size_t d : m_shape) m_rowSize *= d;
  std::vector<hsize_t> dims{0}, maxDims{H5S_UNLIMITED}, chunk{std::max<std::size_t>(chunkRows, 1)};
  for (std::size_t d : m_shape) {
    dims.push_back(d);
    maxDims.push_back(d);
    chunk.push_back(d);
  }
  Handle space(H5Screate_simple(rank, dims.data(), maxDims.data()), H5Sclose, "creating the dataspace of " + name);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "creating properties for " + name);
  check(H5Pset_chunk(plist.id(), rank, chunk.data()), "chunking " + name);
  check(H5Pset_shuffle(plist.id()), "shuffle filter for " + name);
  check(H5Pset_deflate(plist.id(), 4), "deflate filter for " + name);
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

void Appendable::flush() { check(H5Dflush(m_dataset.id()), "flushing " + m_name); }

}  // namespace booming::io::h5
