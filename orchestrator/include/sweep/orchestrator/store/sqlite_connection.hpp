#pragma once
// Thin RAII over the sqlite3 C API: a connection, prepared statements, transactions; the
// one wrapper of the writer (Store) and the readers (results::ResultsDatabase). Every
// failure throws StoreError naming the database file; an SQL string holding more than one
// statement is refused (SQLite would run the first and ignore the rest).

#include <sqlite3.h>

#include <cctype>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sweep/orchestrator/store/store_error.hpp"

namespace sweep::orchestrator {

class SqliteStatement {
 public:
  SqliteStatement(sqlite3* db, std::string_view sql, const std::string& path);
  ~SqliteStatement();
  SqliteStatement(SqliteStatement&& other) noexcept;
  SqliteStatement& operator=(SqliteStatement&&) = delete;
  SqliteStatement(const SqliteStatement&) = delete;

  // Parameters are numbered from 1, as in SQL.
  SqliteStatement& bind(int index, double value);
  SqliteStatement& bind(int index, std::int64_t value);
  SqliteStatement& bind(int index, int value) { return bind(index, std::int64_t{value}); }
  SqliteStatement& bind(int index, const std::string& value);
  SqliteStatement& bind(int index, const char* value) { return bind(index, std::string(value)); }
  SqliteStatement& bind(int index, const std::vector<std::uint8_t>& blob);
  SqliteStatement& bind(int index, std::optional<double> value);
  SqliteStatement& bind_null(int index);
  /// A text that is empty binds as NULL (e.g. no parent run).
  SqliteStatement& bind_or_null(int index, const std::string& value);
  /// Index of the named parameter (":Cv"); throws StoreError if the SQL has none of that name.
  int parameter(const std::string& name) const;
  /// Binds a named parameter (":Cv"), e.g. bind(q.parameter(":Cv"), x) in one step.
  template <typename T>
  SqliteStatement& bind(const std::string& name, const T& value) {
    return bind(parameter(name), value);
  }

  /// Steps once; true while a row is available.
  bool step();
  /// Steps to completion (for statements without rows).
  void run();
  void reset();

  int columns() const;
  std::string column_name(int index) const;
  bool is_null(int index) const;
  bool is_blob(int index) const;
  /// SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB or SQLITE_NULL.
  int column_type(int index) const;
  double column_double(int index) const;
  std::int64_t column_int(int index) const;
  std::string column_text(int index) const;
  /// As column_text, but a REAL in the shortest digits that read back as the same double
  /// (SQLite's own text has 15 significant digits, which do not).
  std::string column_text_exact(int index) const;
  std::vector<std::uint8_t> column_blob(int index) const;
  /// Size of a blob or text value in bytes, without copying it.
  std::size_t column_bytes(int index) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* statement_ = nullptr;
  const std::string* path_;
  std::string sql_;  ///< for messages
};

class SqliteConnection {
 public:
  /// Opens `path` with sqlite3_open_v2 flags; throws StoreError with SQLite's reason.
  SqliteConnection(const std::string& path, int flags);
  ~SqliteConnection();
  SqliteConnection(const SqliteConnection&) = delete;
  SqliteConnection& operator=(const SqliteConnection&) = delete;

  void execute(const std::string& sql);
  /// From here on, reads only, whatever the SQL: SQLITE_DBCONFIG_DEFENSIVE, and an
  /// authorizer that denies every action but SELECT, reading columns, functions, recursive
  /// CTEs and PRAGMAs that only report (no ATTACH, hence no VACUUM INTO, which attaches its
  /// target; no write, no setting changed). A denied statement fails with SQLITE_AUTH.
  void allow_reads_only();
  /// Statements still running `seconds` from now are interrupted (SQLITE_INTERRUPT); 0: none.
  void set_deadline(double seconds);
  SqliteStatement prepare(std::string_view sql) { return SqliteStatement(db_, sql, path_); }
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  double deadline_ = 0;  ///< steady-clock seconds; 0: none
};

/// A reader's connection to an existing file (SQLITE_OPEN_READONLY | `flags`). On a folder it
/// cannot write (read-only storage), with no WAL file to replay, the file is opened as
/// immutable: SQLite then needs no WAL index or lock beside it, in either journal mode.
std::unique_ptr<SqliteConnection> open_for_reading(const std::string& path, int flags = 0);

/// PRAGMA quick_check's findings (every page's structure, not the indexes' contents), at
/// most three, or "" when there are none; a page too damaged to be walked is one of them.
std::string quick_check_problems(SqliteConnection& db);

/// BEGIN IMMEDIATE on construction (the write lock up front, so no deadlock on upgrade);
/// ROLLBACK unless commit() was called.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteConnection& connection);
  ~SqliteTransaction();
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  void commit();

 private:
  SqliteConnection& connection_;
  bool done_ = false;
};

}  // namespace sweep::orchestrator
