#include "io/errors.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace booming::io {

namespace fs = std::filesystem;

namespace {

// The nearest existing folder of `path` (itself when it is one).
fs::path existingFolder(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) p = path;
  while (!p.empty() && !fs::is_directory(p, ec)) {
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  return p;
}

// The mount point of the file system holding `folder`: the highest ancestor on the same device.
fs::path mountPoint(const fs::path& folder) {
  struct stat own {};
  if (::stat(folder.c_str(), &own) != 0) return {};
  fs::path at = folder;
  while (at != at.parent_path()) {
    struct stat up {};
    if (::stat(at.parent_path().c_str(), &up) != 0 || up.st_dev != own.st_dev) break;
    at = at.parent_path();
  }
  return at;
}

std::string bytes(std::uintmax_t n) {
  const double v = static_cast<double>(n);
  if (v >= 1e9) return fmt::format("{:.1f} GB", v / 1e9);
  if (v >= 1e6) return fmt::format("{:.1f} MB", v / 1e6);
  if (v >= 1e3) return fmt::format("{:.0f} kB", v / 1e3);
  return fmt::format("{} B", n);
}

}  // namespace

DamagedFileError::DamagedFileError(fs::path f, const std::string& what, const std::string& advice)
    : FormatError(fmt::format("{} is damaged: {}. It was not read and is left as it is{}{}", f.string(), what,
                              advice.empty() ? "" : ": ", advice)),
      file(std::move(f)),
      problem(what) {}

SystemError::SystemError(fs::path p, int c, const std::string& d)
    : SystemError(p, c, d, fmt::format("{} {}: {}", d, p.string(), systemReason(c, p))) {}

SystemError::SystemError(fs::path p, int c, const std::string& d, const std::string& message)
    : std::runtime_error(message), path(std::move(p)), code(c), doing(d) {}

std::string systemReason(int code, const fs::path& path) {
  const std::string reason = std::strerror(code);
  const fs::path folder = existingFolder(path.has_parent_path() ? path.parent_path() : fs::path("."));
  const fs::path mount = mountPoint(folder);
  const std::string disk = mount.empty() ? std::string("its disk") : "the disk mounted at " + mount.string();
  switch (code) {
    case ENOSPC:
    case EDQUOT: {
      std::error_code ec;
      const fs::space_info space = fs::space(folder, ec);
      const std::string room = ec ? std::string() : fmt::format(", {} free of {}", bytes(space.available), bytes(space.capacity));
      return fmt::format("{} ({}{}): free space there or move the folder to a disk with room", reason, disk, room);
    }
    case EROFS:
      return fmt::format("{} ({} is mounted read-only): write somewhere else", reason, disk);
    case EACCES:
    case EPERM:
      return fmt::format("{} (the folder {} does not let this user write or read there): change its permissions or "
                         "write somewhere else", reason, folder.string());
    case ENOENT:
      return fmt::format("{} (the path vanished, or a folder on it was removed or never made)", reason);
    default:
      return reason;
  }
}

}  // namespace booming::io
