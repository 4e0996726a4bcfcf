#pragma once
// The results database opened read-only: `sweep plot` only ever reads what `sweep run`
// wrote, through the orchestrator's SQLite wrapper. Typed rows, so that figures get
// numbers and blobs, not text.

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace sweep::orchestrator {
class SqliteConnection;
}

namespace sweep::results {

/// The database cannot be opened or a query failed; what() names the file.
class ResultsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One SQLite value: NULL, INTEGER, REAL, TEXT or BLOB.
using SqlValue =
    std::variant<std::monostate, std::int64_t, double, std::string, std::vector<std::uint8_t>>;

/// A query's answer with its column names; columns are looked up by name.
class SqlRows {
 public:
  SqlRows(std::vector<std::string> columns, std::vector<std::vector<SqlValue>> rows);

  std::size_t size() const { return rows_.size(); }
  bool empty() const { return rows_.empty(); }
  const std::vector<std::string>& columns() const { return columns_; }

  /// Index of `name`; throws ResultsError for a column the query does not have.
  std::size_t column(std::string_view name) const;
  bool is_null(std::size_t row, std::string_view name) const;
  /// INTEGER or REAL as a double; nullopt for NULL (and for text or blobs).
  std::optional<double> number(std::size_t row, std::string_view name) const;
  /// number(), or NaN for NULL: gnuplot data files write NaN as a missing point.
  double number_or_nan(std::size_t row, std::string_view name) const;
  /// TEXT as is, numbers formatted, "" for NULL.
  std::string text(std::size_t row, std::string_view name) const;
  /// BLOB bytes (empty for anything else).
  std::vector<std::uint8_t> blob(std::size_t row, std::string_view name) const;

 private:
  const SqlValue& at(std::size_t row, std::string_view name) const;
  std::vector<std::string> columns_;
  std::vector<std::vector<SqlValue>> rows_;
};

/// SQL text with `value` as a literal (strings quoted, quotes doubled), for showing a
/// query the way a user would type it into `sweep query`.
std::string sql_literal(const SqlValue& value);
/// `sql` with ?1, ?2 ... replaced by the literals of `parameters`.
std::string sql_with_literals(const std::string& sql, const std::vector<SqlValue>& parameters);

class ResultsDatabase {
 public:
  /// Opens `path` read-only (never creates it); throws ResultsError for a missing file or
  /// one that is not a sweep database.
  explicit ResultsDatabase(const std::string& path);
  ~ResultsDatabase();
  ResultsDatabase(const ResultsDatabase&) = delete;
  ResultsDatabase& operator=(const ResultsDatabase&) = delete;

  const std::string& path() const { return path_; }
  /// One statement with parameters bound to ?1, ?2, ...; a string holding a second
  /// statement is refused (ResultsError), not half run.
  SqlRows query(const std::string& sql, const std::vector<SqlValue>& parameters = {}) const;
  /// PRAGMA quick_check's findings, "" for an intact file.
  std::string quick_check_problems() const;

 private:
  std::string path_;
  std::unique_ptr<orchestrator::SqliteConnection> db_;
};

}  // namespace sweep::results
