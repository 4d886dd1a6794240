#pragma once
// PNG frames (libavcodec's PNG encoder): for plots and screenshots. Written under a temporary name and
// renamed, so a failed write never leaves half an image under the final name.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace booming::render {

// width x height RGBA pixels, rows from the top down. Throws EncodeError naming what failed.
void writePng(const std::filesystem::path& path, const std::vector<std::uint8_t>& rgba, int width, int height);

}  // namespace booming::render
