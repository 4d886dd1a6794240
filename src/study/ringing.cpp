#include "study/ringing.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "study/detection.hpp"

namespace booming::study {

namespace fs = std::filesystem;

// With no window given, a bed that came to rest during its record is analysed where it rings by itself (from
// 2 sqrt(d/g) after it stopped) when that part is long enough to resolve a mode at half the chain model's
// frequency (8 Welch segments of 10 periods: 90 periods); else the whole record. Either way the peak is judged
// by the study's detection gate, and a peak that fails it is not called the mode.
analysis::BedModeReport analyseWhereItRings(const fs::path& dir, const analysis::AnalysisWindow& window) {
  return analyseWhereItRings(io::loadRun(dir), window);
}

analysis::BedModeReport analyseWhereItRings(const io::RunRecord& run, const analysis::AnalysisWindow& window) {
  const bool given = window.from > 0.0 || window.afterStop || window.length;
  analysis::BedModeReport r = analysis::analyseBed(run, window);
  r.windowRule = given ? "as given" : "the whole record";
  if (!given && r.stopTime >= 0.0) {
    const double end = r.from + r.sampleInterval * static_cast<double>(r.samples);
    const double needed = 90.0 / (0.5 * r.chainFrequency);
    if (end - (r.stopTime + 2.0) >= needed) {
      analysis::AnalysisWindow ringing;
      ringing.afterStop = 2.0;
      r = analysis::analyseBed(run, ringing);
      r.windowRule = fmt::format("from 2 sqrt(d/g) after the bed came to rest at t = {:.2f} (where it rings by itself)", r.stopTime);
    } else {
      r.windowRule = fmt::format("the whole record: the bed came to rest at t = {:.2f}, and the {:.1f} sqrt(d/g) after it are too "
                                 "short for a mode near half the chain model ({:.0f} needed)",
                                 r.stopTime, std::max(0.0, end - r.stopTime - 2.0), needed);
    }
  }
  const Detection d = detect(measurementOf(r));
  r.detected = d.detected;
  r.detection = d.why();
  return r;
}

}  // namespace booming::study
