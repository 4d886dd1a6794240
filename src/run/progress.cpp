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

void RateMeter::add(double seconds, std::int64_t done) {
  if (!m_firstSeconds) {
    m_firstSeconds = seconds;
    m_firstDone = done;
  }
  m_seconds = seconds;
  m_done = done;
}

std::optional<double> RateMeter::rate() const {
  if (!m_firstSeconds) return std::nullopt;
  const double span = m_seconds - *m_firstSeconds;
  if (span < kMinSeconds || m_done <= m_firstDone) return std::nullopt;
  return static_cast<double>(m_done - m_firstDone) / span;
}

std::optional<double> RateMeter::secondsLeft(std::int64_t total) const {
  const std::optional<double> r = rate();
  if (!r) return std::nullopt;
  return static_cast<double>(std::max<std::int64_t>(0, total - m_done)) / *r;
}

namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ProgressBar::ProgressBar(std::string stage, std::int64_t total, ProgressUnit unit, std::int64_t grains)
    : ProgressBar(std::move(stage), total, unit, grains, steadySeconds, nullptr) {}

ProgressBar::ProgressBar(std::string stage, std::int64_t total, ProgressUnit unit, std::int64_t grains, Clock clock,
                         Writer writer)
    : m_stage(std::move(stage)),
      m_total(std::max<std::int64_t>(1, total)),
      m_unit(unit),
      m_grains(grains),
      m_clock(std::move(clock)),
      m_writer(std::move(writer)),
      m_terminal(!m_writer && isatty(STDERR_FILENO) != 0),
      m_start(m_clock()),
      m_lastDraw(m_start) {}

double ProgressBar::elapsedSeconds() const { return m_clock() - m_start; }

void ProgressBar::update(std::int64_t done, double time) {
  const double now = m_clock();
  m_meter.add(now - m_start, done);
  if (m_terminal) {
    if (now - m_lastDraw < 0.25) return;
    m_lastDraw = now;
    draw(done, time, false);
    return;
  }
  // Logs: a line every 10%, and one as soon as the rate is measured (the first ETA).
  const int decile = static_cast<int>(10 * done / m_total);
  const bool firstEta = !m_etaShown && m_meter.rate().has_value();
  if (decile == m_lastDecile && !firstEta) return;
  m_lastDecile = decile;
  draw(done, time, false);
}

void ProgressBar::finish(double time) { draw(m_total, time, true); }

std::string ProgressBar::rateText(double perSecond) const {
  if (m_unit == ProgressUnit::Frames) return fmt::format("{:6.1f} frames/s", perSecond);
  return fmt::format("{:8.0f} steps/s  {:.2e} grain-steps/s", perSecond, perSecond * static_cast<double>(m_grains));
}

void ProgressBar::draw(std::int64_t done, double time, bool final) {
  const double elapsed = elapsedSeconds();
  const double fraction = static_cast<double>(done) / static_cast<double>(m_total);
  std::string rate, eta;
  if (final) {
    // The stage's throughput over all of its wall time, warm-up included (what summary.json reports).
    rate = rateText(elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0);
    eta = fmt::format("done in {:.1f} s", elapsed);
  } else if (const std::optional<double> r = m_meter.rate()) {
    rate = rateText(*r);
    eta = "ETA " + formatDuration(*m_meter.secondsLeft(m_total));
    m_etaShown = true;
  } else {
    rate = "measuring the rate";
    eta = "ETA after warm-up";
  }
  constexpr int width = 28;
  const int filled = static_cast<int>(fraction * width);
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
  const std::string text = fmt::format("{:<10} [{}] {:5.1f}%  t = {:8.2f} sqrt(d/g)  {}  {}", m_stage, bar,
                                       100.0 * fraction, time, rate, eta);
  if (m_writer) {
    m_writer(text, final);
    return;
  }
  if (m_terminal) {
    std::fprintf(stderr, "\r%s\033[K%s", text.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  std::fflush(stderr);
}

}  // namespace booming::run
