#pragma once
// A finished run's results, whichever its kind: the crowd's engine::RunResult, or the
// slurry's engine::SlurryResult of a drum or of an incline dam. The scheduler and the store handle
// one of these without asking which kind it is; what differs (the summary a study reacts to, the
// line the progress display prints, the rows the store writes) is decided here and in the store.

#include <optional>
#include <string>
#include <variant>

#include "sweep/engine/run_protocol.hpp"
#include "sweep/engine/slurry.hpp"

namespace sweep::orchestrator {

/// A drum's or an incline dam's run: the engine's SlurryResult, typed by its scenario.
struct DrumResult {
  engine::SlurryResult slurry;
};
struct InclineDamResult {
  engine::SlurryResult slurry;
};

/// The run-level results a study reacts to.
struct RunSummary {
  double Vavg = 0;
  int rotation_sense = 0;
  std::string phase;
  double Vavg_err = 0;  ///< standard error of Vavg (0 for slurry runs)
  /// The smoothed V's lowest and highest inside the measurement window (crowd runs).
  std::optional<engine::WindowRange> window;
};

using AnyRunResult = std::variant<engine::RunResult, DrumResult, InclineDamResult>;

/// The typed result of a slurry run of `scenario`.
AnyRunResult slurry_result(const engine::SlurryScenario& scenario, engine::SlurryResult result);

/// What a study reacts to: Vavg, rotation and phase of a crowd; a drum's regime (or the
/// incline's scenario name) stands where a crowd's phase does.
RunSummary summary_of(const AnyRunResult& result);

/// One line for the progress display, with the wall time the run took.
std::string describe(const AnyRunResult& result, double wall_s);

}  // namespace sweep::orchestrator
