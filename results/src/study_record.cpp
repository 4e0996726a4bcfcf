#include "study_record.hpp"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sweep/orchestrator/config/text_format.hpp"
#include "sweep/results/figure.hpp"

namespace sweep::results {
namespace {

const char* const kStudySql = R"sql(SELECT COALESCE(file, '') AS file, created, updated,
       study_json
FROM studies WHERE name = ?1)sql";

const char* const kRunsSql = R"sql(SELECT r.run_id, r.status, COALESCE(sr.direction, '') AS
       direction, r.config_json, r.engine_version, r.started, r.finished, r.wall_s, res.Vavg
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
LEFT JOIN results res ON res.run_id = r.run_id
WHERE sr.study = ?1
ORDER BY sr.branch, sr.position, r.created, r.run_id)sql";

const char* const kBuildsSql = R"sql(SELECT p.sweep_version, p.git_revision, p.git_dirty,
       p.compiler, p.kernel, p.cpu, COUNT(*) AS runs
FROM study_runs sr JOIN run_provenance p ON p.run_id = sr.run_id
WHERE sr.study = ?1
GROUP BY p.sweep_version, p.git_revision, p.git_dirty, p.compiler, p.kernel, p.cpu
ORDER BY runs DESC, p.git_revision)sql";

// "model.Cv" -> its value as text, for every leaf of a run's config.
void flatten(const nlohmann::json& j, const std::string& path,
             std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      flatten(value, path.empty() ? key : path + "." + key, out);
  } else if (j.is_number()) {
    out[path] = display_number(j.get<double>(), 6);
  } else if (j.is_string()) {
    out[path] = j.get<std::string>();
  } else {
    out[path] = j.dump();
  }
}

// A markdown table cell: pipes escaped, so that a value cannot split the row.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

StudyRecord read_study_record(const ResultsDatabase& db, const std::string& study) {
  StudyRecord record;
  const SqlRows s = db.query(kStudySql, {study});
  if (!s.empty()) {
    record.file = s.text(0, "file");
    record.created = s.text(0, "created");
    record.updated = s.text(0, "updated");
    const std::string text = s.text(0, "study_json");
    const nlohmann::json parsed = nlohmann::json::parse(text, nullptr, false);
    record.study_json = parsed.is_discarded() ? text : parsed.dump(2);
  }

  const SqlRows rows = db.query(kRunsSql, {study});
  std::vector<std::map<std::string, std::string>> configs;
  std::map<std::string, long> engines;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::map<std::string, std::string> flat;
    const nlohmann::json config =
        nlohmann::json::parse(rows.text(i, "config_json"), nullptr, false);
    if (!config.is_discarded()) flatten(config, "", flat);
    configs.push_back(std::move(flat));
    engines[rows.text(i, "engine_version")] += 1;
    RecordedRun run;
    run.run_id = rows.text(i, "run_id");
    run.status = rows.text(i, "status");
    run.direction = rows.text(i, "direction");
    run.Vavg = rows.number_or_nan(i, "Vavg");
    run.wall_s = rows.number_or_nan(i, "wall_s");
    if (std::isfinite(run.wall_s)) {
      record.total_wall_s += run.wall_s;
      ++record.timed_runs;
    }
    const std::string started = rows.text(i, "started"), finished = rows.text(i, "finished");
    if (!started.empty() && (record.first_started.empty() || started < record.first_started))
      record.first_started = started;
    if (finished > record.last_finished) record.last_finished = finished;
    record.runs.push_back(std::move(run));
  }
  for (const auto& [version, n] : engines) record.engines.push_back({version, n});

  // The keys whose values differ between runs (or that some runs lack): the parameters the
  // study sweeps, whatever its kind.
  std::map<std::string, bool> keys;
  for (const auto& flat : configs)
    for (const auto& [key, value] : flat) keys.emplace(key, false);
  for (auto& [key, varies] : keys)
    for (const auto& flat : configs) {
      const auto it = flat.find(key);
      const auto first = configs.front().find(key);
      if (it == flat.end() || first == configs.front().end() || it->second != first->second)
        varies = true;
    }
  for (const auto& [key, varies] : keys)
    if (varies) record.varying.push_back(key);
  for (std::size_t i = 0; i < record.runs.size(); ++i)
    for (const std::string& key : record.varying) {
      const auto it = configs[i].find(key);
      record.runs[i].values.push_back(it == configs[i].end() ? "" : it->second);
    }

  const SqlRows builds = db.query(kBuildsSql, {study});
  for (std::size_t i = 0; i < builds.size(); ++i) {
    const std::string dirty = builds.is_null(i, "git_dirty") ? " (clean or dirty: unknown)"
                              : builds.number(i, "git_dirty").value_or(0) != 0 ? " (dirty)"
                                                                               : "";
    record.builds.push_back({builds.text(i, "sweep_version") + ", git " +
                                 builds.text(i, "git_revision") + dirty + ", " +
                                 builds.text(i, "compiler") + ", kernel " +
                                 builds.text(i, "kernel") + ", " + builds.text(i, "cpu"),
                             static_cast<long>(builds.number(i, "runs").value_or(0))});
  }
  return record;
}

std::string provenance_markdown(const StudyRecord& record) {
  std::ostringstream md;
  md << "## Provenance\n\n";
  if (!record.file.empty()) md << "- Study file: `" << record.file << "`\n";
  md << "- Registered " << record.created << ", last written " << record.updated << "\n";
  for (const BuildCount& e : record.engines)
    md << "- Engine: " << e.text << " (" << e.runs << " run" << (e.runs == 1 ? "" : "s") << ")\n";
  for (const BuildCount& b : record.builds)
    md << "- Build: " << b.text << " (" << b.runs << " finished run" << (b.runs == 1 ? "" : "s")
       << ")\n";
  if (record.builds.empty()) md << "- Build: no finished run yet (`run_provenance` is empty)\n";
  if (record.timed_runs > 0)
    md << "- Runtime: " << orchestrator::format_duration(record.total_wall_s) << " of running over "
       << record.timed_runs << " run" << (record.timed_runs == 1 ? "" : "s")
       << " (the sum of their wall times), first started " << record.first_started
       << ", last finished " << record.last_finished << "\n";
  md << "\n## Parameters\n\nThe study as read (after any `--set`):\n\n```json\n"
     << record.study_json << "\n```\n\n";
  return md.str();
}

std::string runs_markdown(const StudyRecord& record) {
  std::ostringstream md;
  md << "## Runs\n\nEvery run of the study";
  if (!record.varying.empty()) md << ", with the run settings that differ between them";
  md << " (runtime: the run's wall time).\n\n| run id | ";
  for (const std::string& key : record.varying) md << cell(key) << " | ";
  md << "direction | status | Vavg | runtime |\n|---|";
  for (std::size_t k = 0; k < record.varying.size(); ++k) md << "---|";
  md << "---|---|---|---|\n";
  for (const RecordedRun& run : record.runs) {
    md << "| `" << run.run_id << "` | ";
    for (const std::string& value : run.values) md << cell(value) << " | ";
    md << (run.direction.empty() ? "-" : run.direction) << " | " << run.status << " | "
       << display_number(run.Vavg, 3) << " | "
       << (std::isfinite(run.wall_s) ? orchestrator::format_duration(run.wall_s) : std::string("-"))
       << " |\n";
  }
  md << "\n";
  return md.str();
}

}  // namespace sweep::results
