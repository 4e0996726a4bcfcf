#include "sweep/orchestrator/store/sqlite_connection.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

namespace sweep::orchestrator {
namespace {

// A file: URI for `path` (for the immutable flag), its reserved characters escaped.
std::string file_uri(const std::string& path) {
  std::string uri = "file:";
  for (unsigned char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20) {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", c);
      uri += escaped;
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?immutable=1";
}

// A folder this process cannot write: read-only storage (a finished study on a DVD, a
// read-only mount), where SQLite cannot put a reader's WAL index or lock beside the file.
bool on_read_only_storage(const std::string& path) {
  return ::access(std::filesystem::absolute(path).parent_path().c_str(), W_OK) != 0;
}

// Commits in a WAL file that the main file lacks (an immutable reader would not see them).
bool wal_holds_commits(const std::string& path) {
  std::error_code error;
  const std::string wal = path + "-wal";
  return std::filesystem::exists(wal, error) && std::filesystem::file_size(wal, error) > 0;
}

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// PRAGMAs that only report, whatever their argument (a table's or an index's name).
const std::set<std::string> kReportingPragmasWithArgument = {
    "table_info",       "table_xinfo",       "index_list",      "index_info", "index_xinfo",
    "foreign_key_list", "foreign_key_check", "integrity_check", "quick_check"};

bool reporting_pragma_with_argument(const std::string& name) {
  return kReportingPragmasWithArgument.count(name) > 0;
}

// PRAGMAs that report when given no argument (with one, most of them change a setting).
const std::set<std::string> kReportingPragmas = {
    "database_list",   "collation_list", "function_list",  "module_list",    "pragma_list",
    "compile_options", "user_version",   "schema_version", "application_id", "page_count",
    "page_size",       "freelist_count", "journal_mode",   "encoding",       "data_version"};

bool reporting_pragma(const std::string& name) {
  return kReportingPragmas.count(name) > 0;
}

extern "C" int authorize_reads(void*, int action, const char* first, const char* second,
                               const char*, const char*) {
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_FUNCTION:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_PRAGMA: {
      std::string name = first ? first : "";
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (reporting_pragma_with_argument(name) || (!second && reporting_pragma(name)))
        return SQLITE_OK;
      return SQLITE_DENY;
    }
    default:
      return SQLITE_DENY;
  }
}

extern "C" int past_deadline(void* deadline) {
  return steady_seconds() > *static_cast<const double*>(deadline) ? 1 : 0;
}

// Past spaces, `;`, `-- ...` and `/* ... */` comments: where a next statement would start.
const char* skip_blanks_and_comments(const char* p) {
  while (p && *p) {
    if (std::isspace(static_cast<unsigned char>(*p)) || *p == ';') {
      ++p;
    } else if (p[0] == '-' && p[1] == '-') {
      while (*p && *p != '\n') ++p;
    } else if (p[0] == '/' && p[1] == '*') {
      const char* end = std::strstr(p + 2, "*/");
      if (!end) return p + std::strlen(p);  // SQLite reads an open comment to the end too
      p = end + 2;
    } else {
      break;
    }
  }
  return p;
}

[[noreturn]] void throw_error(sqlite3* db, const std::string& path, const std::string& doing) {
  const int code = db ? sqlite3_extended_errcode(db) : SQLITE_ERROR;
  std::string reason = db ? sqlite3_errmsg(db) : "out of memory";
  if ((code & 0xff) == SQLITE_NOTADB || (code & 0xff) == SQLITE_CORRUPT)
    reason +=
        " (the file is damaged or not a sweep database; move it away, or pass --db; to "
        "recover what a damaged one holds: `sqlite3 " +
        path + " .recover | sqlite3 recovered.db`)";
  if ((code & 0xff) == SQLITE_AUTH)
    reason +=
        " (a readonly connection: it runs SELECT, WITH ... SELECT and PRAGMAs that report; no "
        "ATTACH, VACUUM, writes or settings)";
  if ((code & 0xff) == SQLITE_INTERRUPT) reason += " (the query ran past its --timeout)";
  if ((code & 0xff) == SQLITE_READONLY || (code & 0xff) == SQLITE_CANTOPEN ||
      (code & 0xff) == SQLITE_PERM)
    reason += " (check that the file and its folder exist and are writable)";
  throw StoreError(path + ": " + doing + ": " + reason);
}

}  // namespace

SqliteStatement::SqliteStatement(sqlite3* db, std::string_view sql, const std::string& path)
    : db_(db), path_(&path), sql_(sql) {
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &statement_, &tail) !=
      SQLITE_OK)
    throw_error(db, path, "SQL error");
  // A second statement after the first would be silently ignored; refuse it instead.
  // Spaces, semicolons and comments after it are no statement.
  tail = skip_blanks_and_comments(tail);
  if (tail && *tail) {
    sqlite3_finalize(statement_);
    statement_ = nullptr;
    throw StoreError(path + ": one SQL statement at a time; found more after the first: \"" +
                     std::string(tail).substr(0, 40) + "\"");
  }
  if (!statement_) throw StoreError(path + ": empty SQL statement");
}

