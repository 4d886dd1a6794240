#pragma once
// The explorer in a browser: an HTTP server (cpp-httplib) that serves a small page, the latest frame as JPEG
// (long-polled: /frame.jpg?after=N waits up to a second for a frame newer than N), the explorer's state
// (/state, JSON), the last sound asked for (/sound.wav), and takes the page's mouse and keyboard events
// (POST /input, a JSON array) into a RemoteInput. Bound to localhost unless told otherwise: it has no
// authentication.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ui/explore/remote_input.hpp"

namespace httplib {
class Server;
struct Request;
struct Response;
}

namespace booming::ui::explore {

class FrameServer {
 public:
  // Listens on bind:port (port 0: a free one). Throws ExploreError naming the address when it cannot.
  FrameServer(const std::string& bind, int port, int width, int height, RemoteInput& input);
  ~FrameServer();
  FrameServer(const FrameServer&) = delete;
  FrameServer& operator=(const FrameServer&) = delete;
  int port() const { return m_port; }
  // Whether a page asked for a frame within the last two seconds (frames are encoded only then).
  bool watched() const;
  void publishFrame(std::vector<std::uint8_t> jpeg);
  void publishState(std::string state);
  void publishSound(std::vector<std::uint8_t> wav);
  std::uint64_t framesServed() const;

 private:
  void answerFrame(const httplib::Request& req, httplib::Response& res);

  std::unique_ptr<httplib::Server> m_server;
  std::thread m_thread;
  int m_port = 0;
  int m_width, m_height;
  RemoteInput& m_input;
  mutable std::mutex m_mutex;
  std::condition_variable m_newFrame;
  std::vector<std::uint8_t> m_jpeg, m_wav;
  std::string m_state = "{}";
  std::uint64_t m_sequence = 0;
  std::uint64_t m_served = 0;
  static constexpr int kMaxWaiting = 12;  // long polls held at once (of the 16 workers)
  int m_waiting = 0;
  double m_lastAsked = -1e9;  // steady seconds
  bool m_stopping = false;
};

}  // namespace booming::ui::explore
