// The reader's connection is the writer's wrapper: one SQL statement per string (a second
// one is refused, not silently dropped), typed values, parameters bound, and the layout
// checked.

#include "sweep/results/results_database.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "../orchestrator/scratch_dir.hpp"
#include "sweep/orchestrator/store/sqlite_connection.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::results {
namespace {

using orchestrator::testing::ScratchDir;

std::string message_of(const ResultsDatabase& db, const std::string& sql) {
  try {
    db.query(sql);
  } catch (const ResultsError& error) {
    return error.what();
  }
  return "";
}

TEST(ResultsDatabase, RefusesASecondStatement) {
  ScratchDir dir;
  const std::string path = dir.file("r.db");
  { orchestrator::Store store(path, orchestrator::Store::Access::read_write); }
  const ResultsDatabase db(path);
  EXPECT_EQ(message_of(db, "SELECT 1 AS one;"), "");
  const std::string error = message_of(db, "SELECT 1 AS one; SELECT 2 AS two");
  EXPECT_NE(error.find("r.db: one SQL statement at a time"), std::string::npos) << error;
  EXPECT_NE(error.find("SELECT 2 AS two"), std::string::npos) << error;
}

TEST(ResultsDatabase, ReadsOnlyWhateverTheSql) {
  ScratchDir dir;
  const std::string path = dir.file("r.db");
  { orchestrator::Store store(path, orchestrator::Store::Access::read_write); }
  const ResultsDatabase db(path);
  EXPECT_NE(message_of(db, "DELETE FROM studies"), "");
  EXPECT_NE(message_of(db, "ATTACH DATABASE '" + dir.file("other.db") + "' AS other"), "");
  EXPECT_NE(message_of(db, "VACUUM INTO '" + dir.file("copy.db") + "'"), "");
  EXPECT_FALSE(std::filesystem::exists(dir.file("other.db")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("copy.db")));
  EXPECT_EQ(message_of(db, "SELECT COUNT(*) AS n FROM studies"), "");
}

TEST(ResultsDatabase, TypedValuesAndParameters) {
  ScratchDir dir;
  const std::string path = dir.file("r.db");
  { orchestrator::Store store(path, orchestrator::Store::Access::read_write); }
  const ResultsDatabase db(path);
  const SqlRows rows = db.query("SELECT ?1 AS i, ?2 AS x, ?3 AS s, NULL AS n, X'0102' AS b",
                                {std::int64_t{7}, 0.5, std::string("it's")});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows.number(0, "i"), 7.0);
  EXPECT_EQ(rows.number(0, "x"), 0.5);
  EXPECT_EQ(rows.text(0, "s"), "it's");
  EXPECT_TRUE(rows.is_null(0, "n"));
  EXPECT_EQ(rows.blob(0, "b"), (std::vector<std::uint8_t>{1, 2}));
  EXPECT_NE(message_of(db, "SELECT nope FROM runs").find("in: SELECT nope"), std::string::npos);
}

TEST(ResultsDatabase, RefusesAnOlderLayout) {
  ScratchDir dir;
  const std::string path = dir.file("old.db");
  { orchestrator::Store store(path, orchestrator::Store::Access::read_write); }
  {
    orchestrator::SqliteConnection db(path, SQLITE_OPEN_READWRITE);
    db.execute("PRAGMA user_version = 1");
  }
  try {
    ResultsDatabase db(path);
    ADD_FAILURE() << "an older layout was read";
  } catch (const ResultsError& error) {
    EXPECT_NE(std::string(error.what()).find("schema version 1"), std::string::npos);
  }
}

}  // namespace
}  // namespace sweep::results
