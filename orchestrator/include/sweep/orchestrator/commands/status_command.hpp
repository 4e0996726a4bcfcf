#pragma once
// `sweep status`: runs by status, progress and ETA of the studies in a database (apps/ only
// parses the arguments and calls this).

#include <iosfwd>
#include <string>

namespace sweep::orchestrator {

/// Runs by status, progress and ETA of every study in the database, or of one. Returns the
/// exit code: 0, or 2 for an unusable database or an unknown study.
int show_status(const std::string& db_path, const std::string& study, std::ostream& out,
                std::ostream& err);

}  // namespace sweep::orchestrator
