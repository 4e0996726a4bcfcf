#pragma once
// `sweep query`: one SQL statement on a database opened read-only (apps/ only parses the
// arguments and calls this).

#include <iosfwd>
#include <string>

namespace sweep::orchestrator {

/// One SQL statement on the database opened read-only (a connection that reads only,
/// whatever the SQL); an aligned table or CSV, rows printed as they come. A statement still
/// running after `timeout_s` seconds (0: no limit) is stopped with exit code 2.
int run_query(const std::string& db_path, const std::string& sql, bool csv, std::ostream& out,
              std::ostream& err, double timeout_s = 0);

}  // namespace sweep::orchestrator
