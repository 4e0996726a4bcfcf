// `mpirun -np 3 sweep run` end to end (as CI runs it: as root, oversubscribed on 2 cores):
// the same run ids and bit-identical stored results as the thread pool; a worker rank
// killed with -9 mid-study, then the same command again, completes the study with nothing
// lost or recorded twice; SIGTERM to every rank (Slurm's --signal) checkpoints the runs in
// flight and rank 0 exits 130. Skipped in a
// build without MPI, where `sweep run` under a launcher says how to get it instead.

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "child_process.hpp"
#include "recorded_runs.hpp"
#include "scratch_dir.hpp"
#include "sweep/orchestrator/store/sqlite_connection.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {
namespace {

using testing::Finished;
using testing::ScratchDir;
using testing::slurp;
using testing::still_running;
using testing::wait_for;

// Starts `program ARGS...` in its own process group: nothing here signals the test runner.
pid_t spawn_in_group(const ScratchDir& dir, const std::vector<std::string>& command) {
  return testing::spawn_command(dir, command, {0, true});
}
namespace fs = std::filesystem;

const std::string kMpiexec = SWEEP_MPIEXEC;  // "" when built without MPI

// Hysteresis loops at two sizes, runs chained along Cv (each starts from the previous
// one's final state), the default crowd_interval (the state carries v_c). Runs long enough
// (the study ~1.7 s on two cores) that a kill or SIGTERM after a few runs catches it in
// flight: with 8 s windows a faster engine ended it first (0.5 s).
const char* kStudy = R"({
  "name": "mpi", "kind": "hysteresis",
  "model": {"R_over_d": 4},
  "run": {"steady_state": false, "equilibration_time": 2, "measurement_time": 40},
  "output": {"final_states": true},
  "R_over_d": [4, 5],
  "Cv": {"from": 0.5, "to": 2, "step": 0.5}
})";
constexpr int kRuns = 16;

std::vector<std::string> mpirun(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> command = {kMpiexec, "--allow-run-as-root", "--oversubscribe",
                                      "-np",    std::to_string(ranks), SWEEP_BINARY};
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

std::vector<std::string> sweep_alone(const std::vector<std::string>& args) {
  std::vector<std::string> command = {SWEEP_BINARY};
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

std::vector<std::string> columns_of(SqliteConnection& db, const std::string& table) {
  std::vector<std::string> columns;
  SqliteStatement q = db.prepare("SELECT name FROM pragma_table_info('" + table + "')");
  while (q.step()) columns.push_back(q.column_text(0));
  return columns;
}

long scalar(SqliteConnection& db, const std::string& sql) {
  SqliteStatement q = db.prepare(sql);
  return q.step() ? q.column_int(0) : -1;
}

// Every table a run writes, compared row for row and value for value (SQLite compares
// REALs exactly, blobs byte for byte) between two databases; what differs between two
// sessions by nature (times, wall time, threads) is left out. Returns what differs.
std::string compare_databases(const std::string& a, const std::string& b) {
  SqliteConnection db(a, SQLITE_OPEN_READONLY);
  db.execute("ATTACH DATABASE '" + b + "' AS other");
  const std::set<std::string> volatile_columns = {"created", "started", "finished", "wall_s",
                                                  "threads", "updated", "written"};
  std::string differences;
  for (const std::string table : {"runs", "study_runs", "results", "samples", "profiles",
                                  "histograms", "msd", "final_states", "probes", "checkpoints"}) {
    std::string list;
    for (const std::string& c : columns_of(db, table))
      if (!volatile_columns.count(c)) list += (list.empty() ? "" : ", ") + c;
    const auto rows_only_in = [&](const std::string& x, const std::string& y) {
      return scalar(db, "SELECT COUNT(*) FROM (SELECT " + list + " FROM " + x + "." + table +
                            " EXCEPT SELECT " + list + " FROM " + y + "." + table + ")");
    };
    const long only_a = rows_only_in("main", "other"), only_b = rows_only_in("other", "main");
    const long rows_a = scalar(db, "SELECT COUNT(*) FROM main." + table);
    const long rows_b = scalar(db, "SELECT COUNT(*) FROM other." + table);
    if (only_a || only_b || rows_a != rows_b)
      differences += table + ": " + std::to_string(only_a) + " rows only in " + a + ", " +
                     std::to_string(only_b) + " only in " + b + " (" + std::to_string(rows_a) +
                     " vs " + std::to_string(rows_b) + " rows)\n";
  }
  return differences;
}

using testing::done_runs;

// Waits until the study in `db` has `results` runs recorded and at least `checkpoints`
// checkpoints stored, or `pid` has ended.
bool wait_for_progress(pid_t pid, const std::string& db, int results, int checkpoints) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(5);  // hung
  while (still_running(pid) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!fs::exists(db)) continue;
    try {
      Store reader(db, Store::Access::read_only);
      const QueryTable t =
          reader.query("SELECT (SELECT COUNT(*) FROM results), (SELECT COUNT(*) FROM checkpoints)");
      if (std::stoi(*t.rows[0][0]) >= results && std::stoi(*t.rows[0][1]) >= checkpoints)
        return true;
    } catch (const StoreError&) {
      // The schema may not be there yet in the first milliseconds.
    }
  }
  return false;
}

