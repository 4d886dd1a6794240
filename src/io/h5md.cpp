#include "io/h5md.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include "io/errors.hpp"
#include "io/text_file.hpp"

namespace booming::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kCreatorVersion = "0.4";

// Our quantities are in reduced units (lengths in d, times in sqrt(d/g), masses in m). H5MD's "unit" attribute
// (its units module) takes SI symbols only: "m" would be the metre, "d" a bare prefix, and a reader that knows it
// (MDAnalysis) refuses the file. So no dataset carries "unit": each states its reduced unit in "reduced_unit", and
// /parameters states the system; H5MD readers see quantities without units, which is what they are to them.
constexpr const char* kUnitAttribute = "reduced_unit";

void writeH5mdHeader(hid_t file) {
  h5::Handle root = h5::requireGroup(file, "h5md");
  h5::writeAttribute(root.id(), "version", std::vector<int>{1, 1});
  h5::Handle author = h5::requireGroup(file, "h5md/author");
  h5::writeAttribute(author.id(), "name", std::string("booming"));
  h5::Handle creator = h5::requireGroup(file, "h5md/creator");
  h5::writeAttribute(creator.id(), "name", std::string("booming"));
  h5::writeAttribute(creator.id(), "version", std::string(kCreatorVersion));
  h5::Handle parameters = h5::requireGroup(file, "parameters");
  h5::writeAttribute(parameters.id(), "unit_system",
                     std::string("reduced: lengths in d, times in sqrt(d/g), masses in m, g = 1; each dataset states its "
                                 "unit in its attribute reduced_unit (none carries H5MD's unit attribute, which takes SI "
                                 "symbols)"));
  h5::writeAttribute(parameters.id(), "unit_length", std::string("d (nominal grain diameter)"));
  h5::writeAttribute(parameters.id(), "unit_time", std::string("sqrt(d/g)"));
  h5::writeAttribute(parameters.id(), "unit_mass", std::string("m (mass of a grain of diameter d)"));
}

void unit(hid_t object, const std::string& value) { h5::writeAttribute(object, kUnitAttribute, value); }

void unit(hid_t parent, const std::string& dataset, const std::string& value) {
  h5::Handle set(H5Dopen2(parent, dataset.c_str(), H5P_DEFAULT), H5Dclose, "opening " + dataset);
  unit(set.id(), value);
}

// /particles/all/box without its edges: every side periodic but z where it is open (the chute).
void writeBox(hid_t file, const std::string& group, const core::Box& box) {
  h5::Handle g = h5::requireGroup(file, group);
  h5::writeAttribute(g.id(), "dimension", std::int64_t{3});
  h5::writeAttribute(g.id(), "boundary",
                     std::vector<std::string>{"periodic", "periodic", box.periodicZ() ? "periodic" : "none"});
}

// One sample of the box's edges, as the rows of a 3 x 3 matrix: H5MD also takes a cuboid as a vector (lx, ly, lz),
// but MDAnalysis (2.4) reads a box only from the matrix. Where z is open H5MD makes its edge a placeholder; ours is
// twice the height of the highest grain's top (`top`, d), so that a tool which takes every side as periodic
// (MDAnalysis does) finds every grain inside the box and no pair of grains nearer through an image in z than
// directly.
std::array<double, 9> edgesOf(const core::Box& box, double top) {
  const double lz = box.periodicZ() ? box.lz : std::max(1.0, 2.0 * top);
  return {box.lx, 0.0, 0.0, 0.0, box.ly, 0.0, 0.0, 0.0, lz};
}

// The box as written by writeBox and the edges' first sample (or, in files written before 0.4, the edges vector).
core::Box readBox(hid_t group, const std::string& file) {
  const bool matrix = h5::exists(group, "edges/value");
  const auto edges = h5::readDoubles(group, matrix ? "edges/value" : "edges");
  if (edges.size() < (matrix ? 9u : 3u)) throw FormatError(file + ": the box edges are not a 3-vector or a 3 x 3 matrix");
  const auto boundary = h5::readStringsAttribute(group, "boundary");
  core::Box box;
  box.lx = edges[0];
  box.ly = matrix ? edges[4] : edges[1];
  box.lz = boundary.size() == 3 && boundary[2] == "none" ? 0.0 : (matrix ? edges[8] : edges[2]);
  return box;
}

void split(const std::vector<double>& in, core::Column<double>& a, core::Column<double>& b, core::Column<double>& c) {
  const std::size_t n = in.size() / 3;
  a.resize(n);
  b.resize(n);
  c.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = in[3 * i];
    b[i] = in[3 * i + 1];
    c[i] = in[3 * i + 2];
  }
}

}  // namespace

fs::path previousCheckpoint(const fs::path& path) {
  return path.parent_path() / (path.stem().string() + ".prev" + path.extension().string());
}

