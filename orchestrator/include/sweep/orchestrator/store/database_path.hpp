#pragma once
// The results database's default place, for every command that takes --db, and the check
// every command makes of a --db before SQLite sees it.

#include <string>

namespace sweep::orchestrator {

/// Where `sweep run`, `sweep status`, `sweep query` and `sweep plot` look without --db.
inline constexpr const char* kDefaultDatabasePath = "results/sweep.db";

/// Refuses (StoreError, naming `option`) what SQLite would not take as a plain file: an empty
/// name (a temporary database, e.g. `--db "$DB"` with DB unset), ":memory:", a `file:` URI
/// (this SQLite reads URIs), a folder or a device. A missing file is fine (`sweep run`
/// creates it).
void check_database_path(const std::string& path, const std::string& option = "--db");

/// Throws StoreError when the database file has more than one name (hard links) and would
/// be written (`writing`), or read while in WAL mode: SQLite keeps the WAL beside the name,
/// so two names of one file have two WALs, and commits in one are lost to, or later
/// overwrite, what is written through the other.
void check_single_name(const std::string& path, bool writing);

/// The file a database path names, with `.`/`..` and symbolic links resolved (as far as
/// they exist): two paths to one database give one name, e.g. for the writer lock.
std::string resolved_database_path(const std::string& path);

}  // namespace sweep::orchestrator
