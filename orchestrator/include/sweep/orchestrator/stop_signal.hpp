#pragma once
// Ctrl-C and SIGTERM ask `sweep run` to stop cleanly: in-flight runs write a checkpoint and
// return. The request is the program's one global (a signal handler can reach nothing else).

#include <csignal>

namespace sweep::orchestrator {

/// While alive, SIGINT and SIGTERM request a stop; a second signal ends the process at
/// once (exit code 130). The previous handlers come back on destruction.
class StopSignalHandlers {
 public:
  StopSignalHandlers();
  ~StopSignalHandlers();
  StopSignalHandlers(const StopSignalHandlers&) = delete;
  StopSignalHandlers& operator=(const StopSignalHandlers&) = delete;

 private:
  struct sigaction previous_int_ {
  }, previous_term_{};
};

bool stop_requested();
void request_stop();
void clear_stop_request();

}  // namespace sweep::orchestrator