namespace {

void writeStateFile(const fs::path& temporary, const SavedState& s, const core::Particles& p) {
  h5::File file(temporary, h5::Mode::Create);
  // Every group, dataset and attribute handle is closed before the file: H5Fclose with objects still open only
  // defers the real close (the last flush, the superblock's final write) to the last handle's release, whose
  // failure (a full disk) nobody would see, and a damaged checkpoint would be renamed over the last whole one.
  {
    writeH5mdHeader(file.id());
    writeBox(file.id(), "particles/all/box", s.box);
    h5::Handle all = h5::requireGroup(file.id(), "particles/all");
    h5::writeDataset(all.id(), "id", p.id);
    h5::writeWidened(all.id(), "species", p.type.data(), p.type.size());
    h5::writeWidened(all.id(), "fixed", p.fixed.data(), p.fixed.size());
    h5::writeDataset(all.id(), "radius", p.radius.data(), p.radius.size());
    h5::writeDataset(all.id(), "mass", p.mass.data(), p.mass.size());
    unit(all.id(), "radius", "d");
    unit(all.id(), "mass", "m");
    // The moving quantities as time-dependent elements of one sample, sharing position's step and time: H5MD
    // readers (MDAnalysis) read position, velocity, force and the box only in that form.
    h5::Handle position = h5::requireGroup(all.id(), "position");
    h5::writeDataset(position.id(), "step", std::vector<std::int64_t>{s.step});
    h5::writeDataset(position.id(), "time", std::vector<double>{s.time});
    unit(position.id(), "time", "sqrt(d/g)");
    const std::size_t n = p.size();
    // Each vector interleaved and written a slice of kSlice grains at a time, each slice its own chunk: a large
    // bed's checkpoint holds neither an interleaved copy of its columns nor chunk buffers of a whole frame.
    constexpr std::size_t kSlice = 16384;
    std::vector<double> slice(3 * std::min(std::max<std::size_t>(n, 1), kSlice));
    auto sample = [&](const std::string& name, const core::Column<double>& a, const core::Column<double>& b,
                      const core::Column<double>& c, const char* u) {
      h5::Handle g = h5::requireGroup(all.id(), name);
      h5::Appendable value(g.id(), "value", H5T_NATIVE_DOUBLE, {n, 3}, 1, kSlice);
      value.grow();
      for (std::size_t begin = 0; begin < n; begin += kSlice) {
        const std::size_t count = std::min(kSlice, n - begin);
        for (std::size_t k = 0; k < count; ++k) {
          slice[3 * k] = a[begin + k];
          slice[3 * k + 1] = b[begin + k];
          slice[3 * k + 2] = c[begin + k];
        }
        value.writeSlice(begin, count, slice.data());
      }
      unit(value.id(), u);
      if (name == "position") return;
      h5::hardLink(all.id(), "position/step", name + "/step");
      h5::hardLink(all.id(), "position/time", name + "/time");
    };
    sample("position", p.x, p.y, p.z, "d");
    sample("velocity", p.vx, p.vy, p.vz, "sqrt(g d)");
    sample("angular_velocity", p.wx, p.wy, p.wz, "sqrt(g/d)");
    sample("force", p.fx, p.fy, p.fz, "m g");
    sample("torque", p.tx, p.ty, p.tz, "m g d");
    double top = 0.0;
    for (std::size_t i = 0; i < n; ++i) top = std::max(top, p.z[i] + p.radius[i]);
    const auto edges = edgesOf(s.box, top);
    h5::Handle box = h5::requireGroup(all.id(), "box/edges");
    h5::Appendable edgesValue(box.id(), "value", H5T_NATIVE_DOUBLE, {3, 3}, 1);
    edgesValue.append(edges.data(), 1);
    unit(edgesValue.id(), "d");
    h5::hardLink(all.id(), "position/step", "box/edges/step");
    h5::hardLink(all.id(), "position/time", "box/edges/time");

    // The contact history written a chunk at a time from the state's list (no second copy of it).
    h5::Handle contacts = h5::requireGroup(file.id(), "booming/contacts");
    const auto& history = s.history;
    h5::writeInSlices(contacts.id(), "id_a", history.size(), [&](std::size_t begin, std::size_t count, std::int64_t* out) {
      for (std::size_t k = 0; k < count; ++k) out[k] = history[begin + k].idA;
    });
    h5::writeInSlices(contacts.id(), "id_b", history.size(), [&](std::size_t begin, std::size_t count, std::int64_t* out) {
      for (std::size_t k = 0; k < count; ++k) out[k] = history[begin + k].idB;
    });
    h5::writeInSlices(contacts.id(), "shear", history.size(), 3, [&](std::size_t begin, std::size_t count, double* out) {
      for (std::size_t k = 0; k < count; ++k) std::copy(history[begin + k].shear.begin(), history[begin + k].shear.end(), out + 3 * k);
    });
    unit(contacts.id(), "shear", "d");

    h5::Handle run = h5::requireGroup(file.id(), "booming");
    h5::writeAttribute(run.id(), "format", std::string("booming state 2"));
    h5::writeAttribute(run.id(), "step", s.step);
    h5::writeAttribute(run.id(), "time", s.time);
    h5::writeAttribute(run.id(), "scene", s.scene);
    h5::Handle numbers = h5::requireGroup(file.id(), "booming/numbers");
    for (const auto& [k, v] : s.numbers) h5::writeAttribute(numbers.id(), k, v);
    h5::Handle strings = h5::requireGroup(file.id(), "booming/strings");
    for (const auto& [k, v] : s.strings) h5::writeAttribute(strings.id(), k, v);
    if (s.neighbours) {
      h5::Handle list = h5::requireGroup(file.id(), "booming/neighbour_list");
      h5::writeDataset(list.id(), "row_start", s.neighbours->rowStart);
      h5::writeDataset(list.id(), "partner", s.neighbours->partner);
      h5::writeDataset(list.id(), "image", s.neighbours->image);
      h5::writeDataset(list.id(), "hold", s.neighbours->hold, 3);
      h5::writeAttribute(list.id(), "hold_scale", s.neighbours->holdScale);
      h5::writeAttribute(list.id(), "skin", s.neighbours->skin);
      h5::writeAttribute(list.id(), "meaning", std::string("the Verlet list at its last rebuild, grains in the saved order: "
                                                           "slots [row_start[i], row_start[i+1]) pair grain i with partner, "
                                                           "across periodic image code image; hold: positions then (d); "
                                                           "skin: the skin it was built with (d)"));
    }
  }
  file.close();
}

}  // namespace

void writeState(const fs::path& path, const SavedState& s) { writeState(path, s, s.particles); }

void writeState(const fs::path& path, const SavedState& s, const core::Particles& particles) {
  writeState(path, s, particles, Previous::Keep);
}

void replaceKeepingPrevious(const fs::path& from, const fs::path& path) {
  // The file being replaced becomes PATH.prev: a hard link to it renamed over the older one, then `from` renamed
  // over `path`, so that both names hold a whole state at every moment.
  std::error_code ec;
  if (fs::exists(path, ec)) {
    const fs::path previous = previousCheckpoint(path);
    const fs::path link = previous.string() + ".tmp";
    fs::remove(link, ec);
    fs::create_hard_link(path, link, ec);
    if (ec) fs::copy_file(path, link, fs::copy_options::overwrite_existing);  // a file system without hard links
    renameFile(link, previous);
  }
  renameFile(from, path);
  syncFolder(path.parent_path().empty() ? fs::path(".") : path.parent_path());
}

