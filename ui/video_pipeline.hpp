#pragma once
// A scene simulated and rendered at once (booming render SCENE): the engine runs on the caller's thread and
// hands each frame, with the series rows since the last one, to a render thread through a bounded queue (the
// engine waits when the renderer falls behind, so every frame is drawn); the render thread's first error is
// rethrown on the engine's.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "core/particles.hpp"
#include "run/runner.hpp"
#include "scene/scene.hpp"
#include "ui/live_view.hpp"

namespace booming::ui {

// A frame handed from the simulation thread to the render thread, with the series rows since the last one.
struct LiveFrame {
  double time = 0.0;
  std::vector<float> x, v;
  std::vector<std::uint8_t> fixed;
  Series rows;
  bool last = false;
  // With the first frame only (the render thread makes no HDF5 call: Debian's HDF5 is not thread-safe).
  std::vector<double> radius;
  core::Box box;
  RunFacts facts;
};

class FrameQueue {
 public:
  // Waits while the queue is full; rethrows the render thread's error if it failed.
  void push(LiveFrame f);
  // Waits for the next frame.
  LiveFrame pop();
  // The render thread failed: the engine's next push rethrows `e`.
  void fail(std::exception_ptr e);
  std::exception_ptr error();

 private:
  static constexpr std::size_t kDepth = 4;
  std::mutex m_mutex;
  std::condition_variable m_changed;
  std::deque<LiveFrame> m_queue;
  std::exception_ptr m_error;
};

// The run's observer on the engine's side: series rows gathered, each frame copied into the queue.
class PipelineObserver : public run::RunObserver {
 public:
  PipelineObserver(FrameQueue& queue, const scene::Scene& scene) : m_queue(queue), m_scene(scene) {}
  void sample(double time, const core::BedSample& row) override;
  void frame(double time, const core::Particles& p, const core::Box& box) override;

 private:
  FrameQueue& m_queue;
  const scene::Scene& m_scene;
  Series m_rows;
  bool m_first = true;
};

// Tells the render thread that no frame follows, waits for it, and rethrows its error if it failed.
void endDrawing(FrameQueue& queue, std::thread& renderThread);

}  // namespace booming::ui
