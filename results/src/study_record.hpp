#pragma once
// What a study's README and HTML report say about where its numbers came from: the study
// as read (its parameters), when it was registered and last written, the engines and builds
// that ran its runs, and every run with the parameters that vary, its status, Vavg and
// runtime. Read from the studies, runs, study_runs, results and run_provenance tables.

#include <string>
#include <vector>

#include "sweep/results/results_database.hpp"

namespace sweep::results {

/// One build that ran some of the study's runs (run_provenance), or one engine version.
struct BuildCount {
  std::string text;  ///< "sweep 0.1.0 (...), git abc123 (dirty), GNU 12.2.0, x86-64-v4, CPU"
  long runs = 0;
};

struct RecordedRun {
  std::string run_id, status, direction;
  std::vector<std::string> values;  ///< of StudyRecord::varying, in that order ("" if absent)
  double Vavg = 0;                  ///< NaN when the run has no result (or is a slurry)
  double wall_s = 0;                ///< NaN when it never finished
};

struct StudyRecord {
  std::string file, created, updated;
  std::string study_json;            ///< the study as read, indented
  std::vector<BuildCount> engines;   ///< runs.engine_version, with how many runs each
  std::vector<BuildCount> builds;    ///< run_provenance of the done runs
  std::vector<std::string> varying;  ///< config keys that differ between runs (model.Cv)
  std::vector<RecordedRun> runs;     ///< in the order the study lists them
  std::string first_started, last_finished;
  double total_wall_s = 0;  ///< sum over the finished runs
  long timed_runs = 0;      ///< runs with a wall time
};

/// The record of `study` (a name the studies table holds).
StudyRecord read_study_record(const ResultsDatabase& db, const std::string& study);

/// The markdown sections "Provenance", "Parameters" (the study file as read) and "Runs" (a
/// table of every run and the runtimes).
std::string provenance_markdown(const StudyRecord& record);
std::string runs_markdown(const StudyRecord& record);

}  // namespace sweep::results
