#include "sweep/results/results_database.hpp"

#include <sqlite3.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

#include "sweep/orchestrator/store.hpp"

namespace sweep::results {
namespace {

// Owns one prepared statement; finalized on every path out of query().
struct StatementDeleter {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};
using Statement = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

std::string format_number(double x) {
  std::ostringstream out;
  out.precision(12);
  out << x;
  return out.str();
}

}  // namespace

SqlRows::SqlRows(std::vector<std::string> columns, std::vector<std::vector<SqlValue>> rows)
    : columns_(std::move(columns)), rows_(std::move(rows)) {}

std::size_t SqlRows::column(std::string_view name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c] == name) return c;
  throw ResultsError("query has no column '" + std::string(name) + "'");
}

const SqlValue& SqlRows::at(std::size_t row, std::string_view name) const {
  return rows_.at(row).at(column(name));
}

bool SqlRows::is_null(std::size_t row, std::string_view name) const {
  return std::holds_alternative<std::monostate>(at(row, name));
}

std::optional<double> SqlRows::number(std::size_t row, std::string_view name) const {
  const SqlValue& v = at(row, name);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  return std::nullopt;
}

double SqlRows::number_or_nan(std::size_t row, std::string_view name) const {
  return number(row, name).value_or(std::numeric_limits<double>::quiet_NaN());
}

std::string SqlRows::text(std::size_t row, std::string_view name) const {
  const SqlValue& v = at(row, name);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return format_number(*d);
  return "";
}

std::vector<std::uint8_t> SqlRows::blob(std::size_t row, std::string_view name) const {
  const SqlValue& v = at(row, name);
  if (const auto* b = std::get_if<std::vector<std::uint8_t>>(&v)) return *b;
  return {};
}

std::string sql_literal(const SqlValue& value) {
  if (std::holds_alternative<std::monostate>(value)) return "NULL";
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&value)) return format_number(*d);
  if (const auto* s = std::get_if<std::string>(&value)) {
    std::string quoted = "'";
    for (char c : *s) quoted += c == '\'' ? std::string("''") : std::string(1, c);
    return quoted + "'";
  }
  return "X''";  // blobs never appear as parameters of a figure's query
}

std::string sql_with_literals(const std::string& sql, const std::vector<SqlValue>& parameters) {
  std::string out;
  for (std::size_t i = 0; i < sql.size(); ++i) {
    if (sql[i] == '?' && i + 1 < sql.size() &&
        std::isdigit(static_cast<unsigned char>(sql[i + 1]))) {
      std::size_t end = i + 1;
      while (end < sql.size() && std::isdigit(static_cast<unsigned char>(sql[end]))) ++end;
      const std::size_t index = std::stoul(sql.substr(i + 1, end - i - 1));
      if (index >= 1 && index <= parameters.size()) {
        out += sql_literal(parameters[index - 1]);
        i = end - 1;
        continue;
      }
    }
    out += sql[i];
  }
  return out;
}

ResultsDatabase::ResultsDatabase(const std::string& path) : path_(path) {
  // SQLITE_OPEN_READONLY fails on a missing file, but say so in words first.
  if (!std::filesystem::exists(path))
    throw ResultsError(path + ": no such database (run a study first: sweep run studies/...)");
  const int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr);
  if (rc != SQLITE_OK) {
    const std::string reason = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw ResultsError(path + ": cannot open: " + reason);
  }
  sqlite3_busy_timeout(db_, 5000);  // a `sweep run` may be writing (WAL) at the same time
  try {
    SqlRows meta({}, {});
    try {
      meta = query(
          "SELECT COUNT(*) AS n FROM sqlite_master WHERE type = 'table' AND name IN ('meta', "
          "'studies', 'runs')");
    } catch (const ResultsError&) {
      throw ResultsError(path + ": cannot read it as an SQLite database (" + sqlite3_errmsg(db_) +
                         ")");
    }
    if (meta.number(0, "n").value_or(0) < 3)
      throw ResultsError(path + ": not a sweep results database (no studies/runs tables)");
    // The orchestrator owns the schema; a database of another version may not hold the
    // tables and views the figures read.
    const SqlRows version = query("SELECT value FROM meta WHERE key = 'schema_version'");
    const std::string found = version.empty() ? "" : version.text(0, "value");
    if (found != std::to_string(orchestrator::kSchemaVersion))
      throw ResultsError(path + ": schema version '" + found + "', this sweep reads version " +
                         std::to_string(orchestrator::kSchemaVersion));
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultsDatabase::~ResultsDatabase() {
  sqlite3_close(db_);
}

SqlRows ResultsDatabase::query(const std::string& sql,
                               const std::vector<SqlValue>& parameters) const {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &raw, nullptr) != SQLITE_OK)
    throw ResultsError(path_ + ": " + sqlite3_errmsg(db_) + "\nin: " + sql);
  Statement statement(raw);
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const int index = static_cast<int>(i + 1);
    const SqlValue& p = parameters[i];
    if (const auto* n = std::get_if<std::int64_t>(&p)) {
      sqlite3_bind_int64(raw, index, *n);
    } else if (const auto* d = std::get_if<double>(&p)) {
      sqlite3_bind_double(raw, index, *d);
    } else if (const auto* s = std::get_if<std::string>(&p)) {
      sqlite3_bind_text(raw, index, s->c_str(), static_cast<int>(s->size()), SQLITE_TRANSIENT);
    } else {
      sqlite3_bind_null(raw, index);
    }
  }
  const int n_columns = sqlite3_column_count(raw);
  std::vector<std::string> columns;
  for (int c = 0; c < n_columns; ++c) columns.emplace_back(sqlite3_column_name(raw, c));
  std::vector<std::vector<SqlValue>> rows;
  for (;;) {
    const int rc = sqlite3_step(raw);
    if (rc == SQLITE_DONE) break;
    if (rc != SQLITE_ROW) throw ResultsError(path_ + ": " + sqlite3_errmsg(db_) + "\nin: " + sql);
    std::vector<SqlValue> row;
    row.reserve(static_cast<std::size_t>(n_columns));
    for (int c = 0; c < n_columns; ++c) {
      switch (sqlite3_column_type(raw, c)) {
        case SQLITE_INTEGER:
          row.emplace_back(std::int64_t{sqlite3_column_int64(raw, c)});
          break;
        case SQLITE_FLOAT:
          row.emplace_back(sqlite3_column_double(raw, c));
          break;
        case SQLITE_TEXT:
          row.emplace_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(raw, c)),
                                       static_cast<std::size_t>(sqlite3_column_bytes(raw, c))));
          break;
        case SQLITE_BLOB: {
          const auto* bytes = static_cast<const std::uint8_t*>(sqlite3_column_blob(raw, c));
          row.emplace_back(std::vector<std::uint8_t>(bytes, bytes + sqlite3_column_bytes(raw, c)));
          break;
        }
        default:
          row.emplace_back(std::monostate{});
          break;
      }
    }
    rows.push_back(std::move(row));
  }
  return SqlRows(std::move(columns), std::move(rows));
}

}  // namespace sweep::results