// The pid of MPI rank `rank` among the children of mpirun `launcher`.
pid_t rank_pid(pid_t launcher, int rank) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string pid, comm, state;
    long ppid = 0;
    stat >> pid >> comm >> state >> ppid;
    if (ppid != launcher) continue;
    const std::string environ = slurp((entry.path() / "environ").string());
    std::size_t at = 0;
    while (at < environ.size()) {
      const std::size_t end = environ.find('\0', at);
      if (environ.compare(at, end - at, wanted) == 0) return std::stoi(name);
      at = end == std::string::npos ? environ.size() : end + 1;
    }
  }
  return -1;
}

class MpiRun : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kMpiexec.empty()) GTEST_SKIP() << "built without MPI";
    study_ = dir_.write("mpi.json", kStudy);
  }
  // The thread pool's database of the study, the reference.
  std::string thread_pool_db() {
    const std::string db = dir_.file("pool.db");
    const Finished f = wait_for(
        dir_, spawn_in_group(dir_, sweep_alone({"run", study_, "--db", db, "--jobs", "2"})));
    EXPECT_EQ(f.code, 0) << f.err;
    return db;
  }

  ScratchDir dir_;
  std::string study_;
};

TEST_F(MpiRun, ThreeRanksGiveTheThreadPoolsRunIdsAndBitIdenticalResults) {
  const std::string pool = thread_pool_db();
  const std::string db = dir_.file("mpi.db");
  const Finished f = wait_for(
      dir_, spawn_in_group(
                dir_, mpirun(3, {"run", study_, "--db", db, "--checkpoint-interval", "0.05"})));
  ASSERT_EQ(f.code, 0) << f.out << f.err;
  EXPECT_NE(f.out.find("2 MPI worker ranks x 1 thread per run"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("mpi: " + std::to_string(kRuns) + " runs on 2 worker ranks"),
            std::string::npos)
      << f.out;
  {
    SqliteConnection check(db, SQLITE_OPEN_READONLY);
    EXPECT_EQ(scalar(check, "SELECT COUNT(*) FROM results"), kRuns);
    EXPECT_EQ(scalar(check, "SELECT COUNT(*) FROM final_states"), kRuns);
    EXPECT_GT(scalar(check, "SELECT COUNT(*) FROM samples"), kRuns);
  }
  EXPECT_EQ(compare_databases(pool, db), "");
}

TEST_F(MpiRun, KillNineOfAWorkerRankThenTheSameCommandLosesNothingAndRepeatsNothing) {
  const std::string db = dir_.file("mpi.db");
  const std::vector<std::string> command =
      mpirun(3, {"run", study_, "--db", db, "--checkpoint-interval", "0.05"});
  const pid_t launcher = spawn_in_group(dir_, command);
  // Some runs recorded, and a checkpoint a worker streamed stored by rank 0.
  ASSERT_TRUE(wait_for_progress(launcher, db, 3, 1)) << "the study ended before the kill";
  {  // `sweep status` reads the database while rank 0 writes it
    ScratchDir other;
    const Finished status =
        wait_for(other, spawn_in_group(other, sweep_alone({"status", "--db", db})));
    EXPECT_EQ(status.code, 0) << status.err;
    if (still_running(launcher)) {  // it was running all along
      EXPECT_NE(status.out.find("a `sweep run` is writing to it now"), std::string::npos)
          << status.out;
    }
  }
  const pid_t worker = rank_pid(launcher, 1);
  ASSERT_GT(worker, 0);
  kill(worker, SIGKILL);
  const Finished killed = wait_for(dir_, launcher);
  EXPECT_NE(killed.code, 0);

  const std::map<std::string, std::string> before = done_runs(db);
  ASSERT_LT(before.size(), static_cast<std::size_t>(kRuns));
  {
    Store store(db, Store::Access::read_only);
    EXPECT_EQ(store.integrity_check(), "ok");
  }

  const Finished resumed = wait_for(dir_, spawn_in_group(dir_, command));
  ASSERT_EQ(resumed.code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(before.size()) + " were already done"),
            std::string::npos)
      << resumed.out;
  EXPECT_NE(resumed.out.find(std::to_string(kRuns - before.size()) + " runs executed"),
            std::string::npos)
      << resumed.out;
  const std::map<std::string, std::string> after = done_runs(db);
  EXPECT_EQ(after.size(), static_cast<std::size_t>(kRuns));
  for (const auto& [id, finished_and_V] : before)
    EXPECT_EQ(after.at(id), finished_and_V) << "run " << id << " was recorded again";
  // Nothing lost: the whole database as the thread pool writes it in one go.
  EXPECT_EQ(compare_databases(thread_pool_db(), db), "");
}

