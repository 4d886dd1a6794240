#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/lammps_data.hpp"

using namespace booming;
namespace fs = std::filesystem;

namespace {

fs::path writeFile(const std::string& name, const std::string& text) {
  // Named after the test too: ctest runs the tests of this file in parallel processes.
  const fs::path path = fs::temp_directory_path() /
                        ("booming_io_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const char* kGood =
    "title line\n\n3 atoms\n2 atom types\n\n0 10 xlo xhi\n0 10 ylo yhi\n0 5 zlo zhi\n\nAtoms # sphere\n\n"
    "1 1 1 1.909859317 1 1 1 0 0 0\n2 1 1.2 1 2.5 1 1 0 0 0\n3 2 1 1 12 -1 0.5 1 -1 0\n\n"
    "Velocities\n\n1 0.5 0 0 0 0 1\n2 0 0 0 0 0 0\n3 0 0 0 0 0 0\n";

std::string errorOf(const std::string& text) {
  const fs::path path = writeFile("bad.data", text);
  try {
    io::readLammpsData(path, {2});
  } catch (const io::FormatError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LammpsData, ReadsSphereStyleWithLfAndCrLf) {
  std::string crlf;
  for (char c : std::string(kGood)) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  for (const std::string& text : {std::string(kGood), crlf}) {
    const io::LammpsData data = io::readLammpsData(writeFile("good.data", text), {2});
    ASSERT_EQ(data.particles.size(), 3u);
    EXPECT_DOUBLE_EQ(data.box.lx, 10.0);
    EXPECT_NEAR(data.particles.mass[0], 1.0, 1e-9);  // density 6/pi, diameter 1
    EXPECT_NEAR(data.particles.radius[1], 0.6, 1e-15);
    EXPECT_EQ(data.particles.fixed[2], 1);
    EXPECT_EQ(data.particles.fixed[0], 0);
    EXPECT_DOUBLE_EQ(data.particles.x[2], 2.0);  // wrapped into the box
    EXPECT_DOUBLE_EQ(data.particles.y[2], 9.0);
    EXPECT_DOUBLE_EQ(data.particles.wz[0], 1.0);
  }
}

TEST(LammpsData, WriteThenReadRoundTripsExactly) {
  const io::LammpsData data = io::readLammpsData(writeFile("good.data", kGood), {2});
  const fs::path out = fs::temp_directory_path() / "booming_io_roundtrip.data";
  io::writeLammpsData(out, data.particles, data.box, 0.0, 5.0, "round trip");
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
  const io::LammpsData back = io::readLammpsData(out, {2});
  ASSERT_EQ(back.particles.size(), data.particles.size());
  for (std::size_t i = 0; i < back.particles.size(); ++i) {
    EXPECT_EQ(back.particles.id[i], data.particles.id[i]);
    EXPECT_EQ(back.particles.x[i], data.particles.x[i]);
    EXPECT_EQ(back.particles.vx[i], data.particles.vx[i]);
    EXPECT_DOUBLE_EQ(back.particles.mass[i], data.particles.mass[i]);
    EXPECT_EQ(back.particles.fixed[i], data.particles.fixed[i]);
  }
}

TEST(LammpsData, MalformedFilesGiveErrorsNamingFileLineAndProblem) {
  // Truncated Atoms section.
  std::string truncated = kGood;
  truncated = truncated.substr(0, truncated.find("3 2 1 1 12"));
  const std::string t = errorOf(truncated);
  EXPECT_NE(t.find("truncated"), std::string::npos) << t;
  EXPECT_NE(t.find("bad.data"), std::string::npos) << t;

  std::string notNumber = kGood;
  notNumber.replace(notNumber.find("2.5"), 3, "2.x");
  const std::string n = errorOf(notNumber);
  EXPECT_NE(n.find(":13:"), std::string::npos) << n;  // the second Atoms line
  EXPECT_NE(n.find("'2.x'"), std::string::npos) << n;

  std::string columns = kGood;
  columns.replace(columns.find("1 1 1 1.909859317 1 1 1 0 0 0"), 29, "1 1 1 1.909859317 1 1");
  EXPECT_NE(errorOf(columns).find("7 or 10 columns"), std::string::npos);

  EXPECT_NE(errorOf("title\n\n").find("missing 'N atoms'"), std::string::npos);
  EXPECT_NE(errorOf("").find("empty file"), std::string::npos);
  std::string negative = kGood;
  negative.replace(negative.find("2 1 1.2 1"), 9, "2 1 -1.2 1");
  EXPECT_NE(errorOf(negative).find("diameter must be positive"), std::string::npos);
  EXPECT_NE(errorOf("x\n3 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n0 0 0 xy xz yz\n").find("triclinic"),
            std::string::npos);
  try {
    io::readLammpsData("/nonexistent/file.data");
    FAIL();
  } catch (const io::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// A damaged header that announces far more rows than the file holds is refused by the section's count check,
// having asked for no more memory than the rows read (the fuzzer found "900000000 atoms" asking 90 GB ahead).
TEST(LammpsData, AHugeAnnouncedCountIsRefusedWithoutReservingIt) {
  std::string huge = kGood;
  huge.replace(huge.find("3 atoms"), 7, "900000000000 atoms");
  const std::string e = errorOf(huge);
  EXPECT_NE(e.find("3 lines but the header announces 900000000000 atoms"), std::string::npos) << e;

  const fs::path dump = writeFile("huge.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n900000000000\n"
                                               "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x\n1 0.5\n");
  try {
    io::readLammpsDump(dump);
    FAIL() << "a dump announcing 9e11 atoms with one line was read";
  } catch (const io::FormatError& error) {
    EXPECT_NE(std::string(error.what()).find("truncated: expected 900000000000 atom lines"), std::string::npos)
        << error.what();
  }
}

TEST(LammpsData, ReadsTheReferenceChuteState) {
  const io::LammpsData data = io::readLammpsData(fs::path(BOOMING_TEST_DATA) / "lammps-chute/data.chute.gz", {2});
  ASSERT_EQ(data.particles.size(), 32000u);
  std::size_t fixed = 0;
  for (auto f : data.particles.fixed) fixed += f;
  EXPECT_EQ(fixed, 912u);
  EXPECT_DOUBLE_EQ(data.box.lx, 40.0);
  EXPECT_DOUBLE_EQ(data.box.ly, 20.0);
}
