#pragma once
// The explorer's demo scripts (docs/explorer.md): a TOML file of timed actions, played headless and in
// lockstep into a video with sound. The player is a backend (backend.hpp): before each frame it applies the
// actions due, through the same setters the widgets call or as input events, and lets the bed run exactly
// `sim_per_second / fps` further, so that a script makes the same video on any machine.
#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "run/live_run.hpp"
#include "run/progress.hpp"
#include "ui/explore/backend.hpp"

namespace booming::ui::explore {

namespace fs = std::filesystem;


struct ScriptAction {
  double at = 0.0;  // video seconds
  toml::table table;
};

struct Script {
  std::string scene = "teaching-demo";
  std::vector<std::string> overrides;
  std::string size = "960x540";
  int fps = 30;
  double seconds = 10.0;
  double simPerSecond = 1.0;  // simulated sqrt(d/g) per video second (lockstep)
  double diameter = 200e-6;
  fs::path output;
  std::vector<ScriptAction> actions;
};

// Reads a script; unknown keys and actions are errors naming them (ExploreError).
Script loadScript(const fs::path& path);

class Explorer;
class RemoteInput;

// Applies one action: controls through the same setters the widgets call, pointer and keys as input events.
void applyAction(Explorer& ex, RemoteInput& remote, const ScriptAction& a, int fps, int width, int height);

class ScriptPlayer final : public Backend {
 public:
  // `scriptPath` names the script in the message of a stop signal.
  ScriptPlayer(const Script& script, run::LiveBed& bed, fs::path scriptPath, fs::path video, int width, int height);
  // The actions due at this frame, then the bed run to the frame's time; false after the last frame.
  bool pump(Explorer& explorer) override;
  void present(const std::vector<std::uint8_t>& rgba) override;
  std::int64_t total() const { return m_total; }
  void finish(double time) { m_progress.finish(time); }

 private:
  void waitForBed(Explorer& explorer);

  const Script& m_script;
  run::LiveBed& m_bed;
  fs::path m_scriptPath, m_video;
  int m_width, m_height;
  std::int64_t m_total = 0, m_frame = 0;
  std::size_t m_next = 0;
  double m_simPerFrame = 0.0, m_target = 0.0;
  bool m_started = false;
  Explorer* m_explorer = nullptr;
  run::ProgressBar m_progress;
};

}  // namespace booming::ui::explore