void writeState(const fs::path& path, const SavedState& s, const core::Particles& particles, Previous previous) {
  const fs::path temporary = path.string() + ".tmp";
  try {
    writeStateFile(temporary, s, particles);
    syncFile(temporary);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);  // a half checkpoint would only take room; the last whole one is kept
    throw;
  }
  if (previous == Previous::Keep) {
    replaceKeepingPrevious(temporary, path);
    return;
  }
  renameFile(temporary, path);
  syncFolder(path.parent_path().empty() ? fs::path(".") : path.parent_path());
}

std::string damageAdvice(const fs::path& file) {
  const std::string name = file.filename().string();
  const fs::path parent = file.parent_path();
  const std::string folder = parent.empty() ? std::string(".") : parent.string();
  if (parent.filename() == "reproduce" && parent.parent_path().filename() == "assets") {
    return fmt::format("restore the shipped state (git checkout -- {}) or prepare it again (scripts/prepare-reproduce {})",
                       file.string(), file.stem().string());
  }
  if (name == "state.h5" || name == "state.prev.h5") {
    return fmt::format("booming run --resume {0} continues an unfinished run from the checkpoint before it ({0}/state.prev.h5); "
                       "otherwise run the scene again (booming run SCENE -o {0} --force)",
                       folder);
  }
  if (name == "series.h5" || name == "trajectory.h5") {
    return fmt::format("the run's record is lost: run its scene again (booming run SCENE -o {} --force)", folder);
  }
  if (name == "spectrum.h5") return fmt::format("write it again: booming analyse {} --force", folder);
  return "replace it with an intact copy";
}

namespace {

std::vector<std::string> attributeNames(hid_t object) {
  std::vector<std::string> names;
  H5O_info_t info;
  if (H5Oget_info2(object, &info, H5O_INFO_NUM_ATTRS) < 0) throw h5::H5Error("reading the attributes of " + h5::nameOf(object) + " failed");
  for (hsize_t k = 0; k < info.num_attrs; ++k) {
    const ssize_t size = H5Aget_name_by_idx(object, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (size < 0) throw h5::H5Error("reading the attribute names of " + h5::nameOf(object) + " failed");
    std::string name(static_cast<std::size_t>(size), '\0');
    H5Aget_name_by_idx(object, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

}  // namespace

namespace {

constexpr const char* kStateFormat = "booming state 2";  // "booming state 1" (plain datasets) still reads

// A problem inside one of our files: h5::H5Error's words, which the readers turn into DamagedFileError.
[[noreturn]] void damaged(const std::string& problem) { throw h5::H5Error(problem); }

template <typename T>
void requireFinite(const std::vector<T>& values, const std::string& dataset) {
  for (const T v : values) {
    if (!std::isfinite(v)) damaged("its dataset " + dataset + " holds non-finite values");
  }
}

SavedState readStateFile(const fs::path& path) {
  h5::File file(path, h5::Mode::ReadOnly);
  if (!h5::exists(file.id(), "booming/contacts") || !h5::exists(file.id(), "particles/all/position")) {
    throw FormatError(path.string() + ": not a booming state.h5 (no /booming/contacts or /particles/all/position)");
  }
  SavedState s;
  h5::Handle run(H5Gopen2(file.id(), "booming", H5P_DEFAULT), H5Gclose, "opening /booming");
  if (H5Aexists(run.id(), "format") > 0) {
    const std::string format = h5::readStringAttribute(run.id(), "format");
    if (format != kStateFormat && format != "booming state 1") {
      throw FormatError(fmt::format("{}: a state of the format '{}', which this build does not read (it reads '{}'): use "
                                    "the booming that wrote it",
                                    path.string(), format, kStateFormat));
    }
  }
  h5::Handle all(H5Gopen2(file.id(), "particles/all", H5P_DEFAULT), H5Gclose, "opening /particles/all");
  h5::Handle boxGroup(H5Gopen2(file.id(), "particles/all/box", H5P_DEFAULT), H5Gclose, "opening the box");
  s.box = readBox(boxGroup.id(), path.string());
  requireFinite(std::vector<double>{s.box.lx, s.box.ly, s.box.lz}, "/particles/all/box/edges");
  core::Particles& p = s.particles;
  p.id = h5::readIntegers(all.id(), "id", {0});
  const std::size_t n = p.id.size();
  const auto species = h5::readIntegers(all.id(), "species", {n});
  const auto fixed = h5::readIntegers(all.id(), "fixed", {n});
  p.type.assign(species.begin(), species.end());
  p.fixed.assign(fixed.begin(), fixed.end());
  for (const char* name : {"position", "velocity", "angular_velocity", "force", "torque"}) {
    // The one sample of the element (1 x N x 3), or (states written before 0.4) a plain N x 3 dataset.
    const std::string which = name;
    const bool element = h5::exists(all.id(), which + "/value");
    const auto values = element ? h5::readDoubles(all.id(), which + "/value", {1, n, 3}) : h5::readDoubles(all.id(), which, {n, 3});
    requireFinite(values, "/particles/all/" + which + (element ? "/value" : ""));
    if (which == "position") split(values, p.x, p.y, p.z);
    if (which == "velocity") split(values, p.vx, p.vy, p.vz);
    if (which == "angular_velocity") split(values, p.wx, p.wy, p.wz);
    if (which == "force") split(values, p.fx, p.fy, p.fz);
    if (which == "torque") split(values, p.tx, p.ty, p.tz);
  }
  const auto radius = h5::readDoubles(all.id(), "radius", {n});
  const auto mass = h5::readDoubles(all.id(), "mass", {n});
  p.radius.assign(radius.begin(), radius.end());
  p.mass.assign(mass.begin(), mass.end());
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.radius[i] > 0.0) || !(p.mass[i] > 0.0) || !std::isfinite(p.radius[i]) || !std::isfinite(p.mass[i])) {
      damaged(fmt::format("grain {} has radius {} and mass {}: both must be positive numbers", p.id[i], p.radius[i], p.mass[i]));
    }
    if (fixed[i] != 0 && fixed[i] != 1) damaged(fmt::format("grain {} has fixed = {}, not 0 or 1", p.id[i], fixed[i]));
  }
  std::vector<std::int64_t> ids = p.id;
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) damaged("two grains have the same id");
  h5::Handle contacts(H5Gopen2(file.id(), "booming/contacts", H5P_DEFAULT), H5Gclose, "opening the contacts");
  const auto a = h5::readIntegers(contacts.id(), "id_a", {0});
  const auto b = h5::readIntegers(contacts.id(), "id_b", {a.size()});
  const auto shear = a.empty() ? std::vector<double>{} : h5::readDoubles(contacts.id(), "shear", {a.size(), 3});
  requireFinite(shear, "/booming/contacts/shear");
  s.history.resize(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    s.history[k] = {a[k], b[k], {shear[3 * k], shear[3 * k + 1], shear[3 * k + 2]}};
  }
  s.step = h5::readIntAttribute(run.id(), "step");
  s.time = h5::readDoubleAttribute(run.id(), "time");
  s.scene = h5::readStringAttribute(run.id(), "scene");
  h5::Handle numbers(H5Gopen2(file.id(), "booming/numbers", H5P_DEFAULT), H5Gclose, "opening /booming/numbers");
  for (const auto& name : attributeNames(numbers.id())) s.numbers[name] = h5::readDoubleAttribute(numbers.id(), name);
  h5::Handle strings(H5Gopen2(file.id(), "booming/strings", H5P_DEFAULT), H5Gclose, "opening /booming/strings");
  for (const auto& name : attributeNames(strings.id())) s.strings[name] = h5::readStringAttribute(strings.id(), name);
  if (h5::exists(file.id(), "booming/neighbour_list")) {
    h5::Handle list(H5Gopen2(file.id(), "booming/neighbour_list", H5P_DEFAULT), H5Gclose, "opening /booming/neighbour_list");
    core::NeighbourList l;
    l.rowStart = h5::readUnsigned(list.id(), "row_start", {n + 1});
    l.partner = h5::readUnsigned(list.id(), "partner", {0});
    l.image = h5::readBytes(list.id(), "image", {l.partner.size()});
    l.hold = n == 0 ? std::vector<float>{} : h5::readFloats(list.id(), "hold", {n, 3});
    l.holdScale = h5::readDoubleAttribute(list.id(), "hold_scale");
    // Files before 2026-12-22 have no skin: 0, unknown, and such a list is rebuilt rather than restored.
    l.skin = H5Aexists(list.id(), "skin") > 0 ? h5::readDoubleAttribute(list.id(), "skin") : 0.0;
    s.neighbours = std::move(l);
  }
  return s;
}

}  // namespace

