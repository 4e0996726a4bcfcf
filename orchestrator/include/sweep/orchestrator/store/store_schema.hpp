#pragma once
// The database's layout and its versions (PRAGMA user_version): an empty file gets the
// tables of layout 1 and then every migration, an older file the migrations it lacks, so
// that both end in the same layout (kSchemaVersion). The views are recreated at
// every read-write open. Readers never write: they need the current layout.

namespace sweep::orchestrator {

class SqliteConnection;

/// Layout version (PRAGMA user_version, and meta.schema_version): older databases are
/// migrated at a read-write open, newer ones refused.
///   1: the first layout; 2: runs.crowd_interval; 3: frames, run_provenance; 4: results
///   columns from the samples (autocorrelation time, errors, short window, time to order);
///   5: drum_measures (V_s and delta with their errors, the steady-state test of drums).
constexpr int kSchemaVersion = 5;

/// The layout version `db` holds: 0 for an empty database. A database of layout 1 written
/// before user_version was kept says so in meta.schema_version. Throws StoreError for an
/// SQLite file that is not one of sweep's.
int stored_schema_version(SqliteConnection& db);

/// As stored_schema_version, and throws StoreError for a layout newer than this sweep's:
/// called before anything is written, so that a refused database is left as it was.
int writable_schema_version(SqliteConnection& db);

/// Creates the schema in an empty database or migrates an older one to kSchemaVersion,
/// in one transaction; refuses a database of a newer layout.
void create_or_migrate(SqliteConnection& db);

/// Throws StoreError unless `db` holds layout kSchemaVersion (an empty or older database
/// says what to do).
void require_current_schema(SqliteConnection& db);

/// The tables of layout 1, the first one (no views, no meta row): what a database of
/// sweep before migrations holds; for the migration's tests.
const char* schema_v1_tables();

}  // namespace sweep::orchestrator
