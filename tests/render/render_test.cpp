// The renderer and the encoder, on small frames: a sphere moving up is red at its centre, one moving down
// blue, one at rest white, a fixed one gray; the nearer of two overlapping spheres wins, and a small sphere beside a large
// one shows where its surface is nearer; the periodic
// cell's edges are drawn; culling hidden grains changes no pixel; a short video decodes back with its frame count, size and colours.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <tuple>
#include <unistd.h>

#include "io/lammps_data.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/gl_context.hpp"
#include "render/sphere_renderer.hpp"
#include "render/video_encoder.hpp"

namespace booming::render {
namespace {

constexpr int kW = 160;
constexpr int kH = 96;

struct Pixel {
  int r, g, b;
};

Pixel at(const std::vector<std::uint8_t>& rgba, int x, int y, int width = kW) {
  const std::size_t k = 4 * (static_cast<std::size_t>(y) * width + x);
  return {rgba[k], rgba[k + 1], rgba[k + 2]};
}

// Projects a point to pixel coordinates (x right, y down) with the renderer's matrices.
std::pair<int, int> project(const Camera& c, const Eigen::Vector3f& p, int width = kW, int height = kH) {
  const Eigen::Vector4f clip = c.projection(static_cast<float>(width) / height) * c.view() * p.homogeneous();
  const float x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return {static_cast<int>((x * 0.5f + 0.5f) * width), static_cast<int>((0.5f - y * 0.5f) * height)};
}

class Render : public ::testing::Test {
 protected:
  Render() : context(kW, kH) {}
  OffscreenContext context;
  SphereRenderer renderer;
};

TEST_F(Render, SpheresTakeTheColourOfTheirVerticalVelocity) {
  // Four spheres side by side in a 12 d x 4 d cell, seen from the side: up, down, at rest, fixed.
  SphereBatch batch;
  const double vz[] = {1.0, -1.0, 0.0, 0.0};
  for (int k = 0; k < 4; ++k) {
    batch.xyzr.insert(batch.xyzr.end(), {1.5f + 3.0f * k, 2.0f, 1.5f, 1.0f});
    const Rgba c = k == 3 ? kFixedGray : diverging(vz[k], 1.0);
    batch.rgba.insert(batch.rgba.end(), c.begin(), c.end());
  }
  const Camera camera = frameCell(CameraPreset::Side, 12.0f, 4.0f, 3.0f, static_cast<float>(kW) / kH);
  RenderStyle style;
  style.cellEdges = false;
  renderer.render(batch, camera, kW, kH, style);
  std::vector<std::uint8_t> pixels;
  context.readPixels(pixels);
  // The centre of each sphere faces the camera: its colour is the map's, times the lighting (the same
  // for all four), so compare channels.
  const auto [ux, uy] = project(camera, {1.5f, 2.0f, 1.5f});
  const Pixel up = at(pixels, ux, uy);
  EXPECT_GT(up.r, up.b + 60) << "moving up: red";
  const auto [dx, dy] = project(camera, {4.5f, 2.0f, 1.5f});
  const Pixel down = at(pixels, dx, dy);
  EXPECT_GT(down.b, down.r + 60) << "moving down: blue";
  const auto [rx, ry] = project(camera, {7.5f, 2.0f, 1.5f});
  const Pixel rest = at(pixels, rx, ry);
  EXPECT_LT(std::abs(rest.r - rest.b), 12) << "at rest: white";
  EXPECT_GT(rest.g, 150);
  const auto [fx, fy] = project(camera, {10.5f, 2.0f, 1.5f});
  const Pixel gray = at(pixels, fx, fy);
  EXPECT_LT(std::abs(gray.r - gray.b), 12);
  EXPECT_LT(gray.g, rest.g - 40) << "fixed: gray, darker than white";
  // Between spheres, and above them, the background shows.
  const Pixel background = at(pixels, kW / 2, 2);
  EXPECT_LT(background.r + background.g + background.b, 120);
}

TEST_F(Render, TheNearerOfTwoOverlappingSpheresWins) {
  SphereBatch batch;
  // A red sphere behind a blue one on the line of sight (the side camera looks along +y).
  batch.xyzr = {3.0f, 3.0f, 1.5f, 1.0f, 3.0f, 1.0f, 1.5f, 1.0f};
  const Rgba red = diverging(1.0, 1.0), blue = diverging(-1.0, 1.0);
  batch.rgba = {red[0], red[1], red[2], 255, blue[0], blue[1], blue[2], 255};
  const Camera camera = frameCell(CameraPreset::Side, 6.0f, 4.0f, 3.0f, static_cast<float>(kW) / kH);
  RenderStyle style;
  style.cellEdges = false;
  renderer.render(batch, camera, kW, kH, style);
  std::vector<std::uint8_t> pixels;
  context.readPixels(pixels);
  const auto [x, y] = project(camera, {3.0f, 1.0f, 1.5f});
  const Pixel p = at(pixels, x, y);
  EXPECT_GT(p.b, p.r + 60) << "the blue sphere is in front";
  // Drawn in the other order, the same.
  std::swap_ranges(batch.xyzr.begin(), batch.xyzr.begin() + 4, batch.xyzr.begin() + 4);
  std::swap_ranges(batch.rgba.begin(), batch.rgba.begin() + 4, batch.rgba.begin() + 4);
  renderer.render(batch, camera, kW, kH, style);
  context.readPixels(pixels);
  const Pixel q = at(pixels, x, y);
  EXPECT_GT(q.b, q.r + 60);
}

TEST(Depth, ASmallSphereBesideALargeOneIsInFrontWhereItsSurfaceIs) {
  // Disjoint spheres, a large blue one (radius 1) and a small red one (0.3) nearer the eye and to its side, whose
  // images overlap between 0.9 and 1.0 d to the side of the large one's centre. There the small one's surface is the
  // nearer (eye depth 1.23 against 1.69 from the cell's front), although the large one's nearest point (1.0) is nearer
  // than the small one's (1.1): spheres ordered by their nearest points would show blue there.
  SphereBatch batch;
  batch.xyzr = {2.0f, 2.0f, 1.5f, 1.0f, 3.2f, 1.4f, 1.5f, 0.3f};
  const Rgba red = diverging(1.0, 1.0), blue = diverging(-1.0, 1.0);
  batch.rgba = {blue[0], blue[1], blue[2], 255, red[0], red[1], red[2], 255};
  constexpr int w = 480, h = 288;
  OffscreenContext large(w, h);
  SphereRenderer drawing;
  const Camera camera = frameCell(CameraPreset::Side, 6.0f, 4.0f, 3.0f, static_cast<float>(w) / h);
  RenderStyle style;
  style.cellEdges = false;
  for (int order = 0; order < 2; ++order) {
    drawing.render(batch, camera, w, h, style);
    std::vector<std::uint8_t> pixels;
    large.readPixels(pixels);
    const auto [x, y] = project(camera, {2.95f, 1.4f, 1.5f}, w, h);
    const Pixel p = at(pixels, x, y, w);
    EXPECT_GT(p.r, p.b + 40) << "the small red sphere is in front, drawn " << (order == 0 ? "second" : "first");
    const auto [bx, by] = project(camera, {2.5f, 1.4f, 1.5f}, w, h);
    const Pixel q = at(pixels, bx, by, w);
    EXPECT_GT(q.b, q.r + 40) << "beside it, the large blue one";
    std::swap_ranges(batch.xyzr.begin(), batch.xyzr.begin() + 4, batch.xyzr.begin() + 4);
    std::swap_ranges(batch.rgba.begin(), batch.rgba.begin() + 4, batch.rgba.begin() + 4);
  }
}

TEST_F(Render, CellEdgesAreDrawn) {
  const Camera camera = frameCell(CameraPreset::Side, 12.0f, 4.0f, 3.0f, static_cast<float>(kW) / kH);
  RenderStyle style;
  renderer.render(SphereBatch{}, camera, kW, kH, style, 12.0f, 4.0f, 3.0f);
  std::vector<std::uint8_t> pixels;
  context.readPixels(pixels);
  // The near bottom edge runs from (0, 0, 0) to (12, 0, 0): its middle pixel is light.
  const auto [x, y] = project(camera, {6.0f, 0.0f, 0.0f});
  int brightest = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    const Pixel p = at(pixels, x, std::clamp(y + dy, 0, kH - 1));
    brightest = std::max(brightest, p.r + p.g + p.b);
  }
  EXPECT_GT(brightest, 400);
}

TEST(Culling, HiddenGrainsAreDroppedAndTheImageIsUnchanged) {
  // data.chute's bed (32,000 grains), seen from every preset and an orbit, at a small size: with culling the
  // renderer draws fewer spheres (measured: 30%, 34%, 8%, 15% of them), and every pixel is the same as without.
  constexpr int w = 480, h = 270;
  OffscreenContext context(w, h);
  SphereRenderer renderer;
  const io::LammpsData data = io::readLammpsData(std::filesystem::path(BOOMING_TEST_DATA) / "lammps-chute" / "data.chute.gz", {2});
  const core::Particles& p = data.particles;
  SphereBatch batch;
  float top = 0.0f;
  for (std::size_t i = 0; i < p.size(); ++i) {
    batch.xyzr.insert(batch.xyzr.end(), {float(p.x[i]), float(p.y[i]), float(p.z[i]), float(p.radius[i])});
    top = std::max(top, float(p.z[i] + p.radius[i]));
    const Rgba c = p.fixed[i] ? kFixedGray : diverging(p.vz[i], 0.05);
    batch.rgba.insert(batch.rgba.end(), c.begin(), c.end());
  }
  const float lx = float(data.box.lx), ly = float(data.box.ly);
  for (const auto& [preset, orbit, zoom, maxKept] : {std::tuple{CameraPreset::Side, 0.0f, 1.0f, 0.4},
                                                     {CameraPreset::Oblique, 0.0f, 1.0f, 0.4},
                                                     {CameraPreset::Oblique, 130.0f, 2.5f, 0.2},
                                                     {CameraPreset::Top, 0.0f, 1.0f, 0.2}}) {
    const Camera camera = frameCell(preset, lx, ly, top, static_cast<float>(w) / h, orbit, zoom);
    RenderStyle style;
    style.cull = false;
    renderer.render(batch, camera, w, h, style, lx, ly, top);
    ASSERT_EQ(renderer.drawn(), batch.size());
    std::vector<std::uint8_t> all, culled;
    context.readPixels(all);
    style.cull = true;
    renderer.render(batch, camera, w, h, style, lx, ly, top);
    context.readPixels(culled);
    const std::string view = "preset " + std::to_string(static_cast<int>(preset)) + " orbit " + std::to_string(orbit);
    EXPECT_LT(static_cast<double>(renderer.drawn()), maxKept * static_cast<double>(batch.size())) << view;
    std::size_t differ = 0;
    for (std::size_t k = 0; k < all.size(); ++k) differ += all[k] != culled[k];
    EXPECT_EQ(differ, 0u) << view;
  }
}

TEST(Culling, TheNextFrameCulledFromTheLastOnesOrderIsTheSame) {
  // A video's next frame: every grain moved by its velocity over 10 steps. The culler that drew the frame before
  // starts from that frame's order (nearly sorted); a fresh one sorts from scratch. Same spheres kept, same pixels.
  constexpr int w = 480, h = 270;
  OffscreenContext context(w, h);
  SphereRenderer warm, fresh;
  const io::LammpsData data = io::readLammpsData(std::filesystem::path(BOOMING_TEST_DATA) / "lammps-chute" / "data.chute.gz", {2});
  const core::Particles& p = data.particles;
  SphereBatch before, after;
  float top = 0.0f;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const float dt = 10 * 1e-4f;
    before.xyzr.insert(before.xyzr.end(), {float(p.x[i]), float(p.y[i]), float(p.z[i]), float(p.radius[i])});
    after.xyzr.insert(after.xyzr.end(), {float(p.x[i] + dt * p.vx[i]), float(p.y[i] + dt * p.vy[i]), float(p.z[i] + dt * p.vz[i]),
                                         float(p.radius[i])});
    top = std::max(top, float(p.z[i] + p.radius[i]));
    const Rgba c = p.fixed[i] ? kFixedGray : diverging(p.vz[i], 0.05);
    before.rgba.insert(before.rgba.end(), c.begin(), c.end());
  }
  after.rgba = before.rgba;
  const float lx = float(data.box.lx), ly = float(data.box.ly);
  const Camera camera = frameCell(CameraPreset::Oblique, lx, ly, top, static_cast<float>(w) / h, 0.0f, 1.0f);
  const RenderStyle style;
  warm.render(before, camera, w, h, style, lx, ly, top);
  warm.render(after, camera, w, h, style, lx, ly, top);
  std::vector<std::uint8_t> fromLast, fromScratch;
  context.readPixels(fromLast);
  fresh.render(after, camera, w, h, style, lx, ly, top);
  context.readPixels(fromScratch);
  EXPECT_EQ(warm.drawn(), fresh.drawn());
  EXPECT_LT(warm.drawn(), after.size() / 2);
  EXPECT_TRUE(fromLast == fromScratch);
}

