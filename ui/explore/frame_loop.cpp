#include "ui/explore/frame_loop.hpp"

#include <algorithm>
#include <thread>

#include "io/text_file.hpp"
#include "run/stop_request.hpp"

namespace booming::ui::explore {

void runLoop(Explorer& ex, const std::vector<Backend*>& backends, const LoopOptions& o) {
  struct Unhook {  // the sounds' hooks point at the backends only while the loop runs (or until it throws)
    Explorer& ex;
    ~Unhook() {
      ex.play = {};
      ex.offerSound = {};
    }
  } unhook{ex};
  ex.play = [&](const std::vector<float>& samples, std::string& why) {
    for (Backend* b : backends) {
      if (b->play(samples, why)) return true;
    }
    return false;
  };
  ex.offerSound = [&](const std::vector<std::uint8_t>& wav) {
    for (Backend* b : backends) b->offerSound(wav);
  };
  const auto started = Clock::now();
  auto last = Clock::now(), lastState = Clock::now() - std::chrono::seconds(1);
  const auto feed = [&] {
    for (Backend* b : backends) b->newFrame();
  };
  while (!(o.endOnQuit && ex.quit())) {
    bool open = true;
    for (Backend* b : backends) open = b->pump(ex) && open;
    if (!open || run::stopSignal() != 0) break;
    const double dt = o.frameSeconds > 0.0 ? o.frameSeconds : std::max(1e-4, seconds(last));
    last = Clock::now();
    const std::vector<std::uint8_t>& pixels = ex.frame(static_cast<float>(dt), feed);
    for (Backend* b : backends) b->present(pixels);
    if (seconds(lastState) > LoopOptions::kStateEvery) {
      lastState = Clock::now();
      const std::string state = ex.stateJson();
      for (Backend* b : backends) b->publishState(state);
      if (!o.stateFile.empty()) io::writeTextAtomically(o.stateFile, state);
    }
    if (o.quitAfter > 0.0 && seconds(started) > o.quitAfter) break;
    const double spent = seconds(last);
    if (o.frameSeconds <= 0.0 && spent < 1.0 / LoopOptions::kMaxFps) {
      std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / LoopOptions::kMaxFps - spent));
    }
  }
}

}  // namespace booming::ui::explore
