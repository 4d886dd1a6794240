#include "plot_layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace booming::ui {

namespace {

std::string fixed(double v, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", std::max(decimals, 0), v);
  std::string s = text;
  if (s == "-0" || (s.rfind("-0.", 0) == 0 && s.find_first_not_of("-0.") == std::string::npos)) s = s.substr(1);
  return s;
}

// Decimals that show a step's significant digit (0.25 needs 2, 0.2 needs 1, 5 needs 0).
int decimalsFor(double step) {
  for (int d = 0; d < 12; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 12;
}

}  // namespace

std::string formatTick(double value, double step, const std::string& unit) {
  const double a = std::max(std::abs(value), std::abs(step));
  const char* prefix = "";
  double scale = 1.0;
  if (a >= 1e4) {
    if (a >= 1e9) prefix = "G", scale = 1e9;
    else if (a >= 1e6) prefix = "M", scale = 1e6;
    else prefix = "k", scale = 1e3;
  } else if (a < 1e-3 && a > 0.0) {
    if (a < 1e-6) prefix = "n", scale = 1e-9;
    else prefix = "u", scale = 1e-6;
  } else if (!unit.empty() && a >= 1e3) {
    prefix = "k", scale = 1e3;  // "1.5 kHz" reads better than "1500 Hz"
  }
  if (std::abs(value) < 1e-9 * std::abs(step)) value = 0.0;
  if (value == 0.0) return unit.empty() ? "0" : "0 " + unit;
  const std::string number = fixed(value / scale, decimalsFor(step / scale));
  return unit.empty() ? number + prefix : number + " " + prefix + unit;
}

std::string formatDecade(double value) {
  const int e = static_cast<int>(std::lround(std::log10(value)));
  if (e >= -3 && e <= 3) return fixed(std::pow(10.0, e), std::max(0, -e));
  return "1e" + std::to_string(e);
}

std::vector<Tick> layoutTicks(double min, double max, bool log, float pixels, bool horizontal, float lineHeight,
                              const TextWidth& width, float gap, int most, const std::string& unit) {
  std::vector<Tick> best;
  if (!(max > min) || !(pixels > 0.0f)) return best;
  const auto fits = [&](const std::vector<Tick>& ticks, const std::vector<float>& at) {
    for (std::size_t k = 1; k < ticks.size(); ++k) {
      const float space = std::abs(at[k] - at[k - 1]);
      const float need = horizontal ? 0.5f * (width(ticks[k].label) + width(ticks[k - 1].label)) + gap : lineHeight + 0.5f * gap;
      if (space < need) return false;
    }
    return true;
  };
  const auto position = [&](double v) {
    const double n = log ? (std::log10(v) - std::log10(min)) / (std::log10(max) - std::log10(min)) : (v - min) / (max - min);
    return static_cast<float>(n) * pixels;
  };
  if (log) {
    const int from = static_cast<int>(std::ceil(std::log10(min) - 1e-9)), to = static_cast<int>(std::floor(std::log10(max) + 1e-9));
    // An axis of one or two decades also gets 2 and 5 times each decade, when their labels fit.
    if (to - from < 2) {
      std::vector<Tick> ticks;
      std::vector<float> at;
      for (int e = from - 1; e <= to; ++e) {
        for (double m : {1.0, 2.0, 5.0}) {
          const double v = m * std::pow(10.0, e);
          if (v < min * (1.0 - 1e-9) || v > max * (1.0 + 1e-9)) continue;
          ticks.push_back({v, formatTick(v, v, unit)});
          at.push_back(position(v));
        }
      }
      if (ticks.size() >= 3 && fits(ticks, at)) return ticks;
    }
    for (int every = 1; every <= std::max(1, to - from + 1); ++every) {
      std::vector<Tick> ticks;
      std::vector<float> at;
      for (int e = from; e <= to; e += every) {
        const double v = std::pow(10.0, e);
        ticks.push_back({v, unit.empty() ? formatDecade(v) : formatTick(v, v, unit)});
        at.push_back(position(v));
      }
      if (fits(ticks, at) || ticks.size() <= 2) return ticks;
    }
    return best;
  }
  // Linear: try steps from fine to coarse on the 1-2-5 ladder; keep the finest that fits.
  const double span = max - min;
  double step = std::pow(10.0, std::floor(std::log10(span / std::max(most, 1))));
  for (int tries = 0; tries < 40; ++tries) {
    std::vector<Tick> ticks;
    std::vector<float> at;
    for (double v = std::ceil(min / step - 1e-9) * step; v <= max + 1e-9 * step; v += step) {
      ticks.push_back({v, formatTick(v, step, unit)});
      at.push_back(position(v));
    }
    if (static_cast<int>(ticks.size()) <= most && fits(ticks, at)) return ticks;
    if (ticks.size() <= 2) {
      best = ticks;
      break;
    }
    const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    step *= m < 1.5 ? 2.0 : m < 3.5 ? 2.5 : 2.0;  // 1 -> 2 -> 5 -> 10
  }
  return best;
}

std::vector<std::string> wrapText(const std::string& text, float maxWidth, const TextWidth& width) {
  std::vector<std::string> lines;
  std::string line, word;
  const auto flush = [&] {
    if (word.empty()) return;
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && width(candidate) > maxWidth) {
      lines.push_back(line);
      line = word;
    } else {
      line = candidate;
    }
    word.clear();
  };
  for (char c : text) {
    if (c == ' ') flush();
    else word += c;
  }
  flush();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

int leastCoveredCorner(float x0, float y0, float x1, float y1, float w, float h, const std::vector<float>& points) {
  const float m = 4.0f;
  const float boxes[4][2] = {{x1 - m - w, y0 + m}, {x0 + m, y0 + m}, {x1 - m - w, y1 - m - h}, {x0 + m, y1 - m - h}};
  int best = 0;
  std::size_t fewest = static_cast<std::size_t>(-1);
  for (int c = 0; c < 4; ++c) {
    std::size_t n = 0;
    for (std::size_t k = 0; k + 1 < points.size(); k += 2) {
      if (points[k] >= boxes[c][0] && points[k] <= boxes[c][0] + w && points[k + 1] >= boxes[c][1] && points[k + 1] <= boxes[c][1] + h) ++n;
    }
    if (n < fewest) fewest = n, best = c;
  }
  return best;
}

}  // namespace booming::ui
