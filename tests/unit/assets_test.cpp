// Where the binary looks for what it ships with (scene/assets.hpp): an installed copy finds its own assets,
// and only a binary inside its build tree falls back to the source tree.
#include <gtest/gtest.h>

#include <filesystem>

#include "scene/assets.hpp"

namespace fs = std::filesystem;
using namespace booming;

TEST(Assets, AnInstalledBinaryLooksBesideItselfThenUnderItsPrefixNeverInTheSourceTree) {
  const auto places = scene::assetCandidates("/opt/somewhere/bin/booming");
  ASSERT_EQ(places.size(), 2u);
  EXPECT_EQ(places[0], fs::path("/opt/somewhere/bin/assets"));
  EXPECT_EQ(places[1], fs::path("/opt/somewhere/share/booming"));
}

TEST(Assets, ABinaryInsideItsBuildTreeFallsBackToTheSourceTree) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const auto places = scene::assetCandidates(self);
  ASSERT_EQ(places.size(), 3u);
  EXPECT_TRUE(fs::is_directory(places.back() / "scenes")) << places.back();
  EXPECT_EQ(scene::assetDirectory(), places.back());
}
