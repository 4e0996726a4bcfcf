#include "sweep/orchestrator/execution/stop_signal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>

namespace sweep::orchestrator {
namespace {

// All a signal handler can reach: how many signals came, and where to write.
std::atomic<int> stop_signals{0};
std::atomic<int> wake_fd{-1};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler needs lock-free atomics");

constexpr char kStop = 's', kQuit = 'q';

extern "C" void on_stop_signal(int) {
  if (stop_signals.fetch_add(1) > 0) _exit(130);
  const int saved_errno = errno;
  if (const int fd = wake_fd.load(); fd >= 0) {
    [[maybe_unused]] const ssize_t written = ::write(fd, &kStop, 1);
  }
  errno = saved_errno;
}

}  // namespace

StopSignalHandlers::StopSignalHandlers(std::stop_source source) : source_(std::move(source)) {
  if (::pipe2(pipe_, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create the stop-signal pipe: ") +
                             std::strerror(errno));
  watcher_ = std::thread([this] {
    char byte = 0;
    for (;;) {
      const ssize_t n = ::read(pipe_[0], &byte, 1);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0 || byte == kQuit) return;
      source_.request_stop();
    }
  });
  stop_signals.store(0);
  wake_fd.store(pipe_[1]);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
  sigaction(SIGHUP, &action, &previous_hup_);
}

StopSignalHandlers::~StopSignalHandlers() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
  sigaction(SIGHUP, &previous_hup_, nullptr);
  wake_fd.store(-1);
  while (::write(pipe_[1], &kQuit, 1) < 0 && errno == EINTR) {
  }
  watcher_.join();
  ::close(pipe_[0]);
  ::close(pipe_[1]);
}

}  // namespace sweep::orchestrator
