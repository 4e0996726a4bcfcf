// The SQLite store: schema and views, one transaction per run, read-only access, bad files,
// and a reader running while a writer writes.

#include "sweep/orchestrator/store/store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "fake_runs.hpp"
#include "scratch_dir.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;
using testing::fake_result;
using testing::ScratchDir;

std::unique_ptr<Study> small_hysteresis() {
  return parse_study(json::parse(R"({
    "name": "h", "kind": "hysteresis", "model": {"R_over_d": 4},
    "run": {"steady_state": {"min_time": 2, "window": 2, "max_time": 6}, "measurement_time": 2},
    "R_over_d": [4], "Cv": [0.5, 1, 2]
  })"),
                     "h.json");
}

std::string scalar(Store& store, const std::string& sql) {
  const QueryTable t = store.query(sql);
  return t.rows.empty() || !t.rows[0][0] ? "NULL" : *t.rows[0][0];
}

TEST(Store, RegistersRunsAndRecordsEachInOneTransaction) {
  ScratchDir dir;
  Store store(dir.file("sub/folder/s.db"), Store::Access::read_write);  // folders created
  const auto study = small_hysteresis();
  const RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  store.register_study(study->definition(), graph);  // idempotent
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM runs"), "6");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM study_runs WHERE study = 'h'"), "6");
  EXPECT_EQ(scalar(store, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(store.status(graph.node(0).run_id), RunStatus::pending);
  EXPECT_EQ(scalar(store,
                   "SELECT Cv || ' ' || R_over_d || ' ' || direction || ' ' || start "
                   "FROM runs WHERE run_id = '" +
                       graph.node(3).run_id + "'"),
            "2.0 4.0 backward parent");

  // Forward ordered from Cv = 1; backward ordered down to Cv = 1.
  const std::vector<double> V = {0.05, 0.5, 0.6, 0.6, 0.5, 0.05};
  for (std::size_t i = 0; i < graph.size(); ++i) {
    store.mark_running(graph.node(i).run_id, 2);
    store.save_checkpoint(graph.node(i).run_id, {1, 2, 3}, 1.5, 0.1);
    EXPECT_EQ(store.checkpoint(graph.node(i).run_id)->blob, (std::vector<std::uint8_t>{1, 2, 3}));
    store.record(FinishedRun{graph.node(i), 0.2, 2, OutputOptions{}, true}, fake_result(V[i]));
  }
  EXPECT_EQ(store.status(graph.node(0).run_id), RunStatus::done);
  EXPECT_FALSE(store.checkpoint(graph.node(0).run_id)) << "a done run keeps no checkpoint";
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM samples"), "30");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM profiles"), "12");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM histograms"), "24");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM msd"), "12");
  EXPECT_EQ(store.final_state(graph.node(2).run_id)->r, fake_result(0).final_state.r);
  EXPECT_EQ(store.summary(graph.node(1).run_id)->phase, "rotary");

  // Recording a run twice is refused, not duplicated.
  EXPECT_THROW(
      store.record(FinishedRun{graph.node(0), 0.2, 1, OutputOptions{}, true}, fake_result(0.1)),
      StoreError);
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM samples"), "30");

  const QueryTable loop = store.query("SELECT direction, Cv, phase FROM hysteresis");
  ASSERT_EQ(loop.rows.size(), 6u);
  EXPECT_EQ(*loop.rows[0][1], "0.5");
  EXPECT_EQ(*loop.rows[3][0], "backward");
  EXPECT_EQ(*loop.rows[3][1], "2.0");
  const QueryTable critical =
      store.query("SELECT Cv_crit_forward, Cv_crit_backward, Cv_crit_mean FROM critical_points");
  ASSERT_EQ(critical.rows.size(), 1u);
  EXPECT_EQ(*critical.rows[0][0], "0.75");
  EXPECT_EQ(*critical.rows[0][1], "0.75");
  EXPECT_EQ(store.integrity_check(), "ok");
  EXPECT_EQ(store.progress("h").at(0).runs_by_status.at("done"), 6);
}

