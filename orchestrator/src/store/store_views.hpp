#pragma once
// The views of the database (store_views.cpp): they hold no data, so every read-write open
// drops and recreates them with today's definitions.

namespace sweep::orchestrator {

class SqliteConnection;

namespace store_detail {

/// Drops and creates the views.
void create_views(SqliteConnection& db);

}  // namespace store_detail
}  // namespace sweep::orchestrator
