#pragma once
// What a database recorded, for tests that stop, kill and resume studies.

#include <map>
#include <string>

#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator::testing {

/// run_id -> "finished Vavg" of every recorded run: a run recorded again changes its time.
inline std::map<std::string, std::string> done_runs(const std::string& db) {
  Store store(db, Store::Access::read_only);
  std::map<std::string, std::string> runs;
  for (const auto& row :
       store
           .query("SELECT r.run_id, r.finished || ' ' || x.Vavg FROM runs r JOIN results x "
                  "ON x.run_id = r.run_id")
           .rows)
    runs[*row[0]] = *row[1];
  return runs;
}

}  // namespace sweep::orchestrator::testing
