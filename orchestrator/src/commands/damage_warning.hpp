#pragma once
// What `sweep status` and `sweep query` say about a damaged database before they go on
// (`sweep run` refuses one).

#include <iosfwd>
#include <string>

namespace sweep::orchestrator {

class Store;

/// Warns on `err` when `store` fails SQLite's quick_check, with the command that recovers it.
void warn_if_damaged(Store& store, const std::string& db_path, std::ostream& err);

}  // namespace sweep::orchestrator
