#include "run/stop_request.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace booming::run {

namespace {

// The one piece of state a signal handler may touch: lock-free, so that storing into it is async-signal-safe.
std::atomic<int> g_stopSignal{0};
static_assert(std::atomic<int>::is_always_lock_free);

void say(const char* text) {
  // write(2) is async-signal-safe; a failure (a closed terminal) is nothing to act on.
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

extern "C" void onStopSignal(int signal) {
  int none = 0;
  if (!g_stopSignal.compare_exchange_strong(none, signal)) {
    say("\nbooming: a second signal: stopping at once (the files hold what the last checkpoint saved)\n");
    std::signal(signal, SIG_DFL);  // async-signal-safe; the raised signal is delivered once the handler returns
    std::raise(signal);
    return;
  }
  say(signal == SIGINT    ? "\nbooming: SIGINT: finishing the step, then writing a checkpoint (a second signal stops at once)\n"
      : signal == SIGHUP  ? "\nbooming: SIGHUP: finishing the step, then writing a checkpoint (a second signal stops at once)\n"
                          : "\nbooming: SIGTERM: finishing the step, then writing a checkpoint (a second signal stops at once)\n");
}

}  // namespace

void catchStopSignals() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // reads and writes in progress continue; the runner polls between chunks
  for (const int signal : {SIGTERM, SIGINT, SIGHUP}) sigaction(signal, &action, nullptr);
}

int stopSignal() { return g_stopSignal.load(std::memory_order_relaxed); }

std::string signalName(int signal) {
  switch (signal) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signal);
  }
}

int stopExitCode(int signal) { return 128 + signal; }

}  // namespace booming::run
