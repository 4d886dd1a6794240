#include "io/lammps_data.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "core/units.hpp"

namespace booming::io {

namespace {

// Line reader over plain or gzip files (zlib reads both), stripping CR LF.
class LineReader {
 public:
  explicit LineReader(const std::filesystem::path& path) : m_path(path.string()) {
    m_file = gzopen(m_path.c_str(), "rb");
    if (m_file == nullptr) {
      throw FormatError(m_path + ": cannot open (" + std::strerror(errno) + "): check the path");
    }
    gzbuffer(m_file, 1 << 17);
  }
  ~LineReader() { gzclose(m_file); }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  bool next(std::string& line) {
    line.clear();
    char buffer[4096];
    bool any = false;
    while (gzgets(m_file, buffer, sizeof buffer) != nullptr) {
      any = true;
      line.append(buffer);
      if (!line.empty() && line.back() == '\n') break;
    }
    if (!any) {
      int code = 0;
      const char* message = gzerror(m_file, &code);
      if (code != Z_OK && code != Z_STREAM_END) {
        throw FormatError(m_path + ": read error after line " + std::to_string(m_line) + ": " + message);
      }
      return false;
    }
    ++m_line;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    return true;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(m_path + ":" + std::to_string(m_line) + ": " + what);
  }
  int lineNumber() const { return m_line; }
  const std::string& path() const { return m_path; }

 private:
  std::string m_path;
  gzFile m_file = nullptr;
  int m_line = 0;
};

std::string stripComment(const std::string& line) {
  const auto hash = line.find('#');
  std::string s = hash == std::string::npos ? line : line.substr(0, hash);
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string token;
  while (in >> token) out.push_back(token);
  return out;
}

double toDouble(const LineReader& reader, const std::string& token, const char* what) {
  double value = 0.0;
  const char* begin = token.data();
  const char* end = begin + token.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
    reader.fail(std::string("expected a number for ") + what + ", got '" + token + "'");
  }
  return value;
}

std::int64_t toInteger(const LineReader& reader, const std::string& token, const char* what) {
  std::int64_t value = 0;
  const char* begin = token.data();
  const char* end = begin + token.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end) {
    reader.fail(std::string("expected an integer for ") + what + ", got '" + token + "'");
  }
  return value;
}

bool isSectionName(const std::string& s) {
  static const char* names[] = {"Atoms", "Velocities", "Masses", "Bonds", "Angles", "Dihedrals", "Impropers",
                                "Pair Coeffs", "Ellipsoids", "Lines", "Triangles", "Bodies"};
  for (const char* n : names) {
    if (s == n) return true;
  }
  return false;
}

}  // namespace

