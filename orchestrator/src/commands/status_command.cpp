#include "sweep/orchestrator/commands/status_command.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>

#include "damage_warning.hpp"
#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "writer_lock.hpp"

namespace sweep::orchestrator {

int show_status(const std::string& db_path, const std::string& study, std::ostream& out,
                std::ostream& err) {
  try {
    check_database_path(db_path);
    // Asked before SQLite opens the file: closing another descriptor of it later would drop
    // this process's SQLite locks (POSIX locks belong to the process, not the descriptor).
    const bool active = writer_active(db_path);
    Store store(db_path, Store::Access::read_only);
    const std::vector<StudyProgress> studies = store.progress(study);
    if (studies.empty()) {
      if (!study.empty()) {
        err << "error: no study named '" << study << "' in " << db_path;
        std::string known;
        for (const StudyProgress& p : store.progress())
          known += (known.empty() ? "" : ", ") + p.name;
        err << (known.empty() ? "" : "; known studies: " + known) << "\n";
        return 2;
      }
      out << db_path << ": no studies yet\n";
      return 0;
    }
    warn_if_damaged(store, db_path, err);
    out << db_path << ": "
        << (active ? "a `sweep run` is writing to it now" : "no `sweep run` active") << "\n";
    for (const StudyProgress& p : studies) {
      const auto count = [&](const char* status) {
        auto it = p.runs_by_status.find(status);
        // Rows left 'running' by a process that is gone are runs waiting to resume.
        if (!active && std::string(status) == "running") return 0L;
        if (!active && std::string(status) == "pending") {
          auto running = p.runs_by_status.find("running");
          return (it == p.runs_by_status.end() ? 0L : it->second) +
                 (running == p.runs_by_status.end() ? 0L : running->second);
        }
        return it == p.runs_by_status.end() ? 0L : it->second;
      };
      out << p.name << " (" << p.kind << "): " << count("done") << "/" << p.total << " done, "
          << count("running") << " running, " << count("pending") << " pending, " << count("failed")
          << " failed, " << count("blocked") << " blocked\n";
      const double total_work = p.done_particle_steps + p.remaining_particle_steps;
      if (total_work > 0) {
        char line[160];
        std::snprintf(line, sizeof line, "  work: %.0f%% of %s agent-steps (estimated)",
                      100 * p.done_particle_steps / total_work,
                      format_scientific(total_work).c_str());
        out << line;
        if (p.remaining_particle_steps > 0 && p.done_wall_s > 0) {
          // Rate per run from the runs done; as many in parallel as are running now.
          const double rate = p.done_particle_steps / p.done_wall_s;
          const double parallel = std::max(1L, count("running"));
          out << ", ETA " << format_duration(p.remaining_particle_steps / (rate * parallel))
              << (active ? "" : " once resumed (at the rate of one run at a time)");
        }
        out << "\n";
      }
      out << "  updated " << p.updated << "\n";
    }
    return 0;
  } catch (const StoreError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  }
}

}  // namespace sweep::orchestrator
