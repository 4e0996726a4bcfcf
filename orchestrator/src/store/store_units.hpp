#pragma once
// The `units` table (store_units.cpp): the unit and meaning of every column of every table
// and view. It holds no run data, so every read-write open drops and recreates it, after the
// views, from today's declarations: the parameter tables' units and the list in
// store_units.cpp.

#include <optional>
#include <string>

namespace sweep::orchestrator {

class SqliteConnection;

namespace store_detail {

/// A column's unit and what it is.
struct ColumnUnit {
  std::optional<std::string> unit;  ///< "" dimensionless or no quantity; nullopt: undeclared
  std::string description;
};

/// The declared unit of `column` in table or view `table` (unit nullopt if none is declared).
ColumnUnit unit_of(const std::string& table, const std::string& column);

/// Drops and creates `units`: one row per column of every table and view.
void create_units(SqliteConnection& db);

}  // namespace store_detail
}  // namespace sweep::orchestrator
