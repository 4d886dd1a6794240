#pragma once
// Our JSON files (summary.json, analysis.json, the sidecars of videos and sounds, `hertz --json`), written and
// read with nlohmann-json. Members keep the order they are written in (ordered_json). JSON has no NaN or
// infinity: such a value is written as null, and read back as missing. A number keeps the precision and the
// type (integer or real) its output states, as fmt prints it ({:.6g}, {:.4f}), so files stay short and
// readers see the values they saw when these files were formatted by hand.

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace booming::io {

using Json = nlohmann::ordered_json;

// `v` as fmt's "{}" prints it (shortest round trip; a whole number as an integer), or null when not finite.
Json number(double v);
// `v` as "{:.{digits}g}" prints it (a whole number as an integer), or null when it is not finite.
Json significant(double v, int digits);
// `v` as "{:.{decimals}f}" prints it, or null when it is not finite.
Json fixed(double v, int decimals);
// `v` as "{:.{decimals}e}" prints it (always a real number), or null when it is not finite.
Json scientific(double v, int decimals);

// The text of a JSON file: members indented by two spaces, one per line, and a final newline.
std::string jsonText(const Json& j);
// jsonText(j) through writeTextAtomically.
void writeJsonAtomically(const std::filesystem::path& path, const Json& j);
// The parsed file; nullopt when it does not exist. Throws io::FormatError naming the file when it is not JSON.
std::optional<Json> readJsonFile(const std::filesystem::path& path);

}  // namespace booming::io
