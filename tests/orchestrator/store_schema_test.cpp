// The database layout: a database of layout 1 (today's tables before migrations, no
// user_version) opens and is migrated to the current one, the same layout a new file
// gets; newer layouts are refused, readers need the current one; one SQL statement per
// string; parameters by name.

#include "sweep/orchestrator/store/store_schema.hpp"

#include <gtest/gtest.h>

#include "expect_message.hpp"
#include "scratch_dir.hpp"
#include "sweep/engine/observables.hpp"
#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/store/sqlite_connection.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {
namespace {

using testing::ScratchDir;

// A database as sweep wrote it before migrations: layout 1, a crowd run and a slurry run,
// an old definition of a view.
void write_layout_1(const std::string& path) {
  SqliteConnection db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  db.execute(schema_v1_tables());
  db.execute("INSERT INTO meta (key, value) VALUES ('schema_version', '1')");
  db.execute("CREATE VIEW critical_points AS SELECT 1 AS old_definition");
  db.execute(
      "INSERT INTO runs (run_id, study, status, start, Cv, config_json, engine_version, "
      "created) VALUES ('crowd', 's', 'done', 'fresh', 0.5, '{}', 'e', 'now'), "
      "('slurry', 's', 'done', 'fresh', 0.1, '{}', 'e', 'now')");
  db.execute(
      "INSERT INTO slurry_runs (run_id, scenario, scenario_json) VALUES ('slurry', 'drum', "
      "'{}')");
}

std::string one(Store& store, const std::string& sql) {
  const QueryTable t = store.query(sql);
  return t.rows.empty() || !t.rows[0][0] ? "NULL" : *t.rows[0][0];
}

std::vector<std::string> layout(Store& store) {
  std::vector<std::string> out;
  const QueryTable t = store.query(
      "SELECT m.name || '.' || c.name || ' ' || c.type AS col FROM sqlite_master m, "
      "pragma_table_info(m.name) c WHERE m.type = 'table' ORDER BY m.name, c.cid");
  for (const auto& row : t.rows) out.push_back(*row[0]);
  const QueryTable views =
      store.query("SELECT name FROM sqlite_master WHERE type = 'view' ORDER BY name");
  for (const auto& row : views.rows) out.push_back("view " + *row[0]);
  return out;
}

TEST(StoreSchema, ALayout1DatabaseIsMigrated) {
  ScratchDir dir;
  const std::string path = dir.file("old.db");
  write_layout_1(path);
  {
    SqliteConnection db(path, SQLITE_OPEN_READONLY);
    EXPECT_EQ(stored_schema_version(db), 1);
  }
  // Readers never write: they need it migrated first, and say how.
  try {
    Store reader(path, Store::Access::read_only);
    ADD_FAILURE() << "a layout-1 database opened read-only";
  } catch (const StoreError& error) {
    EXPECT_MESSAGE(error.what(), "old.db", "schema version 1", "`sweep run`");
  }
  Store store(path, Store::Access::read_write);
  EXPECT_EQ(one(store, "PRAGMA user_version"), std::to_string(kSchemaVersion));
  EXPECT_EQ(one(store, "SELECT value FROM meta WHERE key = 'schema_version'"),
            std::to_string(kSchemaVersion));
  // The new column: the engine's default for the crowd run of before, none for the slurry.
  EXPECT_EQ(one(store, "SELECT crowd_interval FROM runs WHERE run_id = 'crowd'"), "1");
  EXPECT_EQ(one(store, "SELECT crowd_interval FROM runs WHERE run_id = 'slurry'"), "NULL");
  EXPECT_EQ(one(store, "SELECT Cv FROM runs WHERE run_id = 'crowd'"), "0.5");
  // Views are today's.
  EXPECT_TRUE(store.query("SELECT * FROM critical_points").columns.size() > 1);
  // The same layout as a new database.
  Store fresh(dir.file("new.db"), Store::Access::read_write);
  EXPECT_EQ(layout(store), layout(fresh));
  // Every stored parameter of the table has its column.
  for (const std::string& column : parameter_column_names())
    EXPECT_NO_THROW(store.query("SELECT " + column + " FROM runs")) << column;
}

// Layout 4's results columns are filled from the stored samples of the runs of before: a
// run that orders at t = 40.25 s (V 0.03 -> 0.45, AR(1) noise of known autocorrelation in
// its window 100 .. 300 s) and a run without samples.
TEST(StoreSchema, MigrationFillsTheSampleStatisticsOfExistingRuns) {
  ScratchDir dir;
  const std::string path = dir.file("old.db");
  write_layout_1(path);
  std::vector<double> window_V;
  {
    SqliteConnection db(path, SQLITE_OPEN_READWRITE);
    db.execute(
        "INSERT INTO results (run_id, Vavg, Vavg_err, G, measure_start_s, measure_end_s) VALUES "
        "('crowd', 0.45, 0.002, 0.66, 100, 300), ('slurry', 0.1, 0.01, 0.5, 0, 10)");
    SqliteStatement insert = db.prepare(
        "INSERT INTO samples (run_id, sample, t_s, V, vr, vtheta, speed, polarization) "
        "VALUES ('crowd', ?1, ?2, ?3, 0, ?3, 1, 0.01)");
    double noise = 0;
    std::uint64_t state = 12345;
    for (int i = 0; i < 600; ++i) {
      const double t = 0.5 * (i + 1);
      // A cheap uniform noise in [-0.01, 0.01], smoothed as an AR(1) with phi = 0.8.
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      noise = 0.8 * noise + 0.02 * (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5);
      const double V = (t < 40.25 ? 0.03 : 0.45) + noise;
      if (t > 100 && t <= 300) window_V.push_back(V);
      insert.bind(1, i).bind(2, t).bind(3, V);
      insert.run();
      insert.reset();
    }
  }
  Store store(path, Store::Access::read_write);
  const engine::Autocorrelation a = engine::integrated_autocorrelation(window_V);
  EXPECT_NEAR(std::stod(one(store, "SELECT tau_V_s FROM results WHERE run_id = 'crowd'")),
              a.tau * 0.5, 1e-12);
  EXPECT_NEAR(std::stod(one(store, "SELECT window_over_tau FROM results WHERE run_id = 'crowd'")),
              200 / (a.tau * 0.5), 1e-9);
  EXPECT_NEAR(std::stod(one(store, "SELECT Vavg_err_tau FROM results WHERE run_id = 'crowd'")),
              engine::correlated_mean(window_V).error, 1e-15);
  EXPECT_NEAR(std::stod(one(store, "SELECT G_err FROM results WHERE run_id = 'crowd'")),
              engine::binder_with_error(window_V).error, 1e-15);
  EXPECT_EQ(one(store, "SELECT short_window FROM results WHERE run_id = 'crowd'"),
            a.window_found && 200 / (a.tau * 0.5) >= 20 ? "0" : "1");
  EXPECT_EQ(one(store, "SELECT transition FROM results WHERE run_id = 'crowd'"), "orders");
  EXPECT_NEAR(std::stod(one(store, "SELECT transition_time_s FROM results WHERE run_id = 'crowd'")),
              40.25, 0.5);
  for (const char* column : {"tau_V_s", "short_window", "G_err", "transition", "transition_time_s"})
    EXPECT_EQ(one(store, std::string("SELECT ") + column + " FROM results WHERE run_id = 'slurry'"),
              "NULL")
        << column;
  // The columns of before are as they were.
  EXPECT_EQ(one(store, "SELECT Vavg_err FROM results WHERE run_id = 'crowd'"), "0.002");
}

TEST(StoreSchema, MigratingTwiceChangesNothing) {
  ScratchDir dir;
  const std::string path = dir.file("old.db");
  write_layout_1(path);
  std::vector<std::string> first;
  {
    Store store(path, Store::Access::read_write);
    first = layout(store);
  }
  Store again(path, Store::Access::read_write);
  EXPECT_EQ(layout(again), first);
  Store reader(path, Store::Access::read_only);
  EXPECT_EQ(one(reader, "SELECT COUNT(*) FROM runs"), "2");
}

TEST(StoreSchema, ANewerLayoutIsRefused) {
  ScratchDir dir;
  const std::string path = dir.file("newer.db");
  { Store store(path, Store::Access::read_write); }
  {
    SqliteConnection db(path, SQLITE_OPEN_READWRITE);
    db.execute("PRAGMA user_version = " + std::to_string(kSchemaVersion + 1));
  }
  for (Store::Access access : {Store::Access::read_write, Store::Access::read_only}) {
    try {
      Store store(path, access);
      ADD_FAILURE() << "a newer layout was opened";
    } catch (const StoreError& error) {
      EXPECT_MESSAGE(error.what(), "newer.db", "newer than this sweep's");
    }
  }
}

TEST(StoreSchema, OneStatementPerString) {
  ScratchDir dir;
  Store store(dir.file("s.db"), Store::Access::read_write);
  EXPECT_NO_THROW(store.query("SELECT 1;  "));
  try {
    store.query("SELECT 1; DELETE FROM runs");
    ADD_FAILURE() << "a second statement was accepted";
  } catch (const StoreError& error) {
    EXPECT_MESSAGE(error.what(), "s.db", "one SQL statement at a time", "DELETE FROM runs");
  }
}

TEST(StoreSchema, ParametersByName) {
  ScratchDir dir;
  SqliteConnection db(dir.file("p.db"), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  SqliteStatement q = db.prepare("SELECT :Cv * 2");
  q.bind(":Cv", 0.25);
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_double(0), 0.5);
  try {
    q.bind(":beta", 1.0);
    ADD_FAILURE() << "an unknown parameter name was bound";
  } catch (const StoreError& error) {
    EXPECT_MESSAGE(error.what(), "no SQL parameter :beta");
  }
}

}  // namespace
}  // namespace sweep::orchestrator
