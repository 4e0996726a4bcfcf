// The store and the file readers under hostile input and damage: database
// paths, JSON out of range or nested too deep, a connection that only reads, checkpoints
// whose bytes changed, a damaged file refused for writing, failed runs' checkpoints; a
// worker rank's check of the task it was sent; duplicate keys, seeds and counts.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "scratch_dir.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/orchestrator/execution/dispatcher.hpp"
#include "sweep/orchestrator/execution/engine_run_executor.hpp"
#include "sweep/orchestrator/mpi/task_identity.hpp"
#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;
using testing::ScratchDir;
namespace fs = std::filesystem;

template <class Error, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(DatabasePath, EmptyMemoryAndUriNamesAreRefused) {
  for (const std::string path : {"", ":memory:", "file:x.db", "file:x.db?mode=memory"})
    EXPECT_NE(error_of<StoreError>([&] { check_database_path(path); }), "") << path;
  EXPECT_EQ(error_of<StoreError>([&] { check_database_path("results/new.db"); }), "");
  ScratchDir dir;
  EXPECT_NE(error_of<StoreError>([&] { check_database_path(dir.file("")); }).find("folder"),
            std::string::npos);
}

TEST(DatabasePath, SymlinksAndDotPathsResolveToOneFile) {
  ScratchDir dir;
  { Store store(dir.file("a.db"), Store::Access::read_write); }
  fs::create_directories(dir.file("sub"));
  fs::create_symlink(dir.file("a.db"), dir.file("sub/link.db"));
  const std::string real = resolved_database_path(dir.file("a.db"));
  EXPECT_EQ(resolved_database_path(dir.file("sub/link.db")), real);
  EXPECT_EQ(resolved_database_path(dir.file("sub/../a.db")), real);
  EXPECT_EQ(resolved_database_path(dir.file("./a.db")), real);
}

TEST(JsonInput, NumbersOutOfRangeNameTheirPath) {
  ScratchDir dir;
  const std::string file = dir.write("c.json", R"({"model": {"R_over_d": 4, "Cv": [1, 2e400]}})");
  const std::string message = error_of<ConfigError>([&] { read_json_file(file); });
  EXPECT_NE(message.find("c.json: /model/Cv/1"), std::string::npos) << message;
  EXPECT_NE(message.find("2e400"), std::string::npos) << message;
}

TEST(JsonInput, DeepNestingIsRefusedAsItOpens) {
  ScratchDir dir;
  const std::string file =
      dir.write("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_NE(error_of<ConfigError>([&] { read_json_file(file); }).find("nested deeper than 64"),
            std::string::npos);
  const std::string fine = dir.write("ok.json", std::string(60, '[') + std::string(60, ']'));
  EXPECT_NO_THROW(read_json_file(fine));
}

std::unique_ptr<Study> two_runs() {
  return parse_study(json::parse(R"({
    "name": "r", "kind": "hysteresis", "model": {"R_over_d": 4},
    "run": {"steady_state": false, "equilibration_time": 0.2, "measurement_time": 0.2,
            "sample_interval": 0.1},
    "R_over_d": [4], "Cv": [0.5, 1], "directions": ["forward"]})"),
                     "r.json");
}

// two_runs() registered in `store`: its run graph.
RunGraph register_two_runs(Store& store) {
  const auto study = two_runs();
  RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  return graph;
}

