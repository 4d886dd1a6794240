#pragma once
// Where the binary finds what it ships with (scenes/, reproduce/, demos/: the source tree's assets/), in
// order: assets/ beside the executable (a copied or unpacked binary); <prefix>/share/booming when the
// executable is <prefix>/bin/booming (cmake --install); the source tree's assets/ for an executable inside
// the build tree it was built in. BOOMING_SCENES still names the scenes' folder outright (scene.hpp).

#include <filesystem>
#include <vector>

namespace booming::scene {

// The folder holding scenes/, reproduce/ and demos/: the first of the places above that holds scenes/; when
// none does, the installed place (so that messages name where the scenes were looked for).
std::filesystem::path assetDirectory();

// The places assetDirectory() tries for the executable at `executable`, in order (for tests).
std::vector<std::filesystem::path> assetCandidates(const std::filesystem::path& executable);

}  // namespace booming::scene
