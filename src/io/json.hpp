#pragma once
// Our JSON files (summary.json, analysis.json, the sidecars of videos and sounds, `hertz --json`), written and
// read with nlohmann-json. Members keep the order they are written in (ordered_json). JSON has no NaN or
// infinity: such a value is written as null, and read back as missing. A number keeps the precision its
// output states (as printf's %.Ng or %.Nf would print it), so files stay short and their values stable.

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace booming::io {

using Json = nlohmann::ordered_json;

// `v` as a JSON number, or null when it is not finite.
Json number(double v);
// `v` rounded to `digits` significant digits (%.{digits}g), or null when it is not finite.
Json significant(double v, int digits);
// `v` rounded to `decimals` digits after the point (%.{decimals}f), or null when it is not finite.
Json fixed(double v, int decimals);

// The text of a JSON file: members indented by two spaces, one per line, and a final newline.
std::string jsonText(const Json& j);
// jsonText(j) through writeTextAtomically.
void writeJsonAtomically(const std::filesystem::path& path, const Json& j);
// The parsed file; nullopt when it does not exist. Throws io::FormatError naming the file when it is not JSON.
std::optional<Json> readJsonFile(const std::filesystem::path& path);

}  // namespace booming::io