TEST(Video, EncodedFramesDecodeBackWithTheirCountSizeAndColours) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("booming-video-" + std::to_string(::getpid()) + ".mp4");
  VideoSettings settings;
  settings.width = 64;
  settings.height = 48;
  settings.fps = 25;
  {
    VideoEncoder encoder(path, settings);
    std::vector<std::uint8_t> frame(64 * 48 * 4);
    for (int k = 0; k < 30; ++k) {
      for (int i = 0; i < 64 * 48; ++i) {
        const bool left = i % 64 < 32;  // left half red, right half blue
        frame[4 * i] = left ? 200 : 20;
        frame[4 * i + 1] = 30;
        frame[4 * i + 2] = left ? 20 : 200;
        frame[4 * i + 3] = 255;
      }
      encoder.addFrame(frame.data());
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << "the video appears under its name only when finished";
    encoder.finish();
  }
  const DecodedVideo video = decodeVideo(path, true);
  EXPECT_EQ(video.frames, 30);
  EXPECT_EQ(video.width, 64);
  EXPECT_EQ(video.height, 48);
  EXPECT_NEAR(video.fps, 25.0, 1e-9);
  EXPECT_EQ(video.videoStreams, 1);
  ASSERT_EQ(video.rgba.size(), 30u);
  const Pixel left = at(video.rgba[15], 10, 24, 64);
  const Pixel right = at(video.rgba[15], 54, 24, 64);
  EXPECT_NEAR(left.r, 200, 12);
  EXPECT_NEAR(left.b, 20, 12);
  EXPECT_NEAR(right.b, 200, 12);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace booming::render
