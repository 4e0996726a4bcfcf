#include "sweep/orchestrator/stop_signal.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace sweep::orchestrator {
namespace {

std::atomic<int> stop_signals{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int) {
  if (stop_signals.fetch_add(1) > 0) _exit(130);
}

}  // namespace

StopSignalHandlers::StopSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

StopSignalHandlers::~StopSignalHandlers() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

bool stop_requested() {
  return stop_signals.load() > 0;
}
void request_stop() {
  stop_signals.fetch_add(1);
}
void clear_stop_request() {
  stop_signals.store(0);
}

}  // namespace sweep::orchestrator