TEST(ReadOnlyStore, RefusesEveryWriteAndCreatesNoFile) {
  ScratchDir dir;
  const std::string db = dir.file("s.db");
  {
    Store writer(db, Store::Access::read_write);
    register_two_runs(writer);
  }
  Store reader(db, Store::Access::read_only);
  for (const std::string& sql :
       {"VACUUM INTO '" + dir.file("copy.db") + "'", "ATTACH '" + dir.file("att.db") + "' AS x",
        std::string("CREATE TABLE t (x)"), std::string("DELETE FROM runs"),
        std::string("PRAGMA user_version = 9"), std::string("PRAGMA journal_mode = DELETE")})
    EXPECT_NE(error_of<StoreError>([&] { reader.query(sql); }).find("readonly"), std::string::npos)
        << sql;
  EXPECT_FALSE(fs::exists(dir.file("copy.db")));
  EXPECT_FALSE(fs::exists(dir.file("att.db")));
  EXPECT_EQ(*reader.query("SELECT COUNT(*) FROM runs").rows[0][0], "2");
  EXPECT_EQ(reader.query("PRAGMA table_info(runs)").rows.empty(), false);
}

TEST(StoredCheckpoint, ChangedBytesAreDamageNotAResume) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const RunGraph graph = register_two_runs(store);
  const std::string id = graph.node(0).run_id;
  store.save_checkpoint(id, {1, 2, 3, 4, 5, 6, 7, 8}, 1.0, 2.0);
  ASSERT_EQ(store.checkpoint(id)->blob, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(store.checkpoint(id)->damage, "");
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(dir.file("s.db").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw,
                         "UPDATE checkpoints SET blob = CAST(substr(blob, 1, 27) || x'ff' || "
                         "substr(blob, 29) AS BLOB)",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
  const std::optional<InFlightCheckpoint> damaged = store.checkpoint(id);
  ASSERT_TRUE(damaged);
  EXPECT_NE(damaged->damage.find("checksum"), std::string::npos) << damaged->damage;
  EXPECT_TRUE(damaged->blob.empty());
}

TEST(StoredCheckpoint, AFailedRunDropsItsCheckpoint) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const RunGraph graph = register_two_runs(store);
  const std::string id = graph.node(0).run_id;
  store.save_checkpoint(id, {1, 2, 3}, 1.0, 2.0);
  store.record_failed(id, "blow-up", 3.0);
  EXPECT_FALSE(store.checkpoint(id));
  EXPECT_EQ(store.status(id), RunStatus::failed);
}

TEST(DamagedDatabase, IsRefusedForWritingWithAPointerToRecover) {
  ScratchDir dir;
  const std::string db = dir.file("s.db");
  {
    Store store(db, Store::Access::read_write);
    register_two_runs(store);
    store.finish_writing();
  }
  const auto pages = fs::file_size(db) / 4096;
  ASSERT_GE(pages, 4u);
  {
    std::fstream file(db, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(4096 * (pages / 2)));
    file << std::string(4096, '\x5a');
  }
  const std::string message =
      error_of<StoreError>([&] { Store store(db, Store::Access::read_write); });
  EXPECT_NE(message.find(".recover"), std::string::npos) << message;
}

// The store failing under a run in flight (here its checkpoints table gone; on a full disk,
// SQLite's I/O error) is a store fault, which leaves the run pending, not a failed run.
TEST(StoreFault, UnderARunInFlightIsNotTheRunsFailure) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const RunGraph graph = register_two_runs(store);
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(dir.file("s.db").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "DROP TABLE checkpoints", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  EngineRunExecutor executor(store, 0.0);  // a checkpoint after every sample
  RunActivity activity;
  const RunOutcome outcome = executor.execute({graph.node(0), ""}, activity, {});
  EXPECT_EQ(outcome.kind, RunOutcome::Kind::store_fault) << outcome.error;
  EXPECT_NE(outcome.error.find("checkpoints"), std::string::npos) << outcome.error;
}

