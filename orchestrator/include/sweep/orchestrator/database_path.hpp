#pragma once
// The results database's default place, for every command that takes --db.

namespace sweep::orchestrator {

/// Where `sweep run`, `sweep status`, `sweep query` and `sweep plot` look without --db.
inline constexpr const char* kDefaultDatabasePath = "results/sweep.db";

}  // namespace sweep::orchestrator
