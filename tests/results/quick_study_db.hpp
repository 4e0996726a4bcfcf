#pragma once
// A database made by real quick studies: the built `sweep run` on tests/results/tiny-*.json
// (R/d 4-5, density 3, 2 s windows; a 50-grain drum and a 76-grain dam, 0.3 s windows;
// about 8 s in all). Built once per build of `sweep`
// into the build folder and shared by every test process (ctest runs each test alone),
// under a file lock so that parallel tests wait for one builder.

#include <gtest/gtest.h>
#include <sys/file.h>

#include <filesystem>
#include <stdexcept>

#include "sweep_process.hpp"

namespace sweep::results::testing {

inline const std::vector<std::string>& quick_studies() {
  static const std::vector<std::string> names = {"tiny-hysteresis", "tiny-grid", "tiny-impulse",
                                                 "tiny-drum", "tiny-dam"};
  return names;
}

inline std::string quick_study_file(const std::string& name) {
  return std::string(SWEEP_RESULTS_TEST_DIR) + "/" + name + ".json";
}

/// Path of the database; throws if `sweep run` fails on a study.
inline std::string quick_study_db() {
  namespace fs = std::filesystem;
  const fs::path db = SWEEP_QUICK_DB_CACHE;
  const std::string lock_path = db.string() + ".lock";
  const int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0) throw std::runtime_error("cannot lock " + lock_path);
  struct Unlock {
    int fd;
    ~Unlock() { ::close(fd); }  // closing releases the lock
  } unlock{lock};

  // The stamp is written after the last study finished: a half-built database never counts.
  const fs::path stamp = db.string() + ".complete";
  bool fresh = fs::exists(stamp) && fs::last_write_time(stamp) > fs::last_write_time(SWEEP_BINARY);
  for (const std::string& name : quick_studies())
    fresh = fresh && fs::last_write_time(stamp) > fs::last_write_time(quick_study_file(name));
  if (fresh) return db.string();

  fs::remove(stamp);
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db.string() + suffix);
  ScratchDir logs;
  for (const std::string& name : quick_studies()) {
    const Finished f =
        run_sweep(logs, {"run", quick_study_file(name), "--db", db.string(), "--jobs", "2"});
    if (f.code != 0)
      throw std::runtime_error("sweep run " + name + " exited " + std::to_string(f.code) + ": " +
                               f.err);
  }
  std::ofstream(stamp) << "built by the results tests\n";
  return db.string();
}

}  // namespace sweep::results::testing
