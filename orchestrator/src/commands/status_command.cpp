#include "sweep/orchestrator/commands/status_command.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <utility>
#include <vector>

#include "damage_warning.hpp"
#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/orchestrator/graph/cost_estimate.hpp"
#include "sweep/orchestrator/store/database_path.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/orchestrator/studies/study_kinds.hpp"
#include "writer_lock.hpp"

namespace sweep::orchestrator {
namespace {

using nlohmann::json;

std::string sql_text(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

double number(const std::optional<std::string>& cell) {
  return cell ? std::atof(cell->c_str()) : 0.0;
}

// Runs of the study, as the expanded study file has them, and the dynamic runs it may add.
struct Plan {
  long planned = 0;
  Study::DynamicEstimate dynamic;
  double dynamic_steps_each = 0;  ///< expected agent-steps of one dynamic run
};

std::optional<Plan> plan_of(Store& store, const std::string& name) {
  const QueryTable t =
      store.query("SELECT study_json, file FROM studies WHERE name = " + sql_text(name));
  if (t.rows.empty() || !t.rows[0][0]) return std::nullopt;
  try {
    const std::unique_ptr<Study> study =
        parse_study(json::parse(*t.rows[0][0]), t.rows[0][1].value_or(name));
    const RunGraph graph =
        study->expand([&](const std::string& run_id) { return store.done_run_config(run_id); });
    Plan plan;
    for (const RunNode& node : graph.nodes())
      if (!node.external) ++plan.planned;
    plan.dynamic = study->dynamic_estimate(graph);
    double sum = 0;
    for (const RunConfig& config : plan.dynamic.configs)
      sum += run_cost(config).expected_particle_steps();
    if (!plan.dynamic.configs.empty()) plan.dynamic_steps_each = sum / plan.dynamic.configs.size();
    return plan;
  } catch (const std::exception&) {
    return std::nullopt;  // the study file's base or files are gone: counts only
  }
}

// Agent-steps per wall second of the study's done runs over the time any of them was in
// flight (the union of their [started, finished] spans): parallel runs count, idle gaps
// between sessions do not. 0 when no done run has its times.
double throughput(Store& store, const std::string& name) {
  const QueryTable t = store.query(
      "SELECT julianday(r.started), julianday(r.finished), 1.0 * r.steps * r.N FROM runs r "
      "JOIN study_runs sr ON sr.run_id = r.run_id WHERE sr.study = " +
      sql_text(name) +
      " AND r.status = 'done' AND r.started IS NOT NULL AND r.finished IS NOT NULL "
      "ORDER BY julianday(r.started)");
  double work = 0, busy_days = 0, end = -1e300;
  for (const auto& row : t.rows) {
    const double a = number(row[0]), b = number(row[1]);
    work += number(row[2]);
    if (b <= end) continue;
    busy_days += b - std::max(a, end);
    end = b;
  }
  const double busy_s = busy_days * 86400.0;
  return busy_s > 0 ? work / busy_s : 0;
}

std::string last_activity(Store& store, const std::string& name) {
  const std::string members =
      "(SELECT run_id FROM study_runs WHERE study = " + sql_text(name) + ")";
  const QueryTable t = store.query(
      "SELECT MAX(t) FROM (SELECT updated AS t FROM studies WHERE name = " + sql_text(name) +
      " UNION ALL SELECT MAX(started) FROM runs WHERE run_id IN " + members +
      " UNION ALL SELECT MAX(finished) FROM runs WHERE run_id IN " + members +
      " UNION ALL SELECT MAX(written) FROM checkpoints WHERE run_id IN " + members + ")");
  return t.rows.empty() ? "" : t.rows[0][0].value_or("");
}

json study_json(Store& store, const StudyProgress& p, bool active) {
  const auto raw = [&](const char* status) {
    auto it = p.runs_by_status.find(status);
    return it == p.runs_by_status.end() ? 0L : it->second;
  };
  json runs = json::object();
  // Rows left 'running' by a process that is gone are runs waiting to resume.
  runs["done"] = raw("done");
  runs["running"] = active ? raw("running") : 0L;
  runs["pending"] = raw("pending") + (active ? 0L : raw("running"));
  runs["failed"] = raw("failed");
  runs["blocked"] = raw("blocked");

  // Work left: the estimate of the runs that will still run (not the failed or blocked).
  const QueryTable left = store.query(
      "SELECT SUM(r.est_particle_steps) FROM runs r JOIN study_runs sr ON sr.run_id = "
      "r.run_id WHERE sr.study = " +
      sql_text(p.name) + " AND r.status IN ('pending', 'running')");
  const double left_steps = left.rows.empty() ? 0 : number(left.rows[0][0]);

  json s = {{"name", p.name},
            {"kind", p.kind},
            {"runs", runs},
            {"registered", p.total},
            {"registered_at", p.updated},
            {"updated", last_activity(store, p.name)}};
  double left_at_most = left_steps;
  double left_expected = left_steps;  // with the dynamic runs a study expects (not a bound)
  const std::optional<Plan> plan = plan_of(store, p.name);
  if (plan) {
    s["planned"] = plan->planned;
    s["dynamic"] = {
        {"runs", plan->dynamic.runs}, {"bound", plan->dynamic.bound}, {"noun", plan->dynamic.noun}};
    // Dynamic runs not created yet, each at what the study's estimate says it costs. They
    // come only while runs are left: a study with none pending or running is finished (a
    // refinement adds its runs as the ones before it finish).
    const bool finished = runs["pending"].get<long>() + runs["running"].get<long>() == 0;
    const long at_most =
        finished ? p.total
                 : std::max(plan->planned + static_cast<long>(plan->dynamic.runs), p.total);
    s["at_most"] = at_most;
    const long to_come = at_most - p.total;
    left_at_most += to_come * plan->dynamic_steps_each;
    // A bisection's probes are an expectation, so the ETA counts them; a refinement's runs
    // are an upper bound, which only the "at most" figures count.
    if (plan->dynamic.bound == "expected") left_expected = left_at_most;
  } else {
    s["planned"] = nullptr;
    s["dynamic"] = nullptr;
    s["at_most"] = nullptr;
  }
  s["work"] = {{"done_agent_steps", p.done_particle_steps},
               {"left_agent_steps", left_steps},
               {"left_expected_agent_steps", left_expected},
               {"left_at_most_agent_steps", left_at_most}};
  const double rate = throughput(store, p.name);
  s["throughput_agent_steps_per_s"] = rate > 0 ? json(rate) : json(nullptr);
  const bool any_left = left_at_most > 0;
  s["eta_s"] = rate > 0 && any_left ? json(left_expected / rate) : json(nullptr);
  s["eta_at_most_s"] = rate > 0 && any_left ? json(left_at_most / rate) : json(nullptr);
  return s;
}

void print_text(const json& status, std::ostream& out) {
  const bool active = status["writer_active"].get<bool>();
  out << status["database"].get<std::string>() << ": "
      << (active ? "a `sweep run` is writing to it now" : "no `sweep run` active") << "\n";
  for (const json& s : status["studies"]) {
    const json& r = s["runs"];
    out << s["name"].get<std::string>() << " (" << s["kind"].get<std::string>()
        << "): " << r["done"] << "/" << s["registered"] << " done";
    const json& dyn = s["dynamic"];
    if (!dyn.is_null() && dyn["runs"].get<long>() > 0) {
      const long added = s["registered"].get<long>() - s["planned"].get<long>();
      if (s["at_most"] == s["registered"])  // finished: no more to come
        out << " (" << s["planned"] << " planned + " << added << " "
            << dyn["noun"].get<std::string>() << ")";
      else
        out << " (" << s["planned"] << " planned + " << dyn["bound"].get<std::string>() << " "
            << dyn["runs"] << " " << dyn["noun"].get<std::string>() << ": " << s["at_most"]
            << " in all)";
    }
    out << ", " << r["running"] << " running, " << r["pending"] << " pending, " << r["failed"]
        << " failed, " << r["blocked"] << " blocked\n";
    const json& w = s["work"];
    const double done = w["done_agent_steps"], left = w["left_expected_agent_steps"],
                 most = w["left_at_most_agent_steps"];
    if (done + most > 0) {
      char line[200];
      std::snprintf(line, sizeof line, "  work: %.0f%% of %s agent-steps (estimated)",
                    100 * done / (done + left), format_scientific(done + left).c_str());
      out << line;
      if (most > left) out << ", at most " << format_scientific(done + most);
      if (!s["eta_s"].is_null()) {
        out << "; ETA " << format_duration(s["eta_s"].get<double>());
        if (most > left) out << ", at most " << format_duration(s["eta_at_most_s"].get<double>());
        out << (active ? "" : " once resumed")
            << " (at the study's measured rate, parallel runs included)";
      }
      out << "\n";
    }
    out << "  updated " << s["updated"].get<std::string>() << "\n";
  }
}

}  // namespace

json study_status_json(Store& store, const std::string& db_path, const std::string& study) {
  const bool active = writer_active(db_path);
  json out = {{"database", db_path}, {"writer_active", active}, {"studies", json::array()}};
  for (const StudyProgress& p : store.progress(study))
    out["studies"].push_back(study_json(store, p, active));
  return out;
}

int show_status(const std::string& db_path, const std::string& study, std::ostream& out,
                std::ostream& err, bool json_output) {
  try {
    check_database_path(db_path);
    // Asked before SQLite opens the file (writer_active keeps its descriptor open, so that
    // no close drops SQLite's POSIX locks, which belong to the process).
    writer_active(db_path);
    Store store(db_path, Store::Access::read_only);
    const json status = study_status_json(store, db_path, study);
    if (status["studies"].empty() && !study.empty()) {
      err << "error: no study named '" << study << "' in " << db_path;
      std::string known;
      for (const StudyProgress& p : store.progress()) known += (known.empty() ? "" : ", ") + p.name;
      err << (known.empty() ? "" : "; known studies: " + known) << "\n";
      return 2;
    }
    if (!status["studies"].empty()) warn_if_damaged(store, db_path, err);  // on stderr
    if (json_output) {
      out << status.dump(2) << "\n";
      return 0;
    }
    if (status["studies"].empty()) {
      out << db_path << ": no studies yet\n";
      return 0;
    }
    print_text(status, out);
    return 0;
  } catch (const StoreError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  }
}

}  // namespace sweep::orchestrator
