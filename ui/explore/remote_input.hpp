#pragma once
// Input that does not come from the window: a browser's events or a demo script's. They are queued here and
// handed to Dear ImGui frame by frame, as a platform backend would (one button change per frame, so a click
// shorter than a frame is not lost; a key is held for one frame); past ImGui, they take the same paths as a
// person's mouse and keyboard in the window. Keys are SDL scancodes, as ImGui's SDL backend indexes them.
#include <deque>
#include <mutex>
#include <string>

struct ImGuiIO;

namespace booming::ui::explore {

struct RemoteEvent {
  enum class Kind { Move, Down, Up, Wheel, Key } kind = Kind::Move;
  float x = 0.0f, y = 0.0f;  // Move: pixels from the top left of the frame
  int button = 0;            // Down, Up: 0 left, 1 right, 2 middle
  float wheel = 0.0f;        // Wheel: notches, + away from the user
  int scancode = 0;          // Key
};

// The SDL scancode of a key name: a browser's KeyboardEvent.code ("KeyA", "Digit1", "Space", "ArrowLeft")
// or a script's ("a", "1", "space", "left", "escape"); 0 when unknown.
int scancodeOf(const std::string& name);

class RemoteInput {
 public:
  void push(const RemoteEvent& event);
  // Hands this frame's share of the queue to `io` (call just before ImGui's new frame).
  void feed(ImGuiIO& io);
  std::size_t handled() const;  // events handed to ImGui so far

  static constexpr std::size_t kMaxQueued = 4096;

 private:
  mutable std::mutex m_mutex;
  std::deque<RemoteEvent> m_queue;
  int m_heldKey = -1;
  std::size_t m_handled = 0;
  bool m_known = false;
  bool m_down[5] = {false, false, false, false, false};
  float m_x = -1e30f, m_y = -1e30f;
};

// Sets ImGui's key map to SDL scancodes, as its SDL backend does (for a frame fed by RemoteInput alone).
void mapKeysToScancodes(ImGuiIO& io);

}  // namespace booming::ui::explore