SavedState readState(const fs::path& path) {
  if (!fs::exists(path)) throw FormatError(path.string() + ": no such state file");
  try {
    return readStateFile(path);
  } catch (const h5::H5Error& e) {
    throw DamagedFileError(path, e.problem, damageAdvice(path));
  }
}

namespace {

struct SeriesName {
  const char* name;
  const char* unit;
  double core::BedSample::*member;
};

constexpr SeriesName kScalars[] = {
    {"ke_translational", "m g d per mobile grain", &core::BedSample::keTranslational},
    {"ke_rotational", "m g d per mobile grain", &core::BedSample::keRotational},
    {"vz_bed", "sqrt(g d)", &core::BedSample::vzBed},
    {"vz_top", "sqrt(g d)", &core::BedSample::vzTop},
    {"z_com", "d", &core::BedSample::zCom},
    {"vx_bed", "sqrt(g d)", &core::BedSample::vxBed},
    {"energy_gravity", "m g d, all grains, since the run stage began", &core::BedSample::energyGravity},
    {"energy_parameters", "m g d, all grains, since the run stage began", &core::BedSample::energyParameters},
    {"energy_kinetic", "m g d, all grains, now", &core::BedSample::energyKinetic},
    {"energy_elastic", "m g d, all grains, now (normal springs)", &core::BedSample::energyElastic},
    {"energy_damping", "m g d, all grains, since the run stage began", &core::BedSample::energyDamping},
    {"energy_tangential", "m g d, all grains, since the run stage began", &core::BedSample::energyTangential},
    {"energy_residual", "m g d, all grains: gravity + parameters - (kinetic + elastic - start) - damping - tangential", &core::BedSample::energyResidual},
};

// Depth profiles: one value per bin of height.
struct LayeredName {
  const char* name;
  const char* unit;
  std::vector<double> core::BedSample::*member;
  const char* description;
};

const LayeredName kLayered[] = {
    {"vz_layers", "sqrt(g d)", &core::BedSample::vzLayers, "mean vz of the mobile grains (0 where a bin is empty)"},
    {"vx_layers", "sqrt(g d)", &core::BedSample::vxLayers,
     "mean vx (downslope) of the mobile grains: the velocity profile (0 where a bin is empty)"},
    {"phi_layers", "", &core::BedSample::phiLayers,
     "solid fraction: the volume of every grain (fixed ones included; exact sphere slices) within the bin over "
     "the bin's volume lx ly w"},
    {"temperature_layers", "g d", &core::BedSample::temperatureLayers,
     "granular temperature: the mobile grains' velocity variance about the bin's mean velocity, averaged over x, y "
     "and z (0 for bins with fewer than two grains)"},
    {"stress_xx_layers", "m g / d^2", &core::BedSample::stressXxLayers,
     "stress xx, compressive positive: contacts (f_x d_x shared over the bins along each centre-to-centre segment) "
     "plus the mobile grains' momentum flux about the bin's mean velocity, over lx ly w"},
    {"stress_yy_layers", "m g / d^2", &core::BedSample::stressYyLayers, "stress yy, the same way"},
    {"stress_zz_layers", "m g / d^2", &core::BedSample::stressZzLayers,
     "stress zz, the same way: the weight of what lies above, cos theta, in a steady uniform flow"},
    {"stress_xz_layers", "m g / d^2", &core::BedSample::stressXzLayers,
     "stress xz (f_x d_z): minus the downslope force per area across a horizontal plane from the material above; "
     "-stress_xz / stress_zz = tan theta in a steady uniform flow"},
};

}  // namespace