// A worker rank runs a task only when its config hashes to the run id rank 0 sent: a config
// altered in flight (or another build's numbers) is refused before anything runs.
TEST(MpiTask, AConfigAlteredInFlightIsRefused) {
  RunNode node;
  node.config = parse_run_config(json::parse(R"({"model": {"R_over_d": 4, "Cv": 1}})"), "c.json");
  node.run_id = run_identity(node.config, "", std::nullopt);
  EXPECT_NO_THROW(check_task_identity(node, ""));
  RunNode altered = node;
  altered.config.sim.model.Cv = 1.5;
  const std::string message =
      error_of<std::runtime_error>([&] { check_task_identity(altered, ""); });
  EXPECT_NE(message.find("hashes to run id"), std::string::npos) << message;
  EXPECT_NE(message.find(node.run_id), std::string::npos) << message;
  EXPECT_NE(error_of<std::runtime_error>([&] { check_task_identity(node, "another-parent"); }), "");
}

TEST(JsonInput, DuplicateKeysAreRefused) {
  ScratchDir dir;
  const std::string file = dir.write("d.json", R"({"model": {"Cv": 1, "beta": 0, "Cv": 2}})");
  const std::string message = error_of<ConfigError>([&] { read_json_file(file); });
  EXPECT_NE(message.find("/model/Cv: appears twice"), std::string::npos) << message;
  EXPECT_NO_THROW(read_json_file(dir.write("e.json", R"({"a": {"Cv": 1}, "b": {"Cv": 2}})")));
}

TEST(RunConfigBounds, SeedsStayExactAndNegativeZeroIsZero) {
  const auto config = [](const std::string& model) {
    return parse_run_config(json::parse(R"({"model": )" + model + "}"), "c.json");
  };
  EXPECT_EQ(config(R"({"seed": 9007199254740992})").seed(), 9007199254740992u);
  for (const char* seed : {"9007199254740993", "9223372036854775807", "18446744073709551615"})
    EXPECT_NE(error_of<ConfigError>([&] { config(std::string(R"({"seed": )") + seed + "}"); }), "")
        << seed;
  const RunConfig negative = config(R"({"beta": -0.0})"), zero = config(R"({"beta": 0})");
  EXPECT_FALSE(std::signbit(negative.sim.model.beta));
  EXPECT_EQ(run_identity(negative, "", std::nullopt), run_identity(zero, "", std::nullopt));
}

TEST(RunConfigBounds, BinsAreBounded) {
  for (const char* key : {"profile_bins", "histogram_bins", "msd_frames"}) {
    const json document = {{"model", {{"R_over_d", 4}}}, {"run", {{key, 2e9}}}};
    const std::string message =
        error_of<ConfigError>([&] { parse_run_config(document, "c.json"); });
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
}

// An executor that breaks its promise never to throw, with a std::exception and with
// something else: the pool's thread turns both into a failed outcome instead of calling
// std::terminate (in a child process, which an escaped exception would abort).
class ThrowingExecutor : public RunExecutor {
 public:
  RunOutcome execute(const RunTask& task, RunActivity&, std::stop_token) override {
    if (task.parent_run_id == "std") throw std::runtime_error("a std::exception");
    throw 42;
  }
};

int pool_turns_throws_into_failures() {
  ThrowingExecutor executor;
  ThreadPoolDispatcher pool(2, executor);
  for (std::size_t index : {0u, 1u, 2u}) {
    RunTask task;
    task.parent_run_id = index == 1 ? "std" : "other";
    pool.submit(index, task, std::make_shared<RunActivity>(), {});
  }
  std::vector<RunCompletion> done;
  for (int wait = 0; wait < 100 && done.size() < 3; ++wait)
    for (RunCompletion& c : pool.collect(std::chrono::milliseconds(100))) done.push_back(c);
  if (done.size() != 3) return 1;
  for (const RunCompletion& c : done) {
    const std::string expected =
        c.index == 1 ? "a std::exception" : "the run threw an exception that is no std::exception";
    if (c.outcome.kind != RunOutcome::Kind::failed || c.outcome.error != expected) return 2;
  }
  return 0;
}

TEST(ThreadPoolDeathTest, AnExecutorsExceptionIsAFailedRunNotATerminate) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(pool_turns_throws_into_failures()), ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace sweep::orchestrator
