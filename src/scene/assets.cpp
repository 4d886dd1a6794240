#include "scene/assets.hpp"

#include <algorithm>
#include <system_error>

// Set by CMake (src/CMakeLists.txt): the source tree, the build tree, and the install's data folder
// relative to its prefix.
#ifndef BOOMING_SOURCE_DIR
#define BOOMING_SOURCE_DIR "."
#endif
#ifndef BOOMING_BINARY_DIR
#define BOOMING_BINARY_DIR "."
#endif
#ifndef BOOMING_INSTALL_DATA_DIR
#define BOOMING_INSTALL_DATA_DIR "share/booming"
#endif

namespace booming::scene {

namespace fs = std::filesystem;

namespace {

fs::path executablePath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self;
}

// Whether `path` lies inside `folder` (both made absolute and normal first).
bool inside(const fs::path& path, const fs::path& folder) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec);
  const fs::path f = fs::weakly_canonical(folder, ec);
  if (ec || f.empty()) return false;
  const auto [end, _] = std::mismatch(f.begin(), f.end(), p.begin(), p.end());
  return end == f.end();
}

}  // namespace

std::vector<fs::path> assetCandidates(const fs::path& executable) {
  const fs::path bin = executable.parent_path();
  std::vector<fs::path> places = {bin / "assets", bin.parent_path() / BOOMING_INSTALL_DATA_DIR};
  if (inside(executable, BOOMING_BINARY_DIR)) places.push_back(fs::path(BOOMING_SOURCE_DIR) / "assets");
  return places;
}

fs::path assetDirectory() {
  const std::vector<fs::path> places = assetCandidates(executablePath());
  std::error_code ec;
  for (const fs::path& p : places) {
    if (fs::is_directory(p / "scenes", ec)) return p;
  }
  return places[1];
}

}  // namespace booming::scene