namespace {

// The header: the atom count and the box bounds (into `data`); returns the first section's name.
std::string readHeader(LineReader& reader, LammpsData& data, std::int64_t& atomCount) {
  atomCount = -1;
  bool haveX = false, haveY = false, haveZ = false;
  double xhi = 0.0, yhi = 0.0;
  std::string section, line;
  while (reader.next(line)) {
    const std::string s = stripComment(line);
    if (s.empty()) continue;
    if (isSectionName(s)) {
      section = s;
      break;
    }
    const auto t = split(s);
    if (t.size() == 2 && t[1] == "atoms") {
      atomCount = toInteger(reader, t[0], "the atom count");
      if (atomCount < 0) reader.fail("negative atom count");
    } else if (t.size() == 4 && t[2] == "xlo" && t[3] == "xhi") {
      data.xlo = toDouble(reader, t[0], "xlo");
      xhi = toDouble(reader, t[1], "xhi");
      haveX = true;
    } else if (t.size() == 4 && t[2] == "ylo" && t[3] == "yhi") {
      data.ylo = toDouble(reader, t[0], "ylo");
      yhi = toDouble(reader, t[1], "yhi");
      haveY = true;
    } else if (t.size() == 4 && t[2] == "zlo" && t[3] == "zhi") {
      data.zlo = toDouble(reader, t[0], "zlo");
      data.zhi = toDouble(reader, t[1], "zhi");
      haveZ = true;
    } else if (t.size() == 6 && t[3] == "xy") {
      reader.fail("triclinic boxes (xy xz yz) are not supported: use an orthogonal box");
    } else if (t.size() >= 2 && (t.back() == "types" || t.back() == "bonds" || t.back() == "angles" ||
                                 t.back() == "dihedrals" || t.back() == "impropers" || t.back() == "ellipsoids" ||
                                 t.back() == "lines" || t.back() == "triangles" || t.back() == "bodies")) {
      // Counts the engine does not need.
    } else {
      reader.fail("unrecognised header line '" + s + "'");
    }
  }
  if (atomCount < 0) reader.fail("missing 'N atoms' header line");
  if (!haveX || !haveY || !haveZ) reader.fail("missing box bounds (xlo xhi, ylo yhi, zlo zhi) in the header");
  if (section.empty()) reader.fail("no Atoms section");
  data.box.lx = xhi - data.xlo;
  data.box.ly = yhi - data.ylo;
  if (!(data.box.lx > 0.0) || !(data.box.ly > 0.0)) reader.fail("box bounds must have xhi > xlo and yhi > ylo");
  return section;
}

// Room made ahead for a count a header announces: the count itself up to a million rows, so that a damaged
// header ("900000000 atoms") cannot ask for gigabytes before a line is read; past it the rows read decide, and
// the section's check names the mismatch.
std::size_t reservationFor(std::int64_t announced) {
  constexpr std::int64_t kMostReserved = 1 << 20;
  return static_cast<std::size_t>(std::clamp<std::int64_t>(announced, 0, kMostReserved));
}

// id -> index, as one sorted array (sorted when the Atoms section ends): no per-node heap allocations.
using IdIndex = std::vector<std::pair<std::int64_t, std::size_t>>;

std::int64_t findId(const IdIndex& index, std::int64_t id) {
  const auto it = std::lower_bound(index.begin(), index.end(), std::make_pair(id, std::size_t{0}));
  return it != index.end() && it->first == id ? static_cast<std::int64_t>(it->second) : -1;
}

// One line of the Atoms section (atom_style sphere), appended to data.particles.
void readAtom(const LineReader& reader, const std::vector<std::string>& t, LammpsData& data, IdIndex& index) {
  if (t.size() != 7 && t.size() != 10) {
    reader.fail("an Atoms line of atom_style sphere has 7 or 10 columns (id type diameter density x y z "
                "[ix iy iz]), this one has " + std::to_string(t.size()));
  }
  const std::int64_t id = toInteger(reader, t[0], "the atom id");
  const std::int64_t type = toInteger(reader, t[1], "the atom type");
  const double diameter = toDouble(reader, t[2], "the diameter");
  const double density = toDouble(reader, t[3], "the density");
  if (!(diameter > 0.0)) reader.fail("the diameter must be positive (point particles are not supported)");
  if (!(density > 0.0)) reader.fail("the density must be positive");
  if (type < 1 || type > 255) reader.fail("atom types must be in 1..255");
  const double x = toDouble(reader, t[4], "x") - data.xlo;
  const double y = toDouble(reader, t[5], "y") - data.ylo;
  const double z = toDouble(reader, t[6], "z") - data.zlo;
  const bool fixed = std::find(data.fixedTypes.begin(), data.fixedTypes.end(), static_cast<int>(type)) !=
                     data.fixedTypes.end();
  core::Particles& p = data.particles;
  index.emplace_back(id, p.size());
  p.add(id, x, y, z, diameter / 2.0, core::sphereMass(diameter, density), fixed, static_cast<std::uint8_t>(type));
}

// One line of the Velocities section, for an atom of the Atoms section.
void readVelocity(const LineReader& reader, const std::vector<std::string>& t, const IdIndex& index, core::Particles& p) {
  if (t.size() != 7) {
    reader.fail("a Velocities line of atom_style sphere has 7 columns (id vx vy vz wx wy wz), this one has " +
                std::to_string(t.size()));
  }
  const std::int64_t id = toInteger(reader, t[0], "the atom id");
  const std::int64_t found = findId(index, id);
  if (found < 0) reader.fail("velocity for atom id " + std::to_string(id) + " that has no Atoms line");
  const auto i = static_cast<std::size_t>(found);
  p.vx[i] = toDouble(reader, t[1], "vx");
  p.vy[i] = toDouble(reader, t[2], "vy");
  p.vz[i] = toDouble(reader, t[3], "vz");
  p.wx[i] = toDouble(reader, t[4], "wx");
  p.wy[i] = toDouble(reader, t[5], "wy");
  p.wz[i] = toDouble(reader, t[6], "wz");
}

// A whole section's checks once it ends: every atom once, as many rows as the header announced.
void checkSection(const LineReader& reader, const std::string& section, int sectionLine, std::int64_t rows,
                  std::int64_t atomCount, IdIndex& index) {
  if (section == "Atoms") {
    std::sort(index.begin(), index.end());
    for (std::size_t k = 1; k < index.size(); ++k) {
      if (index[k].first == index[k - 1].first) {
        throw FormatError(reader.path() + ": atom id " + std::to_string(index[k].first) +
                          " appears twice in the Atoms section");
      }
    }
    if (rows != atomCount) {
      throw FormatError(reader.path() + ":" + std::to_string(sectionLine) + ": the Atoms section has " +
                        std::to_string(rows) + " lines but the header announces " + std::to_string(atomCount) +
                        " atoms (truncated file?)");
    }
  } else if (section == "Velocities" && rows != atomCount) {
    throw FormatError(reader.path() + ":" + std::to_string(sectionLine) + ": the Velocities section has " +
                      std::to_string(rows) + " lines for " + std::to_string(atomCount) +
                      " atoms (truncated file?)");
  }
}

// Wraps positions into the periodic box.
void wrapIntoBox(core::Particles& p, const core::Box& box) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] -= std::floor(p.x[i] / box.lx) * box.lx;
    p.y[i] -= std::floor(p.y[i] / box.ly) * box.ly;
    if (p.x[i] >= box.lx) p.x[i] -= box.lx;
    if (p.y[i] >= box.ly) p.y[i] -= box.ly;
  }
}

}  // namespace