SeriesWriter::SeriesWriter(const fs::path& path, std::size_t layers, double layerWidth, bool resume,
                           std::size_t keepRows)
    : m_layers(layers) {
  const bool copy = resume && fs::exists(path);
  const fs::path target = copy ? fs::path(path.string() + ".tmp") : path;
  struct Column {
    std::vector<double> value, time;
    std::vector<std::int64_t> step;
  };
  std::map<std::string, Column> old;
  if (copy) {
    try {
      h5::File previous(path, h5::Mode::ReadOnly);
      std::vector<std::string> names;
      for (const auto& l : kLayered) names.emplace_back(l.name);
      for (const auto& scalar : kScalars) names.emplace_back(scalar.name);
      for (const auto& name : names) {
        const std::string group = "observables/" + name;
        if (!h5::exists(previous.id(), group)) continue;
        h5::Handle g(H5Gopen2(previous.id(), group.c_str(), H5P_DEFAULT), H5Gclose, "opening " + group);
        old[name] = {h5::readDoubles(g.id(), "value"), h5::readDoubles(g.id(), "time"), h5::readIntegers(g.id(), "step")};
      }
    } catch (const h5::H5Error& e) {
      throw DamagedFileError(path, e.problem, damageAdvice(path));
    }
  }
  m_file = std::make_unique<h5::File>(target, h5::Mode::Create);
  writeH5mdHeader(m_file->id());
  auto add = [&](const std::string& name, std::vector<std::size_t> shape, const std::string& unitText) {
    h5::Handle group = h5::requireGroup(m_file->id(), "observables/" + name);
    // Chunks of about 8-16 kB: every flush (each kFlushSeconds, for the readers that follow the run) compresses
    // the chunks being filled again, and 1024 rows of a layered value were 300 kB each (2.5% of a run stage).
    const std::size_t columns = shape.empty() ? 1 : shape[0];
    const std::size_t chunkRows = std::clamp<std::size_t>(2048 / columns, 16, 1024);
    Element e{h5::Appendable(group.id(), "value", H5T_NATIVE_DOUBLE, shape, chunkRows),
              h5::Appendable(group.id(), "step", H5T_NATIVE_INT64, {}, 1024),
              h5::Appendable(group.id(), "time", H5T_NATIVE_DOUBLE, {}, 1024), {}};
    unit(e.value.id(), unitText);
    unit(e.time.id(), "sqrt(d/g)");
    h5::writeAttribute(e.value.id(), "averaging",
                       std::string(name.rfind("energy_", 0) == 0
                                       ? "the value at time (the energy ledger; NaN when integration.energy_audit = off)"
                                       : "mean over the sampling interval ending at time (of the bed observed every k-th step, "
                                         "at least 10 per collision time: docs/protocol.md)"));
    if (copy && !old.count(name) && !old.empty()) {
      // A series written before this observable existed: NaN rows to keep the columns aligned.
      const std::size_t width = shape.empty() ? 1 : shape[0];
      const std::vector<double> nan(width, std::numeric_limits<double>::quiet_NaN());
      const auto& t = old.begin()->second;
      for (std::size_t r = 0; r < keepRows && r < t.time.size(); ++r) {
        e.value.append(nan.data(), 1);
        e.step.append(&t.step[r], 1);
        e.time.append(&t.time[r], 1);
      }
      m_rows = std::min(keepRows, t.time.size());
    } else if (copy) {
      const auto& [value, time, step] = old[name];
      const std::size_t width = shape.empty() ? 1 : shape[0];
      const std::size_t rows = std::min({keepRows, time.size(), step.size(), value.size() / width});
      if (rows < keepRows) {
        throw FormatError(fmt::format("{}: {} has {} rows, fewer than the {} the checkpoint counts", path.string(),
                                      name, rows, keepRows));
      }
      e.value.append(value.data(), rows);
      e.step.append(step.data(), rows);
      e.time.append(time.data(), rows);
      m_rows = rows;
    }
    m_elements.emplace(name, std::move(e));
  };
  for (const auto& s : kScalars) add(s.name, {}, s.unit);
  for (const auto& l : kLayered) {
    add(l.name, {layers}, l.unit);
    h5::Handle group = h5::requireGroup(m_file->id(), std::string("observables/") + l.name);
    h5::writeAttribute(group.id(), "layer_width", layerWidth);
    h5::writeAttribute(group.id(), "description",
                       fmt::format("column k: {} with k w <= z < (k+1) w, w = layer_width (d)", l.description));
  }
  if (copy) {
    m_file->flush();
    fs::rename(target, path);
  }
  m_file->startSwmr();
}

void SeriesWriter::append(std::int64_t step, double time, const core::BedSample& sample) {
  for (const auto& s : kScalars) m_elements.at(s.name).held.push_back(sample.*(s.member));
  for (const auto& l : kLayered) {
    std::vector<double>& held = m_elements.at(l.name).held;
    const std::vector<double>& row = sample.*(l.member);
    const std::size_t from = held.size();
    held.resize(from + m_layers, 0.0);
    std::copy_n(row.begin(), std::min(row.size(), m_layers), held.begin() + static_cast<std::ptrdiff_t>(from));
  }
  m_heldSteps.push_back(step);
  m_heldTimes.push_back(time);
  ++m_rows;
  if (m_heldSteps.size() >= kBlockRows) writeHeld();
}

