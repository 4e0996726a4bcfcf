#include "worker_team.hpp"

namespace sweep::engine {

WorkerTeam::WorkerTeam(int threads) {
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this, k] { work(k); });
}

WorkerTeam::~WorkerTeam() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void WorkerTeam::run_chunk(int index) {
  const std::size_t parts = static_cast<std::size_t>(size());
  const std::size_t begin = n_ * index / parts;
  const std::size_t end = n_ * (index + 1) / parts;
  (*body_)(index, begin, end);
}

void WorkerTeam::run(std::size_t n,
                     const std::function<void(int, std::size_t, std::size_t)>& body) {
  if (workers_.empty()) {
    body(0, 0, n);
    return;
  }
  body_ = &body;
  n_ = n;
  pending_.store(static_cast<int>(workers_.size()));
  {
    std::lock_guard lock(mutex_);
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  run_chunk(0);
  while (pending_.load(std::memory_order_acquire) > 0) std::this_thread::yield();
}

void WorkerTeam::work(int index) {
  unsigned long seen = 0;
  for (;;) {
    // Spin a little: steps follow each other within microseconds.
    for (int spin = 0; spin < 20000 && generation_.load(std::memory_order_acquire) == seen;
         ++spin)
      std::this_thread::yield();
    if (generation_.load(std::memory_order_acquire) == seen) {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load() != seen; });
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_) return;
    run_chunk(index);
    pending_.fetch_sub(1, std::memory_order_release);
  }
}

}  // namespace sweep::engine