TEST_F(MpiRun, SigtermToEveryRankCheckpointsTheRunsInFlightAndRankZeroExits130) {
  const std::string db = dir_.file("mpi.db");
  // Checkpoints only on the signal: the interval is far longer than the study.
  const std::vector<std::string> command =
      mpirun(3, {"run", study_, "--db", db, "--checkpoint-interval", "3600"});
  const pid_t launcher = spawn_in_group(dir_, command);
  ASSERT_TRUE(wait_for_progress(launcher, db, 2, 0)) << "the study ended before the signal";
  // As Slurm's --signal does: every task gets SIGTERM.
  for (int rank = 0; rank < 3; ++rank) {
    const pid_t pid = rank_pid(launcher, rank);
    ASSERT_GT(pid, 0) << "rank " << rank;
    kill(pid, SIGTERM);
  }
  const Finished stopped = wait_for(dir_, launcher);
  EXPECT_EQ(stopped.code, 130) << stopped.out << stopped.err;  // rank 0's, through mpirun
  EXPECT_NE(stopped.err.find("runs checkpointed"), std::string::npos) << stopped.err;
  {
    SqliteConnection check(db, SQLITE_OPEN_READONLY);
    EXPECT_LT(scalar(check, "SELECT COUNT(*) FROM results"), kRuns);
    EXPECT_GE(scalar(check, "SELECT COUNT(*) FROM checkpoints"), 1) << "nothing checkpointed";
  }
  const Finished resumed = wait_for(dir_, spawn_in_group(dir_, command));
  ASSERT_EQ(resumed.code, 0) << resumed.out << resumed.err;
  EXPECT_EQ(compare_databases(thread_pool_db(), db), "");
}

TEST(MpiUnavailable, UnderALauncherABuildWithoutMpiSaysHowToGetItAndExitsTwo) {
  if (!kMpiexec.empty()) GTEST_SKIP() << "built with MPI";
  ScratchDir dir;
  const std::string db = dir.file("x.db");
  setenv("OMPI_COMM_WORLD_SIZE", "2", 1);  // what mpirun sets
  const pid_t pid =
      spawn_in_group(dir, sweep_alone({"run", dir.write("s.json", kStudy), "--db", db}));
  unsetenv("OMPI_COMM_WORLD_SIZE");
  const Finished f = wait_for(dir, pid);
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("built without MPI"), std::string::npos) << f.err;
  EXPECT_NE(f.err.find("apt-get install libopenmpi-dev openmpi-bin"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(db));
}

}  // namespace
}  // namespace sweep::orchestrator
