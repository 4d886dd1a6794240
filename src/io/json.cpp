#include "io/json.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "io/errors.hpp"
#include "io/text_file.hpp"

namespace booming::io {

namespace {

// A number as fmt printed it: an integer when the text is one (as "{}" and "{:g}" print whole numbers), else
// the double nearest to the text, which nlohmann writes with the fewest digits that read back as it (the
// printed ones, less trailing zeros). So a reader sees the value and the type it saw before.
Json fromText(const std::string& text) {
  if (text.find_first_of(".eEn") == std::string::npos) return std::strtoll(text.c_str(), nullptr, 10);
  return std::strtod(text.c_str(), nullptr);
}

}  // namespace

Json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return fromText(fmt::format("{}", v));
}

Json significant(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  return fromText(fmt::format("{:.{}g}", v, digits));
}

Json fixed(double v, int decimals) {
  if (!std::isfinite(v)) return nullptr;
  return fromText(fmt::format("{:.{}f}", v, decimals));
}

Json scientific(double v, int decimals) {
  if (!std::isfinite(v)) return nullptr;
  return std::strtod(fmt::format("{:.{}e}", v, decimals).c_str(), nullptr);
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
