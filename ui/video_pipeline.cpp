#include "ui/video_pipeline.hpp"

#include <utility>

namespace booming::ui {

void FrameQueue::push(LiveFrame f) {
  std::unique_lock lock(m_mutex);
  m_changed.wait(lock, [&] { return m_queue.size() < kDepth || m_error; });
  if (m_error) std::rethrow_exception(m_error);
  m_queue.push_back(std::move(f));
  m_changed.notify_all();
}

LiveFrame FrameQueue::pop() {
  std::unique_lock lock(m_mutex);
  m_changed.wait(lock, [&] { return !m_queue.empty(); });
  LiveFrame f = std::move(m_queue.front());
  m_queue.pop_front();
  m_changed.notify_all();
  return f;
}

void FrameQueue::fail(std::exception_ptr e) {
  const std::lock_guard lock(m_mutex);
  m_error = e;
  m_queue.clear();
  m_changed.notify_all();
}

std::exception_ptr FrameQueue::error() {
  const std::lock_guard lock(m_mutex);
  return m_error;
}

void PipelineObserver::sample(double time, const core::BedSample& row) {
  m_rows.time.push_back(time);
  m_rows.vz.push_back(row.vzBed);
  m_rows.ke.push_back(row.keTranslational);
}

void PipelineObserver::frame(double time, const core::Particles& p, const core::Box& box) {
  LiveFrame f;
  f.time = time;
  copyGrains(p, box, f.x, f.v);
  f.fixed = p.fixed;
  if (m_first) {
    f.radius.assign(p.radius.begin(), p.radius.end());
    f.box = box;
    f.facts = factsOf(m_scene, p, box);
    m_first = false;
  }
  f.rows = std::move(m_rows);
  m_rows = Series{};
  m_queue.push(std::move(f));
}

void endDrawing(FrameQueue& queue, std::thread& renderThread) {
  LiveFrame end;
  end.last = true;
  queue.push(std::move(end));
  renderThread.join();
  if (auto e = queue.error()) std::rethrow_exception(e);
}

}  // namespace booming::ui
