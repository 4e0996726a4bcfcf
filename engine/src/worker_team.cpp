#include "worker_team.hpp"

#include <algorithm>
#include <utility>

namespace sweep::engine {
namespace {

// Spins up to a few microseconds for `value` to leave `old`, then sleeps until it does.
void await_change(const std::atomic<std::uint32_t>& value, std::uint32_t old) {
  for (int spin = 0; spin < 4000; ++spin) {
    if (value.load(std::memory_order_acquire) != old) return;
    __builtin_ia32_pause();
  }
  while (value.load(std::memory_order_acquire) == old) value.wait(old, std::memory_order_acquire);
}

// Thrown in the chunks that leave a run because another one threw.
struct RunAbandoned {};

}  // namespace

WorkerTeam::WorkerTeam(int threads) : rounds_(static_cast<std::size_t>(std::max(threads, 1))) {
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this, k] { work(k); });
}

WorkerTeam::~WorkerTeam() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_acq_rel);
  generation_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void WorkerTeam::run_chunk(int index) {
  const std::size_t parts = static_cast<std::size_t>(size());
  const std::size_t begin = n_ * static_cast<std::size_t>(index) / parts;
  const std::size_t end = n_ * static_cast<std::size_t>(index + 1) / parts;
  try {
    (*body_)(index, begin, end);
  } catch (const RunAbandoned&) {
    fail(index, nullptr);
  } catch (...) {
    fail(index, std::current_exception());
  }
}

// Keeps the run's first exception, then lets every chunk waiting for this one in
// largest_of_all go on: its rounds jump far ahead (and wake the waiters), and they see
// failed_ and leave as well.
void WorkerTeam::fail(int index, std::exception_ptr error) {
  if (error) {
    std::lock_guard lock(failure_mutex_);
    if (!failure_) failure_ = std::move(error);
  }
  failed_.store(true, std::memory_order_release);
  Round& own = rounds_[static_cast<std::size_t>(index)];
  own.passed.fetch_add(std::uint32_t{1} << 30, std::memory_order_acq_rel);
  own.passed.notify_all();
}

void WorkerTeam::run(std::size_t n,
                     const std::function<void(int, std::size_t, std::size_t)>& body) {
  if (workers_.empty()) {
    body(0, 0, n);
    return;
  }
  body_ = &body;
  n_ = n;
  pending_.store(static_cast<std::uint32_t>(workers_.size()), std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_acq_rel);
  generation_.notify_all();
  run_chunk(0);
  for (std::uint32_t left = pending_.load(std::memory_order_acquire); left > 0;
       left = pending_.load(std::memory_order_acquire))
    await_change(pending_, left);
  if (!failed_.load(std::memory_order_acquire)) return;
  // Every chunk has ended: start the rounds afresh for the next run, and hand the error on.
  for (Round& round : rounds_) round.passed.store(0, std::memory_order_relaxed);
  failed_.store(false, std::memory_order_relaxed);
  std::exception_ptr error;
  {
    std::lock_guard lock(failure_mutex_);
    error = std::exchange(failure_, nullptr);
  }
  if (error) std::rethrow_exception(error);
}

double WorkerTeam::largest_of_all(int chunk, double value) {
  Round& own = rounds_[static_cast<std::size_t>(chunk)];
  const std::uint32_t round = own.passed.load(std::memory_order_relaxed) + 1;
  own.value[round & 1] = value;
  own.passed.store(round, std::memory_order_release);
  own.passed.notify_all();
  double largest = 0;
  for (Round& other : rounds_) {
    // Wrap-around safe: `other` has passed this round when it is not behind it.
    for (std::uint32_t seen = other.passed.load(std::memory_order_acquire);
         static_cast<std::int32_t>(seen - round) < 0;
         seen = other.passed.load(std::memory_order_acquire))
      await_change(other.passed, seen);
    if (failed_.load(std::memory_order_acquire)) throw RunAbandoned{};
    const double v = other.value[round & 1];
    largest = max_or_nan(largest, v);
  }
  return largest;
}

void WorkerTeam::work(int index) {
  std::uint32_t seen = 0;
  for (;;) {
    await_change(generation_, seen);
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    run_chunk(index);
    pending_.fetch_sub(1, std::memory_order_acq_rel);
    pending_.notify_one();
  }
}

}  // namespace sweep::engine
