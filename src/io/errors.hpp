#pragma once
// The errors of reading and writing our files, by who must act: a file that is not what it should be (bad
// input, exit code 2), and the operating system refusing (no space, no permission, a read-only folder, a
// path that vanished: exit code 4).

#include <filesystem>
#include <stdexcept>
#include <string>

namespace booming::io {

// A malformed file: the message names the file, the line and what is wrong.
struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One of our HDF5 files that cannot be read as it was written: truncated, a checksum that fails, not HDF5,
// a missing or misshapen dataset, an unknown version. The file was not read (nothing of it is used) and is
// left as it is; the message names it, what is wrong and what to do.
struct DamagedFileError : FormatError {
  DamagedFileError(std::filesystem::path file, const std::string& problem, const std::string& advice);
  std::filesystem::path file;
  std::string problem;  // what is wrong, without the file's name
};

// The operating system refused an operation on `path`: `code` is its errno (ENOSPC, EACCES, EROFS, ENOENT,
// ...); the message names the path, what was being done and the system's reason.
struct SystemError : std::runtime_error {
  SystemError(std::filesystem::path path, int code, const std::string& doing);
  SystemError(std::filesystem::path path, int code, const std::string& doing, const std::string& message);
  std::filesystem::path path;
  int code = 0;
  std::string doing;
};

// The reason for errno `code` in words, and what usually cures it (for ENOSPC: the disk holding `path`,
// where it is mounted and what is free on it).
std::string systemReason(int code, const std::filesystem::path& path);

}  // namespace booming::io
