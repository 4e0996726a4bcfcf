#pragma once
// "kind": "grid" — the full product of any model parameters as axes (thesis fig.
// 5.14-5.28), optionally chained along one axis: along it each run starts from the
// previous one's final state.

#include <string>
#include <vector>

#include "sweep/orchestrator/studies/branch_refinement.hpp"
#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {

class GridStudy : public RefinableStudy {
 public:
  struct Axis {
    std::string key;  ///< model key, or a scenario key of a slurry grid
    std::vector<double> values;
    std::string section = "model";  ///< "model" or "scenario"
  };

  /// Parses "axes" ({model key: values}), "chain_along" (an axis) and "chain_direction"
  /// ("ascending" or "descending").
  static std::unique_ptr<GridStudy> parse(const nlohmann::json& document, const std::string& file);
  static const std::vector<std::string>& keys();
  /// Model keys that may be axes, and those a chain may run along (not the geometry:
  /// a chained run inherits its parent's particles and walls).
  static const std::vector<std::string>& axis_keys();
  static const std::vector<std::string>& chainable_keys();
  /// Axes of a slurry grid: the force law's keys and the scenario's numeric fields.
  static const std::vector<std::string>& slurry_model_axis_keys();
  static std::vector<std::string> scenario_axis_keys(const std::string& kind);

  /// Per seed, the product of the axes in key order, the chain axis (if any) innermost.
  RunGraph expand(const ExternalRunLookup& external) const override;

  const std::vector<Axis>& axes() const { return axes_; }

 private:
  using RefinableStudy::RefinableStudy;
  std::vector<Axis> axes_;  ///< the chain axis, if any, last
  bool chained_ = false;
  bool descending_ = false;
};

}  // namespace sweep::orchestrator
