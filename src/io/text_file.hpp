#pragma once
// Small text outputs (summary.json, analysis.json, sidecars, XDMF): written under a temporary name and
// renamed, so a failure never leaves a half file; and one number read back from our own JSON files.

#include <filesystem>
#include <optional>
#include <string>

namespace booming::io {

// Throws std::runtime_error naming the file when the write fails.
void writeTextAtomically(const std::filesystem::path& path, const std::string& text);

// The number after "key": in a JSON file written by booming (flat keys, one per line); nullopt when the
// file or the key is missing.
std::optional<double> readJsonNumber(const std::filesystem::path& path, const std::string& key);

}  // namespace booming::io
