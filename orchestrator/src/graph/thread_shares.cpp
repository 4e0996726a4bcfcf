#include "sweep/orchestrator/graph/thread_shares.hpp"

#include <algorithm>

namespace sweep::orchestrator {
namespace {

int threads_held(const std::map<std::size_t, int>& held) {
  int used = 0;
  for (const auto& [run, threads] : held) used += threads;
  return used;
}

// Takes threads back one by one, from the widest run first, until every waiting run can
// have one or no run holds more than one.
void reclaim_threads(std::map<std::size_t, int>& held, std::size_t waiting, int& free) {
  while (static_cast<std::size_t>(free) < waiting) {
    auto widest = held.end();
    for (auto it = held.begin(); it != held.end(); ++it)
      if (it->second > 1 && (widest == held.end() || it->second > widest->second)) widest = it;
    if (widest == held.end()) return;
    --widest->second;
    ++free;
  }
}

void lend_idle_threads(std::map<std::size_t, int>& held, int& free) {
  while (free > 0 && !held.empty()) {
    auto narrowest = held.begin();
    for (auto it = held.begin(); it != held.end(); ++it)
      if (it->second < narrowest->second) narrowest = it;
    ++narrowest->second;
    --free;
  }
}

}  // namespace

std::vector<ThreadStart> share_threads(std::map<std::size_t, int>& held,
                                       const std::vector<std::size_t>& ready, int jobs,
                                       int threads_per_run) {
  std::vector<ThreadStart> starts;
  int free = jobs - threads_held(held);
  if (threads_per_run > 0) {  // whole runs' worth of free threads only
    const int n = std::min(static_cast<int>(ready.size()), free / threads_per_run);
    for (int k = 0; k < n; ++k)
      starts.push_back({ready[static_cast<std::size_t>(k)], threads_per_run});
    return starts;
  }
  reclaim_threads(held, ready.size(), free);
  if (ready.empty()) {
    lend_idle_threads(held, free);
    return starts;
  }
  const int n = std::min(static_cast<int>(ready.size()), free);
  for (int k = 0; k < n; ++k)
    starts.push_back({ready[static_cast<std::size_t>(k)], free / n + (k < free % n ? 1 : 0)});
  return starts;
}

}  // namespace sweep::orchestrator
