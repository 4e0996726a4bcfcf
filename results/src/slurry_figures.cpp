#include "sweep/results/slurry_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "drum_regime_order.hpp"
#include "seed_spread.hpp"

namespace sweep::results {

namespace {

const char* const kSlurryRunsSql = R"sql(SELECT r.run_id, r.Cv, s.scenario, s.Fr, s.rpm,
       s.H_over_h, res.regime, res.froude,
       EXISTS (SELECT 1 FROM final_states f WHERE f.run_id = r.run_id) AS has_state,
       json_remove(r.config_json, '$.scenario.seed') AS point
FROM study_runs sr
JOIN runs r ON r.run_id = sr.run_id
JOIN slurry_runs s ON s.run_id = r.run_id
JOIN slurry_results res ON res.run_id = r.run_id
WHERE sr.study = ?1 AND r.status = 'done'
ORDER BY r.Cv, s.Fr, s.H_over_h, r.seed, r.run_id)sql";

// The kind of the slurry run in row i (its `scenario` column).
orchestrator::ScenarioKind kind_of(const SqlRows& rows, std::size_t i) {
  const std::string name = rows.text(i, "scenario");
  if (const auto kind = orchestrator::scenario_kind_named(name)) return *kind;
  throw ResultsError("unknown slurry scenario '" + name + "' in the database");
}

std::string slurry_label(const SqlRows& rows, std::size_t i) {
  std::ostringstream label;
  label << "Cv " << display_number(rows.number_or_nan(i, "Cv")) << " Pa s";
  if (kind_of(rows, i) == orchestrator::ScenarioKind::drum)
    label << ", Fr " << display_number(rows.number_or_nan(i, "Fr")) << " ("
          << display_number(rows.number_or_nan(i, "rpm")) << " rpm), " << rows.text(i, "regime");
  else
    label << ", H/h " << display_number(rows.number_or_nan(i, "H_over_h")) << ", Fr "
          << display_number(rows.number_or_nan(i, "froude"));
  label << " (" << rows.text(i, "run_id").substr(0, 8) << ")";
  return label.str();
}

}  // namespace

orchestrator::ScenarioKind study_scenario(const ResultsDatabase& db, const std::string& study) {
  const SqlRows table = db.query(
      "SELECT COUNT(*) AS n FROM sqlite_master WHERE type = 'table' AND name = 'slurry_runs'");
  if (table.number(0, "n").value_or(0) == 0) return orchestrator::ScenarioKind::crowd;
  const SqlRows rows = db.query(
      "SELECT s.scenario FROM study_runs sr JOIN slurry_runs s ON s.run_id = sr.run_id "
      "WHERE sr.study = ?1 LIMIT 1",
      {study});
  return rows.empty() ? orchestrator::ScenarioKind::crowd : kind_of(rows, 0);
}

std::vector<ChosenRun> choose_slurry_runs(const ResultsDatabase& db, const std::string& study,
                                          const std::vector<std::string>& requested,
                                          std::vector<std::string>& skipped) {
  const SqlRows rows = db.query(kSlurryRunsSql, {study});
  std::vector<std::size_t> picked;
  const auto pick = [&picked](std::size_t i) {
    if (std::find(picked.begin(), picked.end(), i) == picked.end()) picked.push_back(i);
  };
  if (!requested.empty()) {
    for (const std::string& id : requested) {
      std::vector<std::size_t> matches;
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (!id.empty() && rows.text(i, "run_id").rfind(id, 0) == 0) matches.push_back(i);
      if (matches.size() == 1)
        pick(matches[0]);
      else
        skipped.push_back(id + (matches.empty() ? " (not a done run of " + study + ")"
                                                : " (prefix of several runs)"));
    }
  } else if (!rows.empty() && kind_of(rows, 0) == orchestrator::ScenarioKind::drum) {
    // A grid point's regime is the one most of its seeds gave (the only one for one seed).
    std::map<std::string, std::vector<std::string>> seeds;
    for (std::size_t i = 0; i < rows.size(); ++i)
      seeds[rows.text(i, "point")].push_back(rows.text(i, "regime"));
    std::map<std::string, std::string> point_regime;
    for (const auto& [point, regimes] : seeds)
      point_regime[point] = majority_of(regimes, regime_order()).label;
    for (const char* regime : kRegimes)
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (point_regime[rows.text(i, "point")] == regime) {
          pick(i);
          break;
        }
  } else if (!rows.empty()) {
    for (std::size_t k : {std::size_t{0}, rows.size() / 2, rows.size() - 1}) pick(k);
  }
  std::vector<ChosenRun> runs;
  for (std::size_t i : picked) runs.push_back({rows.text(i, "run_id"), slurry_label(rows, i), 0});
  return runs;
}

}  // namespace sweep::results
