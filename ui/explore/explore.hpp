#pragma once
// booming explore: the interactive explorer. Every pixel is drawn offscreen (OSMesa: the bed, the spectrum
// panel and the Dear ImGui controls, the very pixels a video records), and then presented in one of three
// ways: an SDL2 window (mouse and keyboard through ImGui's SDL backend), a browser (`--serve PORT`: the
// frames as JPEG, input posted back by a small page; localhost by default), or nothing at all (a scripted
// demo, `--script FILE`: timed actions, through the same input and control paths, into a video with sound).
// The simulation runs on its own thread (run/live_run.hpp), so the interface stays responsive.
//
// The parts: the explorer's state and controls (explorer.hpp, controls.cpp), driven through a small
// window/input interface (backend.hpp) by the frame loop (frame_loop.hpp); the SDL window (sdl_window.hpp),
// the browser server (browser.hpp, frame_server.hpp; its page assets/explore/page.html) and the script
// player (script.hpp) are backends of that interface; remote_input.hpp queues the input that does not come
// from a window.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace booming::ui::explore {

struct Options {
  std::string source = "teaching-demo";  // scene name or TOML file
  std::vector<std::string> overrides;    // --set key=value
  std::string size = "960x540";
  double diameter = 200e-6;              // m: physical units of the panel and the sound
  std::filesystem::path script;          // a demo script (headless, lockstep, records a video)
  int serve = -1;                        // a port for the browser view (0: a free one, printed); -1: none
  std::string bind = "127.0.0.1";
  bool headless = false;                 // no window (implied by --script; with --serve, no window unless asked)
  bool window = false;                   // a window even with --serve
  std::filesystem::path stateFile;       // the explorer's state as JSON, rewritten 4 times a second
  std::filesystem::path output = "recordings/explore";  // records, screenshots, the preparation cache
  double quitAfter = 0.0;                // wall seconds (0: until closed)
  int threads = 0;                       // engine threads (0: one fewer than the cores, at least one)
  bool force = false;                    // a script may replace its video
};

// Bad options, a bad script, or no display for a window: the message names the problem and the fix.
struct ExploreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs the explorer as the options say; the exit code.
int explore(const Options& options);

}  // namespace booming::ui::explore
