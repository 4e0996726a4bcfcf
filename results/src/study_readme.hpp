#pragma once
// OUT/<study>/README.md: what was drawn, from which rows, and the critical points found.

#include <optional>
#include <string>
#include <vector>

#include "study_record.hpp"
#include "sweep/orchestrator/config/run_config.hpp"
#include "sweep/results/figure.hpp"
#include "sweep/results/hysteresis_figures.hpp"
#include "sweep/results/run_figures.hpp"

namespace sweep::results {

struct ReadmeFigure {
  const Figure* figure = nullptr;
  std::string image;         ///< file name of the image beside the README
  std::string not_rendered;  ///< why there is no image ("" when there is)
};

struct StudyReadme {
  std::string study, kind, description, db_path;
  orchestrator::ScenarioKind scenario = orchestrator::ScenarioKind::crowd;
  std::vector<std::pair<std::string, long>> runs_by_status;
  std::optional<CriticalPointAnalysis> critical_points;
  std::vector<ChosenRun> chosen_runs;
  std::vector<std::string> skipped_runs;
  std::vector<ReadmeFigure> figures;
  std::optional<StudyRecord> record;  ///< provenance, parameters, every run and its runtime

  std::string markdown() const;
};

}  // namespace sweep::results