LammpsData readLammpsData(const std::filesystem::path& path, const std::vector<int>& fixedTypes) {
  LineReader reader(path);
  LammpsData data;
  data.fixedTypes = fixedTypes;
  std::string line;
  if (!reader.next(line)) reader.fail("empty file: expected a LAMMPS data file");  // title line
  std::int64_t atomCount = -1;
  std::string section = readHeader(reader, data, atomCount);
  IdIndex index;
  data.particles.reserve(reservationFor(atomCount));
  bool haveAtoms = false;
  while (!section.empty()) {
    std::string nextSection;
    const std::string current = section;
    const int sectionLine = reader.lineNumber();
    std::int64_t rows = 0;
    while (reader.next(line)) {
      const std::string s = stripComment(line);
      if (s.empty()) continue;
      if (isSectionName(s)) {
        nextSection = s;
        break;
      }
      const auto t = split(s);
      if (current == "Atoms") {
        readAtom(reader, t, data, index);
        ++rows;
      } else if (current == "Velocities") {
        readVelocity(reader, t, index, data.particles);
        ++rows;
      }
      // Other sections are skipped.
    }
    checkSection(reader, current, sectionLine, rows, atomCount, index);
    if (current == "Atoms") haveAtoms = true;
    section = nextSection;
  }
  if (!haveAtoms) reader.fail("no Atoms section");
  wrapIntoBox(data.particles, data.box);
  return data;
}

void writeLammpsData(const std::filesystem::path& path, const core::Particles& p, const core::Box& box, double zlo,
                     double zhi, const std::string& title) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary);
    if (!out) throw FormatError(temporary.string() + ": cannot create (check the folder exists and is writable)");
    out.precision(17);
    int largestType = 1;
    for (std::size_t i = 0; i < p.size(); ++i) largestType = std::max<int>(largestType, p.type[i]);
    out << title << "\n\n" << p.size() << " atoms\n" << largestType << " atom types\n\n";
    out << 0.0 << " " << box.lx << " xlo xhi\n" << 0.0 << " " << box.ly << " ylo yhi\n"
        << zlo << " " << zhi << " zlo zhi\n\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double diameter = 2.0 * p.radius[i];
      const double density = p.mass[i] / (core::kPi / 6.0 * diameter * diameter * diameter);
      out << p.id[i] << " " << static_cast<int>(p.type[i]) << " " << diameter << " " << density << " " << p.x[i]
          << " " << p.y[i] << " " << p.z[i] << " 0 0 0\n";
    }
    out << "\nVelocities\n\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
      out << p.id[i] << " " << p.vx[i] << " " << p.vy[i] << " " << p.vz[i] << " " << p.wx[i] << " " << p.wy[i]
          << " " << p.wz[i] << "\n";
    }
    out.flush();
    if (!out) throw FormatError(temporary.string() + ": write failed (disk full?)");
  }
  std::filesystem::rename(temporary, path);
}

int DumpFrame::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

DumpFrame readLammpsDump(const std::filesystem::path& path) {
  LineReader reader(path);
  DumpFrame frame;
  std::string line;
  std::int64_t count = -1;
  while (reader.next(line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      if (!reader.next(line)) reader.fail("missing timestep value");
      frame.step = toInteger(reader, stripComment(line), "the timestep");
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      if (!reader.next(line)) reader.fail("missing atom count");
      count = toInteger(reader, stripComment(line), "the atom count");
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      for (int k = 0; k < 3; ++k) {
        if (!reader.next(line)) reader.fail("truncated box bounds");
      }
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (count < 0) reader.fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      frame.columns = split(line.substr(std::strlen("ITEM: ATOMS")));
      frame.values.reserve(reservationFor(count));
      for (std::int64_t row = 0; row < count; ++row) {
        if (!reader.next(line)) reader.fail("truncated: expected " + std::to_string(count) + " atom lines");
        const auto t = split(line);
        if (t.size() != frame.columns.size()) reader.fail("wrong number of columns");
        std::vector<double> values(t.size());
        for (std::size_t k = 0; k < t.size(); ++k) values[k] = toDouble(reader, t[k], "a dump value");
        frame.values.push_back(std::move(values));
      }
      return frame;
    }
  }
  reader.fail("no ITEM: ATOMS block");
}

}  // namespace booming::io
