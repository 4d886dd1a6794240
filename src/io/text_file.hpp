#pragma once
// Small text outputs (summary.json, analysis.json, sidecars, XDMF): written under a temporary name and
// renamed, so a failure never leaves a half file; and one number read back from a JSON file (io/json.hpp). Also the
// steps of an atomic replacement that other writers share (sync, rename), failing with io::SystemError.

#include <filesystem>
#include <optional>
#include <string>

namespace booming::io {

// Throws io::SystemError naming the file and the system's reason when the write fails (the temporary file
// is removed; an earlier `path` is left as it was).
void writeTextAtomically(const std::filesystem::path& path, const std::string& text);

// Forces a written file's data to the disk (fsync), so that a rename after it never exposes a file whose
// data a crash of the machine could still lose.
void syncFile(const std::filesystem::path& path);
// Forces a folder's entries (a rename into it) to the disk; best effort (some file systems refuse).
void syncFolder(const std::filesystem::path& folder);
// std::filesystem::rename, throwing io::SystemError.
void renameFile(const std::filesystem::path& from, const std::filesystem::path& to);

// The number of the top-level member `key` of a JSON file; nullopt when the file or the member is missing or
// not a number (null: a NaN written). Throws io::FormatError when the file is not JSON.
std::optional<double> readJsonNumber(const std::filesystem::path& path, const std::string& key);

}  // namespace booming::io
