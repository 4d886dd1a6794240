#include "run/progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>

namespace booming::run {

std::string formatDuration(double seconds) {
  if (seconds < 120.0) return fmt::format("{:.0f} s", seconds);
  if (seconds < 7200.0) return fmt::format("{:.1f} min", seconds / 60.0);
  if (seconds < 2.0 * 86400.0) return fmt::format("{:.1f} h", seconds / 3600.0);
  return fmt::format("{:.1f} days", seconds / 86400.0);
}


ProgressBar::ProgressBar(std::string stage, std::int64_t totalSteps, std::int64_t grains)
    : m_stage(std::move(stage)),
      m_total(std::max<std::int64_t>(1, totalSteps)),
      m_grains(grains),
      m_terminal(isatty(STDERR_FILENO) != 0),
      m_start(std::chrono::steady_clock::now()),
      m_lastDraw(m_start) {}

double ProgressBar::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
}

void ProgressBar::update(std::int64_t done, double time) {
  const auto now = std::chrono::steady_clock::now();
  if (m_terminal) {
    if (now - m_lastDraw < std::chrono::milliseconds(250)) return;
    m_lastDraw = now;
    draw(done, time, false);
  } else {
    const int decile = static_cast<int>(10 * done / m_total);
    if (decile == m_lastDecile) return;
    m_lastDecile = decile;
    draw(done, time, false);
  }
}

void ProgressBar::finish(double time) { draw(m_total, time, true); }

void ProgressBar::draw(std::int64_t done, double time, bool final) {
  const double elapsed = elapsedSeconds();
  const double fraction = static_cast<double>(done) / static_cast<double>(m_total);
  const double stepsPerSecond = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = stepsPerSecond > 0 ? static_cast<double>(m_total - done) / stepsPerSecond : 0.0;
  constexpr int width = 28;
  const int filled = static_cast<int>(fraction * width);
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
  const std::string text =
      fmt::format("{:<10} [{}] {:5.1f}%  t = {:8.2f} sqrt(d/g)  {}  {}", m_stage, bar, 100.0 * fraction, time,
                  m_grains > 0 ? fmt::format("{:8.0f} steps/s  {:.2e} grain-steps/s", stepsPerSecond, stepsPerSecond * m_grains)
                               : fmt::format("{:6.1f} frames/s", stepsPerSecond),
                  final ? fmt::format("done in {:.1f} s", elapsed) : fmt::format("ETA {:.0f} s", eta));
  if (m_terminal) {
    std::fprintf(stderr, "\r%s\033[K%s", text.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  std::fflush(stderr);
}

}  // namespace booming::run