void SeriesWriter::writeHeld() {
  const std::size_t rows = m_heldSteps.size();
  if (rows == 0) return;
  for (auto& [name, e] : m_elements) {
    e.value.append(e.held.data(), rows);
    e.step.append(m_heldSteps.data(), rows);
    e.time.append(m_heldTimes.data(), rows);
    e.held.clear();
  }
  m_heldSteps.clear();
  m_heldTimes.clear();
}

void SeriesWriter::flush() {
  writeHeld();
  for (auto& [name, e] : m_elements) {
    e.value.flush();
    e.step.flush();
    e.time.flush();
  }
}

SeriesWriter::~SeriesWriter() {
  try {
    writeHeld();
  } catch (const std::exception&) {
    // flush() reports it; a writer dropped unflushed (an exception already on its way) loses its held rows.
  }
}

namespace {

// One observable of an open series.h5 (whole rows only); throws h5::H5Error on damage.
SeriesColumn readColumn(hid_t file, const std::string& name) {
  const std::string group = "observables/" + name;
  h5::Handle g(H5Gopen2(file, group.c_str(), H5P_DEFAULT), H5Gclose, "opening " + group);
  SeriesColumn c;
  const std::vector<std::size_t> shape = h5::shapeOf(g.id(), "value");
  if (shape.empty() || shape.size() > 2) damaged("its dataset /" + group + "/value is not one row per sample");
  c.value = h5::readDoubles(g.id(), "value");
  c.time = h5::readDoubles(g.id(), "time", {0});
  c.columns = shape.size() == 2 ? shape[1] : 1;
  // A run killed mid-write may hold a row more in one dataset than in the other: keep the whole rows.
  const std::size_t rows = std::min(c.time.size(), c.value.size() / std::max<std::size_t>(c.columns, 1));
  c.time.resize(rows);
  c.value.resize(rows * c.columns);
  return c;
}

}  // namespace

SeriesColumn readSeries(const fs::path& path, const std::string& name) {
  try {
    h5::File file(path, h5::Mode::ReadOnly);
    if (!h5::exists(file.id(), "observables/" + name)) throw FormatError(path.string() + ": no observable " + name);
    return readColumn(file.id(), name);
  } catch (const h5::H5Error& e) {
    throw DamagedFileError(path, e.problem, damageAdvice(path));
  }
}

std::map<std::string, SeriesColumn> readSeriesFile(const fs::path& path) {
  try {
    h5::File file(path, h5::Mode::ReadOnly);
    std::map<std::string, SeriesColumn> columns;
    const auto read = [&](const std::string& name) {
      if (h5::exists(file.id(), "observables/" + name)) columns[name] = readColumn(file.id(), name);
    };
    for (const auto& s : kScalars) read(s.name);
    for (const auto& l : kLayered) read(l.name);
    return columns;
  } catch (const h5::H5Error& e) {
    throw DamagedFileError(path, e.problem, damageAdvice(path));
  }
}

