#include "ui/explore/frame_server.hpp"

#include "scene/assets.hpp"
#include "ui/explore/requests.hpp"
#include "ui/explore/explore.hpp"

#include <fmt/format.h>
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace booming::ui::explore {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The page (assets/explore/page.html, found as the shipped scenes are): the frame as an image the size of the
// frame, its pointer, wheel and key events posted back in batches, and the next frame long-polled as soon as
// one arrives. Read once, when the server starts, and served from memory.
std::string loadPage(int width, int height) {
  const std::filesystem::path path = scene::assetDirectory() / "explore" / "page.html";
  std::ifstream in(path, std::ios::binary);
  std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) page.clear();
  if (page.empty()) {
    throw ExploreError("the explorer's page " + path.string() + " could not be read (are the assets installed beside the binary?)");
  }
  const auto fill = [&page](const std::string& key, int value) {
    for (std::size_t at = page.find(key); at != std::string::npos; at = page.find(key, at)) {
      page.replace(at, key.size(), std::to_string(value));
    }
  };
  fill("@WIDTH@", width);
  fill("@HEIGHT@", height);
  return page;
}

}  // namespace

FrameServer::FrameServer(const std::string& bind, int port, int width, int height, RemoteInput& input)
    : m_server(std::make_unique<httplib::Server>()), m_width(width), m_height(height), m_input(input) {
  httplib::Server& s = *m_server;
  const std::string page = loadPage(width, height);
  s.Get("/", [page](const httplib::Request&, httplib::Response& res) { res.set_content(page, "text/html"); });
  s.Get("/frame.jpg", [this](const httplib::Request& req, httplib::Response& res) { answerFrame(req, res); });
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
    const InputParse parsed = parseInputEvents(req.body);
    if (!parsed.error.empty()) {
      res.status = 400;
      res.set_content(parsed.error + "\n", "text/plain");
      return;
    }
    for (const RemoteEvent& e : parsed.events) m_input.push(e);
    res.set_content("ok\n", "text/plain");
  });
  // Whatever else goes wrong in a handler is the server's fault, said as such (never a bare 500 page).
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr e) {
    std::string what = "unknown error";
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
    res.status = 500;
    res.set_content("internal error: " + what + "\n", "text/plain");
  });
  // Bounded work per client: 16 worker threads, bodies of at most 64 KiB, and clients that read or write
  // slower than 2 s per operation dropped, so that a slow or stalled reader cannot hold a worker.
  s.new_task_queue = [] { return new httplib::ThreadPool(16); };
  s.set_payload_max_length(kMaxInputBody);
  s.set_read_timeout(2, 0);
  s.set_write_timeout(2, 0);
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

// GET /frame.jpg?after=N: the newest frame once it is newer than N (waiting up to a second), else 204.
void FrameServer::answerFrame(const httplib::Request& req, httplib::Response& res) {
  std::uint64_t after = 0;
  if (req.has_param("after")) {
    const auto parsed = parseSequence(req.get_param_value("after"));
    if (!parsed) {
      res.status = 400;
      res.set_content("after= must be the decimal number of the last frame received (or absent)\n", "text/plain");
      return;
    }
    after = *parsed;
  }
  std::unique_lock lock(m_mutex);
  // Long polls are bounded: past kMaxWaiting at once, the next is told to come back shortly (the page waits
  // 100 ms), so that the workers stay free for the other requests.
  if (m_waiting >= kMaxWaiting) {
    res.status = 503;
    res.set_header("Retry-After", "1");
    res.set_content("too many frame requests waiting: retry shortly\n", "text/plain");
    return;
  }
  ++m_waiting;
  m_lastAsked = now();
  if (after > m_sequence) after = 0;  // a page left open across a restart of the explorer
  m_newFrame.wait_for(lock, std::chrono::seconds(1),
                      [&] { return m_stopping || (m_sequence > after && !m_jpeg.empty()); });
  --m_waiting;
  if (m_jpeg.empty() || m_sequence <= after) {
    res.status = 204;
    return;
  }
  ++m_served;
  res.set_header("X-Frame", std::to_string(m_sequence));
  res.set_header("Cache-Control", "no-store");
  res.set_content(reinterpret_cast<const char*>(m_jpeg.data()), m_jpeg.size(), "image/jpeg");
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

void FrameServer::publishState(std::string state) {
  const std::lock_guard lock(m_mutex);
  m_state = std::move(state);
}

void FrameServer::publishSound(std::vector<std::uint8_t> wav) {
  const std::lock_guard lock(m_mutex);
  m_wav = std::move(wav);
}

std::uint64_t FrameServer::framesServed() const {
  const std::lock_guard lock(m_mutex);
  return m_served;
}

}  // namespace booming::ui::explore