SqliteStatement::~SqliteStatement() {
  if (statement_) sqlite3_finalize(statement_);
}

SqliteStatement::SqliteStatement(SqliteStatement&& other) noexcept
    : db_(other.db_),
      statement_(other.statement_),
      path_(other.path_),
      sql_(std::move(other.sql_)) {
  other.statement_ = nullptr;
}

SqliteStatement& SqliteStatement::bind(int index, double value) {
  if (sqlite3_bind_double(statement_, index, value) != SQLITE_OK) throw_error(db_, *path_, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(statement_, index, value) != SQLITE_OK) throw_error(db_, *path_, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, const std::string& value) {
  if (sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()),
                        SQLITE_TRANSIENT) != SQLITE_OK)
    throw_error(db_, *path_, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, const std::vector<std::uint8_t>& blob) {
  if (sqlite3_bind_blob64(statement_, index, blob.data(), blob.size(), SQLITE_TRANSIENT) !=
      SQLITE_OK)
    throw_error(db_, *path_, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, std::optional<double> value) {
  return value ? bind(index, *value) : bind_null(index);
}

SqliteStatement& SqliteStatement::bind_null(int index) {
  if (sqlite3_bind_null(statement_, index) != SQLITE_OK) throw_error(db_, *path_, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind_or_null(int index, const std::string& value) {
  return value.empty() ? bind_null(index) : bind(index, value);
}

int SqliteStatement::parameter(const std::string& name) const {
  const int index = sqlite3_bind_parameter_index(statement_, name.c_str());
  if (index == 0)
    throw StoreError(*path_ + ": no SQL parameter " + name + " in: " + sql_.substr(0, 200));
  return index;
}

int SqliteStatement::column_type(int index) const {
  return sqlite3_column_type(statement_, index);
}

bool SqliteStatement::step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw_error(db_, *path_, "query failed");
}

void SqliteStatement::run() {
  while (step()) {
  }
  reset();
}

void SqliteStatement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

int SqliteStatement::columns() const {
  return sqlite3_column_count(statement_);
}

std::string SqliteStatement::column_name(int index) const {
  return sqlite3_column_name(statement_, index);
}

bool SqliteStatement::is_null(int index) const {
  return sqlite3_column_type(statement_, index) == SQLITE_NULL;
}

bool SqliteStatement::is_blob(int index) const {
  return sqlite3_column_type(statement_, index) == SQLITE_BLOB;
}

double SqliteStatement::column_double(int index) const {
  return sqlite3_column_double(statement_, index);
}

std::int64_t SqliteStatement::column_int(int index) const {
  return sqlite3_column_int64(statement_, index);
}

std::string SqliteStatement::column_text(int index) const {
  const unsigned char* text = sqlite3_column_text(statement_, index);
  return text ? std::string(reinterpret_cast<const char*>(text),
                            static_cast<std::size_t>(sqlite3_column_bytes(statement_, index)))
              : std::string();
}

std::string SqliteStatement::column_text_exact(int index) const {
  if (column_type(index) != SQLITE_FLOAT) return column_text(index);
  const double value = column_double(index);
  if (!std::isfinite(value)) return column_text(index);
  char text[64];
  const auto [end, error] = std::to_chars(text, text + sizeof text, value);
  if (error != std::errc()) return column_text(index);
  std::string out(text, end);
  if (out.find_first_of(".e") == std::string::npos) out += ".0";  // a REAL looks like one
  return out;
}

std::size_t SqliteStatement::column_bytes(int index) const {
  return static_cast<std::size_t>(sqlite3_column_bytes(statement_, index));
}

std::vector<std::uint8_t> SqliteStatement::column_blob(int index) const {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(statement_, index));
  const int size = sqlite3_column_bytes(statement_, index);
  return data ? std::vector<std::uint8_t>(data, data + size) : std::vector<std::uint8_t>();
}

SqliteConnection::SqliteConnection(const std::string& path, int flags) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    std::string reason = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot open the database: " + reason +
                     ((flags & SQLITE_OPEN_CREATE)
                          ? " (check that its folder exists and is writable)"
                          : " (no database there yet? `sweep run` makes it)"));
  }
  sqlite3_extended_result_codes(db_, 1);
  // Another process may hold the write lock for a moment (a reader, a checkpoint).
  sqlite3_busy_timeout(db_, 10000);
}