TrajectoryWriter::TrajectoryWriter(const fs::path& path, const core::Particles& p, const core::Box& box, bool resume,
                                   std::size_t keepFrames)
    : m_path(path), m_box(box), m_grains(p.size()) {
  const bool copy = resume && fs::exists(path);
  const fs::path target = copy ? fs::path(path.string() + ".tmp") : path;
  std::vector<float> oldPosition, oldVelocity;
  std::vector<std::int64_t> oldSteps;
  if (copy) {
    try {
      h5::File previous(path, h5::Mode::ReadOnly);
      h5::Handle pos(H5Gopen2(previous.id(), "particles/all/position", H5P_DEFAULT), H5Gclose, "opening position");
      h5::Handle vel(H5Gopen2(previous.id(), "particles/all/velocity", H5P_DEFAULT), H5Gclose, "opening velocity");
      oldPosition = h5::readFloats(pos.id(), "value", {0, m_grains, 3});
      oldVelocity = h5::readFloats(vel.id(), "value", {0, m_grains, 3});
      oldSteps = h5::readIntegers(pos.id(), "step");
      m_times = h5::readDoubles(pos.id(), "time");
    } catch (const h5::H5Error& e) {
      throw DamagedFileError(path, e.problem, damageAdvice(path));
    }
    const std::size_t frame = 3 * m_grains;
    const std::size_t have = std::min({oldSteps.size(), m_times.size(), oldPosition.size() / std::max<std::size_t>(frame, 1),
                                       oldVelocity.size() / std::max<std::size_t>(frame, 1)});
    if (have < keepFrames) {
      throw FormatError(fmt::format("{}: {} frames, fewer than the {} the checkpoint counts", path.string(), have,
                                    keepFrames));
    }
    m_times.resize(keepFrames);
  }
  m_file = std::make_unique<h5::File>(target, h5::Mode::Create);
  m_byId.resize(p.size());
  std::iota(m_byId.begin(), m_byId.end(), 0u);
  std::sort(m_byId.begin(), m_byId.end(), [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  writeH5mdHeader(m_file->id());
  h5::Handle all = h5::requireGroup(m_file->id(), "particles/all");
  std::vector<std::int64_t> ids(p.size());
  m_radius.resize(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    ids[k] = p.id[m_byId[k]];
    m_radius[k] = p.radius[m_byId[k]];
  }
  std::vector<std::int64_t> fixed(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) fixed[k] = p.fixed[m_byId[k]];
  h5::writeDataset(all.id(), "id", ids);
  h5::writeDataset(all.id(), "radius", m_radius);
  h5::writeDataset(all.id(), "fixed", fixed);
  unit(all.id(), "radius", "d");
  h5::Handle pos = h5::requireGroup(m_file->id(), "particles/all/position");
  h5::Handle vel = h5::requireGroup(m_file->id(), "particles/all/velocity");
  const std::size_t chunk = std::max<std::size_t>(1, 262144 / (3 * std::max<std::size_t>(m_grains, 1)));
  m_position = h5::Appendable(pos.id(), "value", H5T_NATIVE_FLOAT, {m_grains, 3}, chunk);
  m_step = h5::Appendable(pos.id(), "step", H5T_NATIVE_INT64, {}, 256);
  m_time = h5::Appendable(pos.id(), "time", H5T_NATIVE_DOUBLE, {}, 256);
  m_velocity = h5::Appendable(vel.id(), "value", H5T_NATIVE_FLOAT, {m_grains, 3}, chunk);
  unit(m_position.id(), "d");
  unit(m_velocity.id(), "sqrt(g d)");
  unit(m_time.id(), "sqrt(d/g)");
  // The box changes in time only in its placeholder for an open z (edgesOf); H5MD wants a time-dependent box
  // to share position's step and time, and MDAnalysis reads no other box.
  writeBox(m_file->id(), "particles/all/box", box);
  h5::Handle edges = h5::requireGroup(m_file->id(), "particles/all/box/edges");
  m_edges = h5::Appendable(edges.id(), "value", H5T_NATIVE_DOUBLE, {3, 3}, 256);
  unit(m_edges.id(), "d");
  for (const char* element : {"velocity", "box/edges"}) {
    h5::hardLink(all.id(), "position/step", std::string(element) + "/step");
    h5::hardLink(all.id(), "position/time", std::string(element) + "/time");
  }
  if (copy && keepFrames > 0) {
    m_position.append(oldPosition.data(), keepFrames);
    m_velocity.append(oldVelocity.data(), keepFrames);
    m_step.append(oldSteps.data(), keepFrames);
    m_time.append(m_times.data(), keepFrames);
    for (std::size_t f = 0; f < keepFrames; ++f) appendEdges(oldPosition.data() + 3 * m_grains * f);
    m_frames = keepFrames;
  }
  if (copy) {
    m_file->flush();
    fs::rename(target, path);
  }
  m_file->startSwmr();
}

void TrajectoryWriter::appendEdges(const float* position) {
  double top = 0.0;
  for (std::size_t k = 0; k < m_grains; ++k) top = std::max(top, static_cast<double>(position[3 * k + 2]) + m_radius[k]);
  const auto edges = edgesOf(m_box, top);
  m_edges.append(edges.data(), 1);
}

void TrajectoryWriter::append(std::int64_t step, double time, const core::Particles& p) {
  assert(m_file && "append after finish");
  m_buffer.resize(3 * m_grains);
  auto fill = [&](const core::Column<double>& a, const core::Column<double>& b, const core::Column<double>& c) {
    for (std::size_t k = 0; k < m_grains; ++k) {
      const std::uint32_t i = m_byId[k];
      m_buffer[3 * k] = static_cast<float>(a[i]);
      m_buffer[3 * k + 1] = static_cast<float>(b[i]);
      m_buffer[3 * k + 2] = static_cast<float>(c[i]);
    }
  };
  // The engine re-sorts grains by cell: map ids to the current order.
  m_byId.resize(p.size());
  std::iota(m_byId.begin(), m_byId.end(), 0u);
  std::sort(m_byId.begin(), m_byId.end(), [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  fill(p.x, p.y, p.z);
  m_position.append(m_buffer.data(), 1);
  appendEdges(m_buffer.data());
  fill(p.vx, p.vy, p.vz);
  m_velocity.append(m_buffer.data(), 1);
  m_step.append(&step, 1);
  m_time.append(&time, 1);
  ++m_frames;
  m_times.push_back(time);
}

void TrajectoryWriter::flush() {
  if (!m_file) return;
  for (auto* a : {&m_position, &m_step, &m_time, &m_velocity, &m_edges}) a->flush();
}

void TrajectoryWriter::finish() {
  if (!m_file) return;
  flush();
  for (auto* a : {&m_position, &m_step, &m_time, &m_velocity, &m_edges}) *a = h5::Appendable();
  m_file.reset();
  // Out of SWMR mode, the file can take new objects: each frame of position and velocity as its own (N, 3)
  // dataset. Only a whole dataset reads in every ParaView XDMF reader: the Xdmf3 ones load no points from a
  // HyperSlab of the (frames, N, 3) value (they ask a slab for its number type before reading it, and it has none).
  {
    h5::File file(m_path, h5::Mode::ReadWrite);
    for (const char* element : {"position", "velocity"}) {
      h5::Handle frames = h5::requireGroup(file.id(), std::string("booming/frames/") + element);
      h5::writeAttribute(frames.id(), "description",
                         fmt::format("dataset k: frame k of /particles/all/{}/value (a virtual dataset: no copy), "
                                     "for trajectory.xdmf",
                                     element));
      const std::string source = std::string("/particles/all/") + element + "/value";
      for (std::size_t f = 0; f < m_frames; ++f) {
        h5::writeRowView(frames.id(), std::to_string(f), H5T_NATIVE_FLOAT, source, f, {m_grains, 3});
      }
    }
  }
  writeXdmf();
}

void TrajectoryWriter::writeXdmf() const {
  const fs::path xdmf = fs::path(m_path).replace_extension(".xdmf");
  const std::string h5 = m_path.filename().string();
  const std::string n = std::to_string(m_grains);
  auto item = [&](const std::string& dataset, const std::string& dimensions, int precision) {
    return fmt::format("     <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"{}\" Format=\"HDF\">{}:{}"
                       "</DataItem>\n",
                       dimensions, precision, h5, dataset);
  };
  std::string out = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
                    "  <Grid Name=\"bed\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t f = 0; f < m_frames; ++f) {
    const std::string frame = std::to_string(f);
    out += "   <Grid Name=\"frame" + frame + "\" GridType=\"Uniform\">\n";
    out += fmt::format("    <Time Value=\"{:.17g}\"/>\n", m_times[f]);
    out += "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\"/>\n";
    out += "    <Geometry GeometryType=\"XYZ\">\n" + item("/booming/frames/position/" + frame, n + " 3", 4) +
           "    </Geometry>\n";
    out += "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n" +
           item("/booming/frames/velocity/" + frame, n + " 3", 4) + "    </Attribute>\n";
    out += "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
           item("/particles/all/radius", n, 8) + "    </Attribute>\n";
    out += "   </Grid>\n";
  }
  out += "  </Grid>\n </Domain>\n</Xdmf>\n";
  writeTextAtomically(xdmf, out);
}

TrajectoryReader::TrajectoryReader(const fs::path& path) : m_path(path) {
  if (!fs::exists(path)) {
    throw FormatError(path.string() + ": no trajectory: run the scene with output.frame_interval > 0 "
                      "(e.g. --set output.frame_interval=0.025)");
  }
  try {
    m_file = std::make_unique<h5::File>(path, h5::Mode::ReadOnly);
    if (!h5::exists(m_file->id(), "particles/all/position/value")) {
      throw FormatError(path.string() + ": not a booming trajectory.h5 (no /particles/all/position/value)");
    }
    h5::Handle all(H5Gopen2(m_file->id(), "particles/all", H5P_DEFAULT), H5Gclose, "opening /particles/all");
    h5::Handle pos(H5Gopen2(m_file->id(), "particles/all/position", H5P_DEFAULT), H5Gclose, "opening position");
    h5::Handle box(H5Gopen2(m_file->id(), "particles/all/box", H5P_DEFAULT), H5Gclose, "opening the box");
    m_radius = h5::readDoubles(all.id(), "radius", {0});
    const std::size_t n = m_radius.size();
    m_fixed = h5::exists(all.id(), "fixed") ? h5::readIntegers(all.id(), "fixed", {n}) : std::vector<std::int64_t>(n, 0);
    m_times = h5::readDoubles(pos.id(), "time", {0});
    m_steps = h5::readIntegers(pos.id(), "step", {0});
    m_box = readBox(box.id(), path.string());
    // A run killed mid-write may hold more times than complete frames: keep the complete ones.
    const std::vector<std::size_t> shape = h5::shapeOf(pos.id(), "value");
    const std::vector<std::size_t> velocity = h5::shapeOf(m_file->id(), "particles/all/velocity/value");
    if (shape.size() != 3 || shape[1] != n || shape[2] != 3 || velocity.size() != 3 || velocity[1] != n || velocity[2] != 3) {
      damaged(fmt::format("its frames are not {} grains x 3 (position/value and velocity/value)", n));
    }
    m_times.resize(std::min({m_times.size(), m_steps.size(), shape[0], velocity[0]}));
    m_position = openFrames(m_file->id(), "particles/all/position/value");
    m_velocity = openFrames(m_file->id(), "particles/all/velocity/value");
  } catch (const h5::H5Error& e) {
    throw DamagedFileError(path, e.problem, damageAdvice(path));
  }
}

// A trajectory's frames dataset, opened once with a chunk cache that holds two of its chunks: frames are read
// one by one and a chunk holds several (36 of 2400 grains), so each chunk is decompressed and checksummed once, not
// once for every frame in it (a dataset opened per frame starts with an empty cache).
h5::Handle TrajectoryReader::openFrames(hid_t file, const char* name) {
  hsize_t chunkBytes = 0;
  {
    h5::Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, std::string("opening ") + name);
    h5::Handle create(H5Dget_create_plist(set.id()), H5Pclose, "reading the frames' layout");
    h5::Handle type(H5Dget_type(set.id()), H5Tclose, "reading the frames' type");
    hsize_t dims[3] = {0, 0, 0};
    if (H5Pget_layout(create.id()) == H5D_CHUNKED && H5Pget_chunk(create.id(), 3, dims) == 3) {
      chunkBytes = dims[0] * dims[1] * dims[2] * H5Tget_size(type.id());
    }
  }
  h5::Handle access(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose, "setting the frames' chunk cache");
  // Between HDF5's default 1 MiB and 256 MiB (a damaged file's chunk shape must not ask for more; a chunk larger
  // than the cache is read past it, as before).
  const double wanted = 2.0 * static_cast<double>(chunkBytes);
  const std::size_t cache = static_cast<std::size_t>(std::clamp(wanted, double(1 << 20), double(1 << 28)));
  if (H5Pset_chunk_cache(access.id(), 521, cache, 1.0) < 0) throw h5::H5Error(std::string("setting the chunk cache of ") + name);
  return h5::Handle(H5Dopen2(file, name, access.id()), H5Dclose, std::string("opening ") + name);
}

void TrajectoryReader::frame(std::size_t k, std::vector<float>& position, std::vector<float>& velocity) const {
  const std::size_t n = grains();
  position.resize(3 * n);
  velocity.resize(3 * n);
  try {
    using Frames = std::tuple<const h5::Handle&, const char*, std::vector<float>*>;
    for (const auto& [set, name, out] : {Frames{m_position, "particles/all/position/value", &position},
                                         Frames{m_velocity, "particles/all/velocity/value", &velocity}}) {
      h5::Handle space(H5Dget_space(set.id()), H5Sclose, "selecting a frame");
      const hsize_t start[3] = {k, 0, 0};
      const hsize_t count[3] = {1, n, 3};
      if (H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0) {
        damaged("selecting frame " + std::to_string(k) + " failed");
      }
      h5::Handle memory(H5Screate_simple(3, count, nullptr), H5Sclose, "creating a frame space");
      if (H5Dread(set.id(), H5T_NATIVE_FLOAT, memory.id(), space.id(), H5P_DEFAULT, out->data()) < 0) {
        damaged(fmt::format("frame {} of /{} does not read (bytes were overwritten)", k, name));
      }
    }
  } catch (const h5::H5Error& e) {
    throw DamagedFileError(m_path, e.problem, damageAdvice(m_path));
  }
}

const SeriesColumn& RunRecord::column(const std::string& name) const {
  const auto found = series.find(name);
  if (found == series.end()) throw FormatError((dir / "series.h5").string() + ": no observable " + name);
  return found->second;
}

RunRecord loadRun(const fs::path& dir) {
  if (!fs::exists(dir / "series.h5")) {
    throw std::runtime_error(dir.string() + " holds no series.h5: run a scene there first (booming run)");
  }
  RunRecord run;
  run.dir = dir;
  run.state = readState(dir / "state.h5");
  run.series = readSeriesFile(dir / "series.h5");
  return run;
}

}  // namespace booming::io
