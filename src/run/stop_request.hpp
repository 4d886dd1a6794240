#pragma once
// A stop asked for by a signal: SIGTERM, SIGINT (Ctrl-C) or SIGHUP. The handler only records the signal (an
// async-signal-safe flag) and says so on stderr; the runner polls stopSignal() between chunks of steps, and
// where it finds one set finishes that chunk, writes a checkpoint, closes its files and throws Stopped. A
// second signal ends the process at once (by that signal: exit status 128 + its number), whatever it is doing.
// Nothing in the engine core sees this.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace booming::run {

// Installs the handlers for SIGTERM, SIGINT and SIGHUP (for the commands that run a simulation). Idempotent.
void catchStopSignals();
// The signal that asked to stop, or 0 (always 0 before catchStopSignals()).
int stopSignal();
// "SIGTERM", "SIGINT", "SIGHUP".
std::string signalName(int signal);
// The exit code of a process stopped by `signal`: 128 + its number (SIGHUP 129, SIGINT 130, SIGTERM 143).
int stopExitCode(int signal);

// A run stopped by a signal after its checkpoint was written: what was saved and the command that goes on
// from it (the message joins them); the CLI prints it and exits with stopExitCode(signal).
struct Stopped : std::runtime_error {
  Stopped(int signalNumber, const std::string& savedWhat, const std::string& resumeWith)
      : std::runtime_error(resumeWith.empty() ? savedWhat : savedWhat + ". Continue with: " + resumeWith),
        signal(signalNumber),
        saved(savedWhat),
        resume(resumeWith) {}
  int signal;
  std::string saved;
  std::string resume;
};

}  // namespace booming::run