TEST(Store, OutputOptionsLeaveSeriesOut) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  const auto study = small_hysteresis();
  const RunGraph graph = study->expand({});
  store.register_study(study->definition(), graph);
  OutputOptions none{false, false, false, false, false};
  store.record(FinishedRun{graph.node(5), 0.2, 1, none, false}, fake_result(0.1));
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM samples"), "0");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM final_states"), "0");
  EXPECT_EQ(scalar(store, "SELECT COUNT(*) FROM results"), "1");
}

TEST(Store, ReadOnlyNeverWritesNorCreates) {
  ScratchDir dir;
  EXPECT_THROW(Store(dir.file("none.db"), Store::Access::read_only), StoreError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("none.db")));
  { Store(dir.file("s.db"), Store::Access::read_write); }
  Store reader(dir.file("s.db"), Store::Access::read_only);
  EXPECT_EQ(scalar(reader, "SELECT COUNT(*) FROM runs"), "0");
  try {
    reader.query("DELETE FROM runs");
    FAIL();
  } catch (const StoreError& error) {
    EXPECT_NE(std::string(error.what()).find("readonly"), std::string::npos) << error.what();
  }
  EXPECT_THROW(reader.query("SELECT 1; DELETE FROM runs"), StoreError);
  EXPECT_THROW(reader.query("SELEC nonsense"), StoreError);
}

TEST(Store, CorruptForeignAndUnwritableFilesGiveClearErrors) {
  ScratchDir dir;
  const std::string junk(8192, 'x');
  const std::string corrupt = dir.write("corrupt.db", junk);
  try {
    Store store(corrupt, Store::Access::read_write);
    FAIL();
  } catch (const StoreError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("corrupt.db"), std::string::npos);
    EXPECT_NE(text.find("not a database"), std::string::npos) << text;
  }
  std::ifstream in(corrupt);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), junk) << "file left as it was";

  const std::string foreign = dir.file("foreign.db");
  {
    sqlite3* db = nullptr;
    sqlite3_open(foreign.c_str(), &db);
    sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  try {
    Store store(foreign, Store::Access::read_write);
    FAIL();
  } catch (const StoreError& error) {
    EXPECT_NE(std::string(error.what()).find("not one of sweep's"), std::string::npos);
  }

  const std::string file = dir.write("plain-file", "x");
  try {
    Store store(file + "/sub/s.db", Store::Access::read_write);
    FAIL();
  } catch (const StoreError& error) {
    EXPECT_NE(std::string(error.what()).find("cannot"), std::string::npos) << error.what();
  }
}

TEST(Store, ConcurrentReaderSeesWholeRunsOnly) {
  ScratchDir dir;
  const std::string path = dir.file("s.db");
  Store writer(path, Store::Access::read_write);
  auto study = parse_study(json::parse(R"({
    "name": "g", "kind": "grid", "model": {"R_over_d": 4},
    "axes": {"Cv": {"from": 0.1, "to": 4, "step": 0.1}}
  })"),
                           "g.json");
  const RunGraph graph = study->expand({});
  writer.register_study(study->definition(), graph);

  std::atomic<bool> writing{true};
  std::atomic<int> reads{0}, torn{0};
  std::thread reader([&] {
    Store store(path, Store::Access::read_only);
    while (writing) {
      // Within one statement SQLite reads one snapshot: samples always come in whole runs.
      const QueryTable t =
          store.query("SELECT (SELECT COUNT(*) FROM results), (SELECT COUNT(*) FROM samples)");
      if (std::stoi(*t.rows[0][1]) != 5 * std::stoi(*t.rows[0][0])) ++torn;
      ++reads;
    }
  });
  while (reads == 0) std::this_thread::yield();
  for (std::size_t i = 0; i < graph.size(); ++i)
    writer.record(FinishedRun{graph.node(i), 0.1, 1, OutputOptions{}, true}, fake_result(0.1));
  const int reads_while_writing = reads;
  writing = false;
  reader.join();
  EXPECT_GT(reads_while_writing, 1);
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(scalar(writer, "SELECT COUNT(*) FROM results"), std::to_string(graph.size()));
}

}  // namespace
}  // namespace sweep::orchestrator
