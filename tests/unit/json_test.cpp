// Our JSON files through nlohmann-json (io/json.hpp): what JSON cannot hold (NaN, infinities) is written as
// null and read back as missing, strings of any content survive, numbers keep the precision an output
// states, members keep their order, and readJsonNumber reads a top-level member only.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <unistd.h>

#include "analysis/bed_modes.hpp"
#include "io/errors.hpp"
#include "io/json.hpp"
#include "io/text_file.hpp"

namespace fs = std::filesystem;
using namespace booming;

namespace {

// A folder of this process's own, removed when the tests end.
struct ScratchFolder {
  fs::path dir = fs::temp_directory_path() / ("booming-json-test-" + std::to_string(::getpid()));
  ScratchFolder() { fs::create_directories(dir); }
  ~ScratchFolder() { fs::remove_all(dir); }
};

fs::path scratch(const std::string& name) {
  static const ScratchFolder folder;
  return folder.dir / name;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(Json, NonFiniteNumbersAreWrittenAsNullAndReadBackAsMissing) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  io::Json j;
  j["nan"] = io::number(kNaN);
  j["inf"] = io::significant(kInf, 6);
  j["minus_inf"] = io::fixed(-kInf, 3);
  j["raw_nan"] = kNaN;  // even unguarded, nlohmann writes null
  j["one"] = io::number(1.5);
  EXPECT_EQ(j.dump(), R"({"nan":null,"inf":null,"minus_inf":null,"raw_nan":null,"one":1.5})");
  const fs::path file = scratch("nonfinite.json");
  io::writeJsonAtomically(file, j);
  EXPECT_FALSE(io::readJsonNumber(file, "nan"));
  EXPECT_FALSE(io::readJsonNumber(file, "inf"));
  EXPECT_EQ(io::readJsonNumber(file, "one"), 1.5);
}

TEST(Json, StringsWithQuotesBackslashesAndControlCharactersRoundTrip) {
  const std::string path = "C:\\runs\\\"quoted\" name\n\ttab\x01";
  io::Json j;
  j["path"] = path;
  const io::Json back = io::Json::parse(io::jsonText(j));
  EXPECT_EQ(back["path"].get<std::string>(), path);
}

TEST(Json, NumbersKeepTheStatedPrecision) {
  EXPECT_EQ(io::fixed(12.345678, 4).dump(), "12.3457");
  EXPECT_EQ(io::fixed(2.5, 3).dump(), "2.5");
  EXPECT_EQ(io::significant(0.000123456789, 6).dump(), "0.000123457");
  EXPECT_EQ(io::significant(1234567.0, 5).get<double>(), 1234600.0);
  EXPECT_EQ(io::number(0.1).dump(), "0.1");
  // Whole numbers stay integers where fmt printed them so ("{}", "{:g}"), reals where it did not.
  EXPECT_EQ(io::number(200000.0).dump(), "200000");
  EXPECT_EQ(io::significant(20000.0, 6).dump(), "20000");
  EXPECT_EQ(io::fixed(10.0, 4).dump(), "10.0");
  EXPECT_EQ(io::scientific(306500.0, 4).dump(), "306500.0");
  EXPECT_EQ(io::scientific(4.6314e-05, 3).dump(), "4.631e-05");
  EXPECT_EQ(io::number(1e20).dump(), "1e+20");
}

TEST(Json, MembersKeepTheOrderTheyAreWrittenInOnePerLine) {
  io::Json j;
  j["zeta"] = 1;
  j["alpha"] = "a";
  EXPECT_EQ(io::jsonText(j), "{\n  \"zeta\": 1,\n  \"alpha\": \"a\"\n}\n");
}

TEST(Json, ReadJsonNumberTakesTheTopLevelMemberNotTheFirstMatchInTheFile) {
  const fs::path file = scratch("nested.json");
  write(file, R"({"profiles": [{"amplitude": 7, "only_nested": 3}], "amplitude": 2.5, "name": "x"})");
  EXPECT_EQ(io::readJsonNumber(file, "amplitude"), 2.5);
  EXPECT_FALSE(io::readJsonNumber(file, "only_nested"));
  EXPECT_FALSE(io::readJsonNumber(file, "name"));  // not a number
  EXPECT_FALSE(io::readJsonNumber(scratch("missing.json"), "amplitude"));
}

TEST(Json, AFileThatIsNotJsonIsAFormatErrorNamingIt) {
  const fs::path file = scratch("broken.json");
  write(file, R"({"amplitude": 2.5, )");
  try {
    io::readJsonNumber(file, "amplitude");
    FAIL() << "no error for a truncated file";
  } catch (const io::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(Json, AnAnalysisWithNaNsIsValidJsonWithNulls) {
  analysis::BedModeReport r;
  r.stopTime = std::nan("");
  r.peakRatio = std::numeric_limits<double>::infinity();
  r.windowRule = "after \"stop\" \\ rule";
  r.detection = "not detected";
  const io::Json j = io::Json::parse(r.json());
  EXPECT_TRUE(j["stop_time"].is_null());
  EXPECT_TRUE(j["peak_ratio"].is_null());
  EXPECT_EQ(j["window_rule"], r.windowRule);
  EXPECT_EQ(j["mode_detected"], false);
  EXPECT_TRUE(j["stress_balance"].is_null());
  EXPECT_EQ(j.begin().key(), "from");
}
