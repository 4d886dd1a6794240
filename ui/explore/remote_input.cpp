#include "ui/explore/remote_input.hpp"

#include <SDL_scancode.h>
#include <imgui.h>

#include <algorithm>
#include <cctype>

namespace booming::ui::explore {

int scancodeOf(const std::string& name) {
  std::string n = name;
  if (n.rfind("Key", 0) == 0 && n.size() == 4) n = n.substr(3);
  if (n.rfind("Digit", 0) == 0 && n.size() == 6) n = n.substr(5);
  if (n.rfind("Arrow", 0) == 0) n = n.substr(5);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (n.size() == 1 && n[0] >= 'a' && n[0] <= 'z') return SDL_SCANCODE_A + (n[0] - 'a');
  if (n.size() == 1 && n[0] >= '1' && n[0] <= '9') return SDL_SCANCODE_1 + (n[0] - '1');
  if (n == "0") return SDL_SCANCODE_0;
  if (n == "space" || n == " ") return SDL_SCANCODE_SPACE;
  if (n == "enter" || n == "return") return SDL_SCANCODE_RETURN;
  if (n == "escape" || n == "esc") return SDL_SCANCODE_ESCAPE;
  if (n == "tab") return SDL_SCANCODE_TAB;
  if (n == "backspace") return SDL_SCANCODE_BACKSPACE;
  if (n == "left") return SDL_SCANCODE_LEFT;
  if (n == "right") return SDL_SCANCODE_RIGHT;
  if (n == "up") return SDL_SCANCODE_UP;
  if (n == "down") return SDL_SCANCODE_DOWN;
  if (n == "period" || n == ".") return SDL_SCANCODE_PERIOD;
  if (n == "minus" || n == "-") return SDL_SCANCODE_MINUS;
  if (n == "equal" || n == "=") return SDL_SCANCODE_EQUALS;
  if (n == "f12") return SDL_SCANCODE_F12;
  return 0;
}

void mapKeysToScancodes(ImGuiIO& io) {
  io.KeyMap[ImGuiKey_Tab] = SDL_SCANCODE_TAB;
  io.KeyMap[ImGuiKey_LeftArrow] = SDL_SCANCODE_LEFT;
  io.KeyMap[ImGuiKey_RightArrow] = SDL_SCANCODE_RIGHT;
  io.KeyMap[ImGuiKey_UpArrow] = SDL_SCANCODE_UP;
  io.KeyMap[ImGuiKey_DownArrow] = SDL_SCANCODE_DOWN;
  io.KeyMap[ImGuiKey_Space] = SDL_SCANCODE_SPACE;
  io.KeyMap[ImGuiKey_Enter] = SDL_SCANCODE_RETURN;
  io.KeyMap[ImGuiKey_Escape] = SDL_SCANCODE_ESCAPE;
  io.KeyMap[ImGuiKey_Backspace] = SDL_SCANCODE_BACKSPACE;
}

void RemoteInput::push(const RemoteEvent& event) {
  const std::lock_guard lock(m_mutex);
  // Bounded: a client that posts faster than the frames consume loses its oldest pointer moves first (each
  // later move says where the pointer is), then, past twice the bound, the oldest events of any kind.
  if (m_queue.size() >= kMaxQueued) {
    const auto move = std::find_if(m_queue.begin(), m_queue.end(), [](const RemoteEvent& e) { return e.kind == RemoteEvent::Kind::Move; });
    if (move != m_queue.end()) m_queue.erase(move);
    else if (m_queue.size() >= 2 * kMaxQueued) m_queue.pop_front();
  }
  m_queue.push_back(event);
}

std::size_t RemoteInput::handled() const {
  const std::lock_guard lock(m_mutex);
  return m_handled;
}

void RemoteInput::feed(ImGuiIO& io) {
  const std::lock_guard lock(m_mutex);
  const bool released = m_heldKey >= 0;  // a key held last frame is released now: the next press waits a frame
  if (released) {
    io.KeysDown[m_heldKey] = false;
    m_heldKey = -1;
  }
  // Buttons held remotely stay down whatever a window's backend read from its own mouse; the remote pointer's
  // position counts in frames that carry its events or while one of its buttons is down.
  bool anyDown = false;
  for (int b = 0; b < 5; ++b) {
    io.MouseDown[b] = io.MouseDown[b] || m_down[b];
    anyDown = anyDown || m_down[b];
  }
  if (m_known && (anyDown || !m_queue.empty())) io.MousePos = ImVec2(m_x, m_y);
  while (!m_queue.empty()) {
    const RemoteEvent e = m_queue.front();
    if (e.kind == RemoteEvent::Kind::Key && (m_heldKey >= 0 || released)) break;
    m_queue.pop_front();
    ++m_handled;
    bool endFrame = false;
    switch (e.kind) {
      case RemoteEvent::Kind::Move:
        m_known = true;
        m_x = e.x;
        m_y = e.y;
        io.MousePos = ImVec2(e.x, e.y);
        break;
      case RemoteEvent::Kind::Down:
      case RemoteEvent::Kind::Up: {
        const int b = std::clamp(e.button, 0, 4);
        m_down[b] = e.kind == RemoteEvent::Kind::Down;
        io.MouseDown[b] = m_down[b];
        endFrame = true;  // the next events see this change from the next frame on
        break;
      }
      case RemoteEvent::Kind::Wheel: io.MouseWheel += e.wheel; break;
      case RemoteEvent::Kind::Key:
        if (e.scancode > 0 && e.scancode < 512) {
          io.KeysDown[e.scancode] = true;
          m_heldKey = e.scancode;
        }
        endFrame = true;
        break;
    }
    if (endFrame) break;
  }
}

}  // namespace booming::ui::explore
