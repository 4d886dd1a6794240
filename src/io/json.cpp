#include "io/json.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "io/errors.hpp"
#include "io/text_file.hpp"

namespace booming::io {

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// Through the decimal text and back: the double nearest to what printf prints, which nlohmann then writes
// with the fewest digits that read back as it (the printed ones, less trailing zeros).
Json significant(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  return std::strtod(fmt::format("{:.{}g}", v, digits).c_str(), nullptr);
}

Json fixed(double v, int decimals) {
  if (!std::isfinite(v)) return nullptr;
  return std::strtod(fmt::format("{:.{}f}", v, decimals).c_str(), nullptr);
}

std::string jsonText(const Json& j) { return j.dump(2) + "\n"; }

void writeJsonAtomically(const std::filesystem::path& path, const Json& j) { writeTextAtomically(path, jsonText(j)); }

std::optional<Json> readJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {
    throw FormatError(fmt::format("{}: not a JSON file ({})", path.string(), e.what()));
  }
}

}  // namespace booming::io