SqliteConnection::~SqliteConnection() {
  sqlite3_close(db_);
}

void SqliteConnection::execute(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    sqlite3_free(message);
    throw_error(db_, path_, "SQL error");
  }
}

void SqliteConnection::allow_reads_only() {
  int on = 0;
  if (sqlite3_db_config(db_, SQLITE_DBCONFIG_DEFENSIVE, 1, &on) != SQLITE_OK || on != 1)
    throw StoreError(path_ + ": cannot make the connection defensive");
  // The reporting PRAGMAs' table-valued forms (SELECT * FROM pragma_table_info('runs')) are
  // made once, before the guard: making one declares a virtual table, which the guard would
  // see as a write to the schema. Using them later is a PRAGMA the guard allows.
  const auto warm = [&](const std::string& sql) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK)
      sqlite3_step(statement);
    sqlite3_finalize(statement);
  };
  for (const std::string& name : kReportingPragmasWithArgument)
    warm("SELECT * FROM pragma_" + name + "('sqlite_master') LIMIT 0");
  for (const std::string& name : kReportingPragmas)
    warm("SELECT * FROM pragma_" + name + " LIMIT 0");
  sqlite3_set_authorizer(db_, authorize_reads, nullptr);
}

void SqliteConnection::set_deadline(double seconds) {
  if (seconds <= 0) {
    sqlite3_progress_handler(db_, 0, nullptr, nullptr);
    return;
  }
  deadline_ = steady_seconds() + seconds;
  sqlite3_progress_handler(db_, 10000, past_deadline, &deadline_);
}

SqliteTransaction::SqliteTransaction(SqliteConnection& connection) : connection_(connection) {
  connection_.execute("BEGIN IMMEDIATE");
}

SqliteTransaction::~SqliteTransaction() {
  if (!done_) sqlite3_exec(connection_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void SqliteTransaction::commit() {
  connection_.execute("COMMIT");
  done_ = true;
}

std::unique_ptr<SqliteConnection> open_for_reading(const std::string& path, int flags) {
  if (std::filesystem::exists(path) && on_read_only_storage(path)) {
    if (wal_holds_commits(path))
      throw StoreError(path + ": on read-only storage with commits still in " + path +
                       "-wal (a `sweep run` did not end cleanly), which a reader cannot "
                       "replay here; copy both files to writable storage and read them there");
    return std::make_unique<SqliteConnection>(file_uri(path),
                                              SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | flags);
  }
  return std::make_unique<SqliteConnection>(path, SQLITE_OPEN_READONLY | flags);
}

// PRAGMA quick_check's findings (every page's structure, not the indexes' contents), or ""
// when there are none; a page too damaged to be walked is one of them.
std::string quick_check_problems(SqliteConnection& db) {
  std::string problems;
  int count = 0;
  try {
    SqliteStatement q = db.prepare("PRAGMA quick_check");
    while (q.step()) {
      std::string line = q.column_text(0);
      if (line == "ok") continue;
      std::replace(line.begin(), line.end(), '\n', ' ');
      if (++count <= 3) problems += (problems.empty() ? "" : "; ") + line;
    }
  } catch (const StoreError& error) {
    problems += (problems.empty() ? "" : "; ") + std::string(error.what());
    ++count;
  }
  return count > 3 ? problems + "; ..." : problems;
}

}  // namespace sweep::orchestrator
