// The database's units table (orchestrator/src/store/store_units.cpp) on a database of real
// quick studies (crowds, a grid, impulses, a drum, a dam): a unit for every column of every
// table and view, the parameters' from the parameter table, and the table recreated at every
// read-write open.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "quick_study_db.hpp"
#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/store/sqlite_connection.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::results {
namespace {

using orchestrator::Store;
using testing::ScratchDir;

std::map<std::string, std::optional<std::string>> units_of(Store& store, const std::string& table) {
  std::map<std::string, std::optional<std::string>> out;
  const orchestrator::QueryTable t =
      store.query("SELECT column_name, unit FROM units WHERE table_name = '" + table + "'");
  for (const auto& row : t.rows) out[*row[0]] = row[1];
  return out;
}

TEST(UnitsTable, EveryColumnOfEveryTableAndViewHasAUnit) {
  // A plain connection: a read-only Store's authorizer refuses pragma_table_info in a join.
  orchestrator::SqliteConnection db(testing::quick_study_db(), SQLITE_OPEN_READONLY);
  orchestrator::SqliteStatement columns = db.prepare(
      "SELECT m.name, c.name, u.unit, u.description FROM sqlite_master m "
      "JOIN pragma_table_info(m.name) c LEFT JOIN units u "
      "ON u.table_name = m.name AND u.column_name = c.name "
      "WHERE m.type IN ('table', 'view') AND m.name NOT LIKE 'sqlite_%'");
  std::size_t count = 0;
  while (columns.step()) {
    ++count;
    const std::string name = columns.column_text(0) + "." + columns.column_text(1);
    EXPECT_FALSE(columns.is_null(2)) << name << " has no unit";
    EXPECT_TRUE(!columns.is_null(3) && !columns.column_text(3).empty())
        << name << " is not described";
  }
  EXPECT_GT(count, 250u);
  // Nothing in units that is not a column.
  orchestrator::SqliteStatement stray = db.prepare(
      "SELECT table_name || '.' || column_name FROM units u WHERE NOT EXISTS (SELECT 1 FROM "
      "pragma_table_info(u.table_name) c WHERE c.name = u.column_name)");
  if (stray.step()) ADD_FAILURE() << stray.column_text(0) << " is not a column";
}

TEST(UnitsTable, UnitsOfTheQuantities) {
  Store store(testing::quick_study_db(), Store::Access::read_only);
  // The parameters' units are the parameter table's.
  const auto runs = units_of(store, "runs");
  for (const orchestrator::Parameter& p : orchestrator::parameter_table()) {
    if (p.stored) {
      EXPECT_EQ(runs.at(p.name), p.unit) << p.name;
    }
  }
  EXPECT_EQ(runs.at("Cv"), "Pa s");
  EXPECT_EQ(runs.at("R_over_d"), "d");
  EXPECT_EQ(runs.at("wall_s"), "s");
  const auto results = units_of(store, "results");
  EXPECT_EQ(results.at("Vavg"), "U");
  EXPECT_EQ(results.at("G"), "");
  EXPECT_EQ(results.at("measure_start_s"), "s");
  EXPECT_EQ(units_of(store, "samples").at("vtheta"), "U");
  EXPECT_EQ(units_of(store, "profiles").at("density"), "");  // relative to the mean
  EXPECT_EQ(units_of(store, "histograms").at("density"), "1/U");
  EXPECT_EQ(units_of(store, "msd").at("msd_m2"), "m^2");
  EXPECT_EQ(units_of(store, "free_surface_profiles").at("speed"), "m/s");
  EXPECT_EQ(units_of(store, "slurry_results").at("bed_angle"), "rad");
  EXPECT_EQ(units_of(store, "slurry_runs").at("rpm"), "rev/min");
  EXPECT_EQ(units_of(store, "critical_points").at("backward_err_after"), "U");
  EXPECT_EQ(units_of(store, "phase_boundary").at("width"), "Pa s");
  EXPECT_EQ(units_of(store, "drum_regimes").at("V_s"), "m/s");
  const orchestrator::QueryTable described = store.query(
      "SELECT description FROM units WHERE table_name = 'critical_points' AND "
      "column_name = 'forward_Cv_below'");
  EXPECT_EQ(described.rows.at(0).at(0)->rfind("forward branch: ", 0), 0u);
}

TEST(UnitsTable, IsRecreatedAtEveryReadWriteOpen) {
  ScratchDir dir;
  const std::string copy = dir.file("copy.db");
  std::filesystem::copy_file(testing::quick_study_db(), copy);
  {
    orchestrator::SqliteConnection db(copy, SQLITE_OPEN_READWRITE);
    db.execute(
        "UPDATE units SET unit = 'furlongs' WHERE table_name = 'runs' AND column_name = 'R'");
    db.execute("DELETE FROM units WHERE table_name = 'results'");
  }
  { Store reader(copy, Store::Access::read_only); }  // readers write nothing
  {
    Store reader(copy, Store::Access::read_only);
    EXPECT_EQ(units_of(reader, "runs").at("R"), "furlongs");
  }
  Store writer(copy, Store::Access::read_write);
  EXPECT_EQ(units_of(writer, "runs").at("R"), "m");
  EXPECT_EQ(units_of(writer, "results").at("Vavg"), "U");
}

}  // namespace
}  // namespace sweep::results
