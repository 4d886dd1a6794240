// Renderer throughput: a state (a LAMMPS data file, e.g. data.chute's 32,000 grains, or a generated bed of
// N grains) rendered repeatedly at WxH with the side camera tilted like LAMMPS's `view 80 -30`, coloured
// by vz. Prints frames/s for render alone (draw + read back the pixels) and for render + H.264 encode.
//   render_bench DATA|--grains N [--size 1280x720] [--frames 60] [--video out.mp4] [--png out.ppm]
//                [--write-data bed.data]   (the generated bed as a LAMMPS data file, for LAMMPS's renderer)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/packing.hpp"
#include "io/lammps_data.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/gl_context.hpp"
#include "render/sphere_renderer.hpp"
#include "render/video_encoder.hpp"

using namespace booming;

int main(int argc, char** argv) {
  std::string data, video = "/tmp/render_bench.mp4", ppm, writeData;
  int width = 1280, height = 720, frames = 60;
  std::size_t grains = 0;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--size" && k + 1 < argc) std::sscanf(argv[++k], "%dx%d", &width, &height);
    else if (a == "--frames" && k + 1 < argc) frames = std::stoi(argv[++k]);
    else if (a == "--grains" && k + 1 < argc) grains = std::stoul(argv[++k]);
    else if (a == "--video" && k + 1 < argc) video = argv[++k];
    else if (a == "--png" && k + 1 < argc) ppm = argv[++k];
    else if (a == "--write-data" && k + 1 < argc) writeData = argv[++k];
    else data = a;
  }
  core::Particles p;
  core::Box box;
  if (grains > 0) {
    core::ChuteBedSpec spec;
    spec.mobile = grains;
    p = core::makeChuteBed(spec, box);
    for (std::size_t i = 0; i < p.size(); ++i) p.vz[i] = 0.3 * std::sin(0.7 * static_cast<double>(i));
  } else {
    io::LammpsData d = io::readLammpsData(data, {2});
    p = std::move(d.particles);
    box = d.box;
  }
  double top = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.z[i] + p.radius[i]);
  if (!writeData.empty()) io::writeLammpsData(writeData, p, box, 0.0, top + 1.0, "render_bench generated bed");
  render::OffscreenContext context(width, height);
  render::SphereRenderer renderer;
  render::SphereBatch batch;
  std::vector<double> speeds;
  for (std::size_t i = 0; i < p.size(); ++i) if (!p.fixed[i]) speeds.push_back(std::abs(p.vz[i]));
  const double range = render::robustRange(speeds, 0.98);
  for (std::size_t i = 0; i < p.size(); ++i) {
    batch.xyzr.insert(batch.xyzr.end(), {float(p.x[i]), float(p.y[i]), float(p.z[i]), float(p.radius[i])});
    const render::Rgba c = p.fixed[i] ? render::kFixedGray : render::diverging(p.vz[i], range);
    batch.rgba.insert(batch.rgba.end(), c.begin(), c.end());
  }
  // LAMMPS's `view 80 -30`: 80 degrees from the z axis, -30 degrees about it.
  render::Camera camera = render::frameCell(render::CameraPreset::Oblique, float(box.lx), float(box.ly), float(top),
                                            float(width) / height);
  render::RenderStyle style;
  std::vector<std::uint8_t> pixels;
  renderer.render(batch, camera, width, height, style, float(box.lx), float(box.ly), float(top));
  context.readPixels(pixels);  // warm-up (shader compilation)
  for (int f = 0; f < std::min(frames, 10); ++f) {  // llvmpipe's first frames are slower (JIT, buffers)
    renderer.render(batch, camera, width, height, style, float(box.lx), float(box.ly), float(top));
    context.readPixels(pixels);
  }
  // Draw-only: the best of three blocks of `frames` (llvmpipe sometimes stalls a block while it compiles
  // shader variants in the background).
  double renderSeconds = 1e300;
  auto t0 = std::chrono::steady_clock::now();
  for (int block = 0; block < 3; ++block) {
    t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
      renderer.render(batch, camera, width, height, style, float(box.lx), float(box.ly), float(top));
      context.readPixels(pixels);
    }
    renderSeconds = std::min(renderSeconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  render::VideoSettings settings;
  settings.width = width;
  settings.height = height;
  t0 = std::chrono::steady_clock::now();
  {
    render::VideoEncoder encoder(video, settings);
    for (int f = 0; f < frames; ++f) {
      renderer.render(batch, camera, width, height, style, float(box.lx), float(box.ly), float(top));
      context.readPixels(pixels);
      encoder.addFrame(pixels.data());
    }
    encoder.finish();
  }
  const double encodeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!ppm.empty()) {
    std::ofstream out(ppm, std::ios::binary);
    out << "P6\n" << width << " " << height << "\n255\n";
    for (std::size_t k = 0; k < pixels.size(); k += 4) out.write(reinterpret_cast<const char*>(&pixels[k]), 3);
  }
  // The same frames without culling, for the gain and the check that the image is unchanged.
  style.cull = false;
  std::vector<std::uint8_t> unculled;
  renderer.render(batch, camera, width, height, style, float(box.lx), float(box.ly), float(top));
  context.readPixels(unculled);
  std::size_t differ = 0;
  for (std::size_t k = 0; k < pixels.size(); ++k) differ += pixels[k] != unculled[k];
  t0 = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    renderer.render(batch, camera, width, height, style, float(box.lx), float(box.ly), float(top));
    context.readPixels(unculled);
  }
  const double uncullSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  style.cull = true;
  renderer.render(batch, camera, width, height, style, float(box.lx), float(box.ly), float(top));
  std::printf("grains=%zu drawn=%zu size=%dx%d frames=%d render_fps=%.3f render_encode_fps=%.3f "
              "render_fps_no_cull=%.3f pixels_differing_from_no_cull=%zu renderer=\"%s\"\n", p.size(),
              renderer.drawn(), width, height, frames, frames / renderSeconds, frames / encodeSeconds,
              frames / uncullSeconds, differ, context.description().c_str());
  return 0;
}
