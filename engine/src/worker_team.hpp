#pragma once
// A fixed team of threads that runs one function over [0, n) in equal contiguous chunks,
// and lets the chunks of one run agree on a value (largest_of_all) without returning to
// the caller. A run lasts one force evaluation or a stretch of steps between refreshes, so
// hand-off must be cheap: threads spin briefly on an atomic counter, then sleep on it
// (futex), so that an idle team costs no CPU on a busy machine.

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sweep::engine {

/// The larger of a and b, or NaN if either is: the reduction of largest_of_all (a NaN must
/// reach the caller's checks).
inline double max_or_nan(double a, double b) {
  return b > a || b != b ? b : a;
}

class WorkerTeam {
 public:
  explicit WorkerTeam(int threads);
  ~WorkerTeam();
  WorkerTeam(const WorkerTeam&) = delete;
  WorkerTeam& operator=(const WorkerTeam&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls body(chunk, begin, end) for size() chunks of [0, n); the caller runs chunk 0.
  /// Returns when every chunk is done. An exception thrown by a chunk (on any thread) is
  /// rethrown here, the first one, after every chunk has ended: the others leave at their
  /// next largest_of_all (or finish their share), none is left waiting, no exception leaves
  /// a worker thread, and the team takes the next run() as a new one.
  void run(std::size_t n, const std::function<void(int, std::size_t, std::size_t)>& body);

  /// Inside run(), called by every chunk alike: waits until each has passed `value` in this
  /// round and returns the largest of them and 0 (NaN if any is NaN), the same on every
  /// thread. Only the threads meet: no hand-off through the caller. Once a chunk of the run
  /// has thrown, the others leave here by an exception of the team's own (run() drops it).
  double largest_of_all(int chunk, double value);

 private:
  void work(int index);
  void run_chunk(int index);
  void fail(int index, std::exception_ptr error);

  // One cache line per thread: the rounds of largest_of_all it has passed and its values
  // (by the round's parity: a thread is at most one round ahead of the slowest).
  struct alignas(64) Round {
    std::atomic<std::uint32_t> passed{0};
    double value[2] = {0, 0};
  };

  std::vector<Round> rounds_;
  std::vector<std::thread> workers_;
  const std::function<void(int, std::size_t, std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0;
  std::atomic<std::uint32_t> generation_{0};
  std::atomic<std::uint32_t> pending_{0};
  std::atomic<bool> stop_{false};
  // The run's first exception (set under failure_mutex_), and whether any chunk threw.
  std::mutex failure_mutex_;
  std::exception_ptr failure_;
  std::atomic<bool> failed_{false};
};

}  // namespace sweep::engine
