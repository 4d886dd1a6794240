// Damaged files of ours are refused, never read silently: a state truncated, overwritten anywhere, missing a
// dataset, with a dataset of the wrong shape or not HDF5 at all throws DamagedFileError (bad input) naming
// the file and what is wrong, within a fraction of a second (HDF5's own retries of failing checksums would
// wait for ever), leaving no HDF5 identifier open; and a checkpoint replaced keeps the one before it.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/packing.hpp"
#include "io/h5md.hpp"

namespace booming::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("booming-damage-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

SavedState someState(double time) {
  core::ChuteBedSpec spec;
  spec.mobile = 1500;  // more than 1024 grains: the per-grain arrays are deflated as well as checksummed
  core::Box box;
  SavedState s;
  s.particles = core::makeChuteBed(spec, box);
  s.box = box;
  s.history = {{3, 7, {1e-3, -2e-4, 5e-9}}};
  s.step = 42;
  s.time = time;
  s.scene = "[scene]\nname = \"x\"\n";
  s.numbers["kn"] = 2e5;
  s.strings["stage"] = "run";
  return s;
}

std::string bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// HDF5 identifiers (files, groups, datasets, types, spaces, attributes) still open in this process.
ssize_t openHdf5Objects() { return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); }

// readState(path) must throw DamagedFileError naming the file and containing `words`, within a second.
void expectRefused(const fs::path& path, const std::string& words) {
  const auto start = std::chrono::steady_clock::now();
  try {
    readState(path);
    ADD_FAILURE() << path << " was read";
  } catch (const DamagedFileError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(words), std::string::npos) << message;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_EQ(openHdf5Objects(), 0) << "identifiers left open after refusing " << path;
}

TEST(DamagedFile, TruncatedStateIsRefusedAsTruncated) {
  const fs::path path = scratch("truncated.h5");
  writeState(path, someState(1.0));
  const std::string whole = bytesOf(path);
  for (const double keep : {0.0, 0.001, 0.5, 0.99}) {
    writeBytes(path, whole.substr(0, static_cast<std::size_t>(keep * static_cast<double>(whole.size()))));
    expectRefused(path, keep == 0.0 ? "empty" : "truncated");
  }
}

TEST(DamagedFile, StateOverwrittenAnywhereIsRefusedOrReadsAsWritten) {
  const fs::path path = scratch("overwritten.h5");
  const SavedState s = someState(2.0);
  writeState(path, s);
  const std::string whole = bytesOf(path);
  std::mt19937 rng(7);
  int refused = 0, intact = 0;
  double slowest = 0.0;
  for (std::size_t at = 0; at < whole.size(); at += 512) {
    std::string damaged = whole;
    for (std::size_t k = at; k < std::min(whole.size(), at + 512); ++k) damaged[k] = static_cast<char>(rng());
    writeBytes(path, damaged);
    const auto start = std::chrono::steady_clock::now();
    try {
      const SavedState r = readState(path);
      // Bytes HDF5 never reads (free space, padding) may be overwritten: what is read must then be exact.
      const core::Particles& p = r.particles;
      const core::Particles& q = s.particles;
      const bool same = p.id == q.id && p.type == q.type && p.fixed == q.fixed && p.x == q.x && p.y == q.y &&
                        p.z == q.z && p.vx == q.vx && p.vy == q.vy && p.vz == q.vz && p.wx == q.wx && p.wy == q.wy &&
                        p.wz == q.wz && p.fx == q.fx && p.fy == q.fy && p.fz == q.fz && p.tx == q.tx && p.ty == q.ty &&
                        p.tz == q.tz && p.radius == q.radius && p.mass == q.mass && r.history.size() == 1 &&
                        r.history[0].shear == s.history[0].shear && r.step == s.step && r.time == s.time &&
                        r.scene == s.scene && r.numbers == s.numbers && r.strings == s.strings && r.box.lx == s.box.lx &&
                        r.box.ly == s.box.ly && r.box.lz == s.box.lz;
      ASSERT_TRUE(same) << "read silently with 512 bytes overwritten at " << at;
      ++intact;
    } catch (const DamagedFileError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
      ++refused;
    } catch (const FormatError&) {
      ++refused;  // e.g. the signature itself: "not a booming state"
    }
    ASSERT_EQ(openHdf5Objects(), 0) << "identifiers left open after reading with 512 bytes overwritten at " << at;
    slowest = std::max(slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  EXPECT_GT(refused, 0);
  EXPECT_LT(slowest, 1.0);
  std::printf("%zu bytes overwritten 512 at a time: %d refused, %d read exactly; slowest refusal %.3f s\n", whole.size(),
              refused, intact, slowest);
}

TEST(DamagedFile, MissingOrMisshapenDatasetIsNamed) {
  const fs::path path = scratch("edited.h5");
  writeState(path, someState(3.0));
  {
    h5::File file(path, h5::Mode::ReadWrite);
    ASSERT_GE(H5Ldelete(file.id(), "particles/all/velocity", H5P_DEFAULT), 0);
  }
  expectRefused(path, "no dataset /particles/all/velocity");
  writeState(path, someState(3.0));
  {
    h5::File file(path, h5::Mode::ReadWrite);
    ASSERT_GE(H5Ldelete(file.id(), "particles/all/mass", H5P_DEFAULT), 0);
    h5::Handle all(H5Gopen2(file.id(), "particles/all", H5P_DEFAULT), H5Gclose, "opening /particles/all");
    h5::writeDataset(all.id(), "mass", std::vector<double>(7, 1.0));
  }
  expectRefused(path, "/particles/all/mass has the shape 7, not");
}

TEST(DamagedFile, NotHdf5IsRefused) {
  const fs::path path = scratch("text.h5");
  writeBytes(path, "pos x y z\n1 2 3\n");
  expectRefused(path, "not an HDF5 file");
}

TEST(DamagedFile, DamagedSeriesIsRefusedNamingIt) {
  const fs::path path = scratch("series.h5");
  {
    SeriesWriter w(path, 4, 1.0, false, 0);
    core::BedSample sample;
    for (int k = 0; k < 3000; ++k) w.append(k, 0.01 * k, sample);
  }
  std::string bytes = bytesOf(path);
  for (std::size_t k = bytes.size() / 3; k < bytes.size() / 3 + 4096; ++k) bytes[k] = static_cast<char>(k * 31);
  writeBytes(path, bytes);
  const auto start = std::chrono::steady_clock::now();
  bool refused = false;
  for (const char* name : {"vz_bed", "ke_translational", "vx_layers", "energy_residual"}) {
    try {
      readSeries(path, name);
    } catch (const DamagedFileError& e) {
      EXPECT_NE(std::string(e.what()).find("series.h5 is damaged"), std::string::npos) << e.what();
      refused = true;
    }
  }
  EXPECT_TRUE(refused);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(DamagedFile, ReplacedCheckpointIsKeptAsThePreviousOne) {
  const fs::path path = scratch("state.h5");
  fs::remove(path);
  fs::remove(previousCheckpoint(path));
  writeState(path, someState(1.0));
  EXPECT_FALSE(fs::exists(previousCheckpoint(path)));
  writeState(path, someState(2.0));
  writeState(path, someState(3.0));
  EXPECT_EQ(previousCheckpoint(path).filename(), "state.prev.h5");
  EXPECT_EQ(readState(path).time, 3.0);
  EXPECT_EQ(readState(previousCheckpoint(path)).time, 2.0);
  for (const auto& entry : fs::directory_iterator(path.parent_path())) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace booming::io
