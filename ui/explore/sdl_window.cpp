#include "ui/explore/sdl_window.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cstdlib>

#include "backends/imgui_impl_sdl.h"
#include "sound/sonify.hpp"
#include "ui/explore/explore.hpp"
#include "ui/explore/explorer.hpp"

namespace booming::ui::explore {

SdlWindow::SdlWindow(int width, int height, const std::string& title)
    : m_width(width), m_height(height) {
  // SDL's accelerated window framebuffer would load GLX into the process beside OSMesa (seen to crash under
  // X11): the frame is copied into a plain software surface instead.
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
  SDL_SetHint(SDL_HINT_MOUSE_FOCUS_CLICKTHROUGH, "1");
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    throw ExploreError(fmt::format("no display for a window (SDL: {}): on a headless machine use --serve PORT "
                                   "(a browser) or --script FILE (a video)",
                                   SDL_GetError()));
  }
  // Without a display SDL falls back to a driver that shows nothing: say so, unless it was asked for.
  const std::string driver = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
  if ((driver == "offscreen" || driver == "dummy" || driver == "evdev") && !std::getenv("SDL_VIDEODRIVER")) {
    SDL_Quit();
    throw ExploreError("no display for a window (SDL found only its '" + driver + "' video driver; is DISPLAY set?): "
                       "on a headless machine use --serve PORT (a browser) or --script FILE (a video)");
  }
  m_title = title;
}

// The window itself, once there is something to show (the bed may take a while to prepare).
void SdlWindow::open() {
  m_window = SDL_CreateWindow(m_title.c_str(), SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, m_width, m_height,
                              SDL_WINDOW_SHOWN);
  if (!m_window) throw ExploreError(std::string("SDL could not open a window: ") + SDL_GetError());
}

SdlWindow::~SdlWindow() {
  if (m_audio) SDL_CloseAudioDevice(m_audio);
  if (m_window) SDL_DestroyWindow(m_window);
  SDL_Quit();
}

void SdlWindow::attachImGui() { m_imgui = ImGui_ImplSDL2_InitForSDLRenderer(m_window); }

void SdlWindow::newFrame() { ImGui_ImplSDL2_NewFrame(); }

void SdlWindow::detachImGui() {
  if (m_imgui) ImGui_ImplSDL2_Shutdown();
  m_imgui = false;
}

// Hands the window's events to ImGui (and its presses to the explorer); false when the window was closed.
// A key pressed and released between two frames would never be seen down by ImGui (its SDL backend keeps
// short mouse clicks, not short key taps): such a release is held back to the next frame.
bool SdlWindow::pump(Explorer& explorer) {
  SDL_Event e;
  bool open = true;
  std::vector<SDL_Scancode> keys;
  for (const SDL_Event& d : m_deferred) ImGui_ImplSDL2_ProcessEvent(&d);
  m_deferred.clear();
  while (SDL_PollEvent(&e)) {
    // Where the button went down (ImGui's SDL backend only polls the position).
    if (e.type == SDL_MOUSEBUTTONDOWN) explorer.notePress(static_cast<float>(e.button.x), static_cast<float>(e.button.y));
    if (e.type == SDL_KEYDOWN) keys.push_back(e.key.keysym.scancode);
    if (e.type == SDL_KEYUP && std::find(keys.begin(), keys.end(), e.key.keysym.scancode) != keys.end()) {
      m_deferred.push_back(e);
      continue;
    }
    ImGui_ImplSDL2_ProcessEvent(&e);
    if (e.type == SDL_QUIT) open = false;
    if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_CLOSE) open = false;
  }
  return open;
}

void SdlWindow::present(const std::vector<std::uint8_t>& rgba) {
  SDL_Surface* surface = SDL_GetWindowSurface(m_window);
  if (!surface) return;
  // A window manager may have resized the window: copy what fits.
  SDL_ConvertPixels(std::min(m_width, surface->w), std::min(m_height, surface->h), SDL_PIXELFORMAT_RGBA32, rgba.data(),
                    4 * m_width, surface->format->format, surface->pixels, surface->pitch);
  SDL_UpdateWindowSurface(m_window);
}

bool SdlWindow::play(const std::vector<float>& samples, std::string& why) {
  if (!m_audio) {
    if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0) {
      why = std::string("no audio: ") + SDL_GetError();
      return false;
    }
    SDL_AudioSpec want{};
    want.freq = sound::kSampleRate;
    want.format = AUDIO_F32SYS;
    want.channels = 1;
    want.samples = 1024;
    m_audio = SDL_OpenAudioDevice(nullptr, 0, &want, nullptr, 0);
    if (!m_audio) {
      why = std::string("no audio device: ") + SDL_GetError();
      return false;
    }
  }
  SDL_ClearQueuedAudio(m_audio);
  SDL_QueueAudio(m_audio, samples.data(), static_cast<Uint32>(samples.size() * sizeof(float)));
  SDL_PauseAudioDevice(m_audio, 0);
  return true;
}

}  // namespace booming::ui::explore
