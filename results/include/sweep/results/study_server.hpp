#pragma once
// `sweep serve`: a small web server over a results database, opened read-only, for looking
// at studies while `sweep run` writes them: the studies and their progress (refreshing from
// /api/status every few seconds), a run table filtered by study, status and parameters, a
// run's config and provenance, and the figures `sweep plot` draws (drawn on request into a
// temporary folder, again when the study has moved on).

#include <iosfwd>
#include <string>

#include "sweep/orchestrator/store/database_path.hpp"

namespace sweep::results {

struct ServeOptions {
  std::string db_path = orchestrator::kDefaultDatabasePath;
  std::string host = "127.0.0.1";  ///< only this machine, unless asked otherwise
  int port = 8080;                 ///< 0: any free port (the one taken is printed)
  double refresh_s = 3;            ///< how often the pages fetch /api/status
  std::string gnuplot;             ///< gnuplot's path; empty: search PATH
};

/// Serves until SIGINT or SIGTERM. Prints "serving http://HOST:PORT/" (flushed) once
/// listening. Returns the exit code: 0 after a signal, 2 for an unusable database or a port
/// that cannot be bound.
int serve_studies(const ServeOptions& options, std::ostream& out, std::ostream& err);

}  // namespace sweep::results
