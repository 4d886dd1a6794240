// libFuzzer harness: arbitrary bytes sent as an HTTP request to the explorer's server (a real FrameServer on a
// loopback port, frames published every 5 ms so long polls end quickly). Every request is answered with a
// status line or closed (an incomplete request) within the time limit, and never with 500: a 500, a hang past
// 4 s, a crash or a sanitizer report is a bug.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "ui/explore/remote_input.hpp"
#include "ui/explore/frame_server.hpp"

namespace {

// Made once and never destroyed: its publisher thread runs until the process ends.
booming::ui::explore::RemoteInput* g_input = nullptr;
booming::ui::explore::FrameServer* g_server = nullptr;

void start() {
  g_input = new booming::ui::explore::RemoteInput;
  g_server = new booming::ui::explore::FrameServer("127.0.0.1", 0, 64, 36, *g_input);
  g_server->publishState("{\"frames\": 1}");
  g_server->publishSound(std::vector<std::uint8_t>(64, 1));
  std::thread([] {
    while (true) {
      g_server->publishFrame(std::vector<std::uint8_t>(256, 0xab));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }).detach();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (!g_server) start();
  if (size > 80000) return 0;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(g_server->port()));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Thousands of connections a second: the client resets its end when done (SO_LINGER 0 below), so that no
  // TIME_WAIT piles up and the loopback's ephemeral ports last; a connect refused for want of them is retried
  // on a new socket for up to 5 s, and only then is it a failure (the server not accepting), said with errno.
  // libFuzzer's timeout alarm (SIGALRM) interrupts blocking calls now and then (EINTR): those are retried too.
  int fd = -1;
  for (int tries = 1;; ++tries) {
    fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd >= 0 && connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0) break;
    const int error = errno;
    if (fd >= 0) close(fd);
    if ((error != EINTR && error != EADDRNOTAVAIL && error != EAGAIN && error != ECONNREFUSED) || tries >= 100) {
      std::fprintf(stderr, "fuzz_explore_server: connect to the server failed after %d tries: %s\n", tries,
                   std::strerror(error));
      std::abort();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const linger reset{1, 0};
  setsockopt(fd, SOL_SOCKET, SO_LINGER, &reset, sizeof reset);
  timeval limit{4, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
  std::size_t sent = 0;
  while (sent < size) {
    const ssize_t n = send(fd, data + sent, size - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the server closed early (an over-long request): fine
    sent += static_cast<std::size_t>(n);
  }
  shutdown(fd, SHUT_WR);
  std::string response;
  char buffer[4096];
  while (true) {
    const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) break;
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) __builtin_trap();  // no answer and no close within 4 s: a hang
      break;                                                          // reset by the server: closed
    }
    response.append(buffer, static_cast<std::size_t>(n));
  }
  close(fd);
  if (!response.empty() && response.rfind("HTTP/1.1 ", 0) != 0) __builtin_trap();  // not an HTTP answer
  // Every response in the stream (keep-alive answers several requests) is no 500.
  for (std::size_t at = response.find("HTTP/1.1 "); at != std::string::npos; at = response.find("HTTP/1.1 ", at + 1)) {
    if (response.compare(at + 9, 3, "500") == 0) __builtin_trap();
  }
  return 0;
}
