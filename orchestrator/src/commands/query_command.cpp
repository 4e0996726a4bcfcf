#include "sweep/orchestrator/commands/query_command.hpp"

#include <algorithm>
#include <optional>
#include <ostream>
#include <vector>

#include "damage_warning.hpp"
#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {
namespace {

std::string csv_field(const std::optional<std::string>& value) {
  if (!value) return "";
  const std::string& v = *value;
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string quoted = "\"";
  for (char c : v) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

int run_query(const std::string& db_path, const std::string& sql, bool csv, std::ostream& out,
              std::ostream& err, double timeout_s) {
  try {
    check_database_path(db_path);
    Store store(db_path, Store::Access::read_only);
    warn_if_damaged(store, db_path, err);
    store.set_query_timeout(timeout_s);
    using Row = std::vector<std::optional<std::string>>;
    std::size_t rows = 0;
    if (csv) {
      const auto print = [&](const Row& row) {
        for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csv_field(row[c]);
        out << "\n";
      };
      store.query(
          sql,
          [&](const std::vector<std::string>& columns) {
            print(Row(columns.begin(), columns.end()));
          },
          [&](const Row& row) {
            print(row);
            ++rows;
          });
      return 0;
    }
    // Aligned: the column widths from the first rows; later rows stream past (a longer
    // value only shifts its line), so the answer is never held whole in memory.
    constexpr std::size_t kRowsMeasured = 1000;
    Row header;
    std::vector<Row> first;
    std::vector<std::size_t> width;
    bool flushed = false;
    const auto print_row = [&](const Row& row) {
      for (std::size_t c = 0; c < row.size(); ++c) {
        const std::string text = row[c] ? *row[c] : "NULL";
        out << (c ? "  " : "") << text;
        if (c + 1 < row.size() && text.size() < width[c])
          out << std::string(width[c] - text.size(), ' ');
      }
      out << "\n";
    };
    const auto flush = [&] {
      flushed = true;
      for (const Row& row : first)
        for (std::size_t c = 0; c < row.size(); ++c)
          width[c] = std::max(width[c], row[c] ? row[c]->size() : 4);
      print_row(header);
      Row rule;
      for (std::size_t w : width) rule.emplace_back(std::string(w, '-'));
      print_row(rule);
      for (const Row& row : first) print_row(row);
      first.clear();
    };
    store.query(
        sql,
        [&](const std::vector<std::string>& columns) {
          header.assign(columns.begin(), columns.end());
          for (const std::string& name : columns) width.push_back(name.size());
        },
        [&](const Row& row) {
          ++rows;
          if (flushed) return print_row(row);
          first.push_back(row);
          if (first.size() == kRowsMeasured) flush();
        });
    if (!flushed) flush();
    out << "(" << rows << " row" << (rows == 1 ? "" : "s") << ")\n";
    return 0;
  } catch (const StoreError& error) {
    const std::string what = error.what();
    if (what.find("readonly") != std::string::npos ||
        what.find("not authorized") != std::string::npos)
      err << "error: `sweep query` opens the database read-only by design, so that no query "
             "can change a study's results (SQLite: "
          << what
          << "); `sweep run` is the one writer. To experiment, query a copy: sqlite3 COPY.db\n";
    else
      err << "error: " << what << "\n";
    return 2;
  }
}

}  // namespace sweep::orchestrator
