#include "sweep/results/results_database.hpp"

#include <sqlite3.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

#include "sweep/orchestrator/store/sqlite_connection.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/store/store_schema.hpp"

namespace sweep::results {
namespace {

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
  try {
    // A `sweep run` may be writing (WAL) at the same time: the connection waits for it.
    db_ = orchestrator::open_for_reading(path);
    db_->execute("PRAGMA query_only = ON");
    const SqlRows tables = query(
        "SELECT COUNT(*) AS n FROM sqlite_master WHERE type = 'table' AND name IN ('meta', "
        "'studies', 'runs')");
    if (tables.number(0, "n").value_or(0) < 3)
      throw ResultsError(path + ": not a sweep results database (no studies/runs tables)");
    // The orchestrator owns the schema; a database of another layout may not hold the
    // tables and views the figures read.
    orchestrator::require_current_schema(*db_);
    // Figures only read: the same guard as `sweep query` (no write, no ATTACH, no setting).
    db_->allow_reads_only();
  } catch (const orchestrator::StoreError& error) {
    throw ResultsError(error.what());
  }
}

ResultsDatabase::~ResultsDatabase() = default;

std::string ResultsDatabase::quick_check_problems() const {
  return orchestrator::quick_check_problems(*db_);
}

SqlRows ResultsDatabase::query(const std::string& sql,
                               const std::vector<SqlValue>& parameters) const {
  try {
    // The writer's wrapper: one statement per string, a second one is refused.
    orchestrator::SqliteStatement q = db_->prepare(sql);
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      const int index = static_cast<int>(i + 1);
      const SqlValue& p = parameters[i];
      if (const auto* n = std::get_if<std::int64_t>(&p)) {
        q.bind(index, *n);
      } else if (const auto* d = std::get_if<double>(&p)) {
        q.bind(index, *d);
      } else if (const auto* s = std::get_if<std::string>(&p)) {
        q.bind(index, *s);
      } else if (const auto* b = std::get_if<std::vector<std::uint8_t>>(&p)) {
        q.bind(index, *b);
      } else {
        q.bind_null(index);
      }
    }
    const int n_columns = q.columns();
    std::vector<std::string> columns;
    for (int c = 0; c < n_columns; ++c) columns.push_back(q.column_name(c));
    std::vector<std::vector<SqlValue>> rows;
    while (q.step()) {
      std::vector<SqlValue> row;
      row.reserve(static_cast<std::size_t>(n_columns));
      for (int c = 0; c < n_columns; ++c) {
        switch (q.column_type(c)) {
          case SQLITE_INTEGER:
            row.emplace_back(q.column_int(c));
            break;
          case SQLITE_FLOAT:
            row.emplace_back(q.column_double(c));
            break;
          case SQLITE_TEXT:
            row.emplace_back(q.column_text(c));
            break;
          case SQLITE_BLOB:
            row.emplace_back(q.column_blob(c));
            break;
          default:
            row.emplace_back(std::monostate{});
            break;
        }
      }
      rows.push_back(std::move(row));
    }
    return SqlRows(std::move(columns), std::move(rows));
  } catch (const orchestrator::StoreError& error) {
    throw ResultsError(std::string(error.what()) + "\nin: " + sql);
  }
}

}  // namespace sweep::results
