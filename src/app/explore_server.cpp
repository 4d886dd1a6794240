#include "app/explore_server.hpp"

#include "app/explorer.hpp"

#include <fmt/format.h>
#include <httplib.h>

#include <chrono>
#include <regex>
#include <stdexcept>

namespace booming::app {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The page: the frame as an image the size of the frame, its pointer, wheel and key events posted back in
// batches, and the next frame long-polled as soon as one arrives.
constexpr const char* kPage = R"(<!doctype html>
<html><head><meta charset="utf-8"><title>booming explore</title>
<style>body{{background:#16181c;color:#ccc;font:13px sans-serif;margin:8px}}
img{{display:block;cursor:crosshair;outline:none;user-select:none}}a{{color:#9cf}}</style></head>
<body>
<img id="view" width="{0}" height="{1}" tabindex="0" draggable="false" alt="booming explore">
<div>frames received: <span id="frames">0</span> &middot; drag to orbit, right-drag to pan, wheel to zoom,
space to pause &middot; <a href="/sound.wav" target="_blank">the last sound asked for</a> &middot;
<a href="/state" target="_blank">state</a></div>
<script>
const W = {0}, H = {1};
const img = document.getElementById('view');
let seq = 0, frames = 0, queue = [], sending = false;
async function pull() {{
  for (;;) {{
    try {{
      const r = await fetch('/frame.jpg?after=' + seq, {{cache: 'no-store'}});
      if (r.status === 200) {{
        seq = Number(r.headers.get('X-Frame'));
        const url = URL.createObjectURL(await r.blob());
        img.onload = () => URL.revokeObjectURL(url);
        img.src = url;
        document.getElementById('frames').textContent = ++frames;
      }}
    }} catch (e) {{ await new Promise(done => setTimeout(done, 250)); }}
  }}
}}
function send(e) {{ queue.push(e); if (!sending) flush(); }}
async function flush() {{
  sending = true;
  while (queue.length) {{
    const batch = queue.splice(0);
    try {{ await fetch('/input', {{method: 'POST', body: JSON.stringify(batch)}}); }} catch (e) {{}}
  }}
  sending = false;
}}
function at(ev) {{
  const r = img.getBoundingClientRect();
  return {{type: 'move', x: (ev.clientX - r.left) * W / r.width, y: (ev.clientY - r.top) * H / r.height}};
}}
const button = b => b === 2 ? 1 : b === 1 ? 2 : 0;
img.addEventListener('pointermove', ev => send(at(ev)));
img.addEventListener('pointerdown', ev => {{
  img.setPointerCapture(ev.pointerId); img.focus(); send(at(ev)); send({{type: 'down', button: button(ev.button)}});
  ev.preventDefault();
}});
img.addEventListener('pointerup', ev => {{ send(at(ev)); send({{type: 'up', button: button(ev.button)}}); }});
img.addEventListener('wheel', ev => {{ send({{type: 'wheel', dy: ev.deltaY < 0 ? 1 : -1}}); ev.preventDefault(); }},
                     {{passive: false}});
img.addEventListener('contextmenu', ev => ev.preventDefault());
document.addEventListener('keydown', ev => {{ send({{type: 'key', code: ev.code}}); }});
pull();
</script></body></html>
)";

// The events of a POST /input body: [{"type":"move","x":1,"y":2}, {"type":"key","code":"Space"}, ...].
std::vector<RemoteEvent> parseEvents(const std::string& body) {
  static const std::regex object(R"(\{[^{}]*\})");
  static const std::regex field(R"re("(\w+)"\s*:\s*("([^"]*)"|-?[0-9.eE+-]+))re");
  std::vector<RemoteEvent> events;
  for (auto o = std::sregex_iterator(body.begin(), body.end(), object); o != std::sregex_iterator(); ++o) {
    const std::string text = o->str();
    std::string type, code;
    double x = 0.0, y = 0.0, dy = 0.0;
    int button = 0;
    for (auto f = std::sregex_iterator(text.begin(), text.end(), field); f != std::sregex_iterator(); ++f) {
      const std::string key = (*f)[1];
      const bool quoted = (*f)[3].matched;
      const std::string value = quoted ? (*f)[3].str() : (*f)[2].str();
      if (key == "type") type = value;
      else if (key == "code") code = value;
      else if (!quoted && key == "x") x = std::stod(value);
      else if (!quoted && key == "y") y = std::stod(value);
      else if (!quoted && key == "dy") dy = std::stod(value);
      else if (!quoted && key == "button") button = std::stoi(value);
    }
    RemoteEvent e;
    if (type == "move") {
      e.kind = RemoteEvent::Kind::Move;
      e.x = static_cast<float>(x);
      e.y = static_cast<float>(y);
    } else if (type == "down" || type == "up") {
      e.kind = type == "down" ? RemoteEvent::Kind::Down : RemoteEvent::Kind::Up;
      e.button = button;
    } else if (type == "wheel") {
      e.kind = RemoteEvent::Kind::Wheel;
      e.wheel = static_cast<float>(dy);
    } else if (type == "key") {
      e.kind = RemoteEvent::Kind::Key;
      e.scancode = scancodeOf(code);
      if (e.scancode == 0) continue;
    } else {
      continue;
    }
    events.push_back(e);
  }
  return events;
}

}  // namespace

FrameServer::FrameServer(const std::string& bind, int port, int width, int height, RemoteInput& input)
    : m_server(std::make_unique<httplib::Server>()), m_width(width), m_height(height), m_input(input) {
  httplib::Server& s = *m_server;
  const std::string page = fmt::format(fmt::runtime(kPage), width, height);
  s.Get("/", [page](const httplib::Request&, httplib::Response& res) { res.set_content(page, "text/html"); });
  s.Get("/frame.jpg", [this](const httplib::Request& req, httplib::Response& res) {
    std::uint64_t after = req.has_param("after") ? std::stoull(req.get_param_value("after")) : 0;
    std::unique_lock lock(m_mutex);
    m_lastAsked = now();
    if (after > m_sequence) after = 0;  // a page left open across a restart of the explorer
    m_newFrame.wait_for(lock, std::chrono::seconds(1),
                        [&] { return m_stopping || (m_sequence > after && !m_jpeg.empty()); });
    if (m_jpeg.empty() || m_sequence <= after) {
      res.status = 204;
      return;
    }
    ++m_served;
    res.set_header("X-Frame", std::to_string(m_sequence));
    res.set_header("Cache-Control", "no-store");
    res.set_content(reinterpret_cast<const char*>(m_jpeg.data()), m_jpeg.size(), "image/jpeg");
  });
  s.Get("/state", [this](const httplib::Request&, httplib::Response& res) {
    const std::lock_guard lock(m_mutex);
    res.set_header("Cache-Control", "no-store");
    res.set_content(m_state, "application/json");
  });
  s.Get("/sound.wav", [this](const httplib::Request&, httplib::Response& res) {
    const std::lock_guard lock(m_mutex);
    if (m_wav.empty()) {
      res.status = 404;
      res.set_content("no sound yet: press Listen in the explorer's controls\n", "text/plain");
      return;
    }
    res.set_content(reinterpret_cast<const char*>(m_wav.data()), m_wav.size(), "audio/wav");
  });
  s.Post("/input", [this](const httplib::Request& req, httplib::Response& res) {
    for (const RemoteEvent& e : parseEvents(req.body)) m_input.push(e);
    res.set_content("ok\n", "text/plain");
  });
  if (port == 0) {
    m_port = s.bind_to_any_port(bind);
  } else {
    m_port = s.bind_to_port(bind, port) ? port : -1;
  }
  if (m_port <= 0) {
    throw ExploreError(fmt::format("cannot listen on {}:{} (in use, or not an address of this machine): "
                                         "choose another --serve PORT (0: any free port) or --bind",
                                         bind, port));
  }
  s.set_keep_alive_timeout(1);
  m_thread = std::thread([this] { m_server->listen_after_bind(); });
  // stop() does nothing before the server runs: wait until it does, so that the destructor can stop it.
  while (!m_server->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

FrameServer::~FrameServer() {
  {
    const std::lock_guard lock(m_mutex);
    m_stopping = true;
  }
  m_newFrame.notify_all();  // the long polls end (204)
  m_server->stop();
  if (m_thread.joinable()) m_thread.join();
}

bool FrameServer::watched() const {
  const std::lock_guard lock(m_mutex);
  return now() - m_lastAsked < 2.0;
}

void FrameServer::publishFrame(std::vector<std::uint8_t> jpeg) {
  {
    const std::lock_guard lock(m_mutex);
    m_jpeg = std::move(jpeg);
    ++m_sequence;
  }
  m_newFrame.notify_all();
}

void FrameServer::publishState(std::string json) {
  const std::lock_guard lock(m_mutex);
  m_state = std::move(json);
}

void FrameServer::publishSound(std::vector<std::uint8_t> wav) {
  const std::lock_guard lock(m_mutex);
  m_wav = std::move(wav);
}

std::uint64_t FrameServer::framesServed() const {
  const std::lock_guard lock(m_mutex);
  return m_served;
}

}  // namespace booming::app
