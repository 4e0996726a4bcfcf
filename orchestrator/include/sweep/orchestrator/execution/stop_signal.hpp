#pragma once
// Ctrl-C, SIGTERM and SIGHUP (a closed terminal or ssh session) ask `sweep run` to stop cleanly:
// in-flight runs write a checkpoint and return. The command owns a std::stop_source; while a
// StopSignalHandlers lives, a signal requests stop on it. The handler itself only writes a byte to
// a pipe (what a signal handler may do); a watcher thread reads it and calls request_stop(), so
// stop callbacks never run in signal context.

#include <csignal>
#include <stop_token>
#include <thread>

namespace sweep::orchestrator {

/// While alive, SIGINT, SIGTERM and SIGHUP request stop on `source`; a second signal ends the
/// process at once (exit code 130). The previous handlers come back on destruction. One
/// instance at a time.
class StopSignalHandlers {
 public:
  explicit StopSignalHandlers(std::stop_source source);
  ~StopSignalHandlers();
  StopSignalHandlers(const StopSignalHandlers&) = delete;
  StopSignalHandlers& operator=(const StopSignalHandlers&) = delete;

 private:
  std::stop_source source_;
  int pipe_[2] = {-1, -1};
  std::thread watcher_;
  struct sigaction previous_int_ {
  }, previous_term_{}, previous_hup_{};
};

}  // namespace sweep::orchestrator
