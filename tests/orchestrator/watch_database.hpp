#pragma once
// Watching the database of a running `sweep` child: tests that stop a study at a chosen point
// poll what it has written, reading the database while the child writes it.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "child_process.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator::testing {

/// Polls `db` every `poll` until the single count `count_sql` reaches `at_least`; false if
/// the child `pid` ended first or five minutes passed (a hung child).
inline bool wait_for_count(pid_t pid, const std::string& db, const std::string& count_sql,
                           int at_least, std::chrono::milliseconds poll) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (still_running(pid) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(poll);
    if (!std::filesystem::exists(db)) continue;
    try {
      Store reader(db, Store::Access::read_only);
      if (std::stoi(*reader.query(count_sql).rows[0][0]) >= at_least) return true;
    } catch (const StoreError&) {
      // The schema may not be there yet in the first milliseconds.
    }
  }
  return false;
}

}  // namespace sweep::orchestrator::testing
