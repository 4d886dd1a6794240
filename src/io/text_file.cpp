#include "io/text_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

#include "io/errors.hpp"
#include "io/json.hpp"

namespace booming::io {

namespace fs = std::filesystem;

void writeTextAtomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw SystemError(temporary, errno, "creating");
  std::size_t written = 0;
  int error = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno;
      break;
    }
    written += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    throw SystemError(temporary, error, "writing");
  }
  renameFile(temporary, path);
}

void syncFile(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw SystemError(path, errno, "opening");
  const int status = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (status != 0) throw SystemError(path, error, "writing to the disk");
}

void syncFolder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

void renameFile(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    const int error = errno;
    throw SystemError(to, error, "renaming " + from.string() + " to");
  }
}

std::optional<double> readJsonNumber(const std::filesystem::path& path, const std::string& key) {
  const std::optional<Json> j = readJsonFile(path);
  if (!j || !j->is_object()) return std::nullopt;
  const auto it = j->find(key);
  if (it == j->end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

}  // namespace booming::io
