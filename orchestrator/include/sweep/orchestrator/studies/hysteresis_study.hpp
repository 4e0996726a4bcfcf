#pragma once
// "kind": "hysteresis" — for each arena size, Cv swept up (forward) and back down
// (backward), each run starting from the previous run's final state (thesis ch. 5).

#include <string>
#include <vector>

#include "sweep/orchestrator/studies/branch_refinement.hpp"
#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {

class HysteresisStudy : public RefinableStudy {
 public:
  enum class BackwardStart { forward_end, fresh };

  /// Parses the kind's keys: "R_over_d" or "R" (values), "Cv" (values), "directions"
  /// (["forward", "backward"]), "backward_start" ("forward_end" or "fresh") and "refine"
  /// ({"to": width}: bisect each branch's transition along Cv to that bracket width).
  static std::unique_ptr<HysteresisStudy> parse(const nlohmann::json& document,
                                                const std::string& file);
  static const std::vector<std::string>& keys();

  /// Per seed and size: the forward chain over ascending Cv (first run fresh), then the
  /// backward chain over descending Cv, its first run (at the largest Cv) starting from the
  /// forward chain's last state or fresh.
  RunGraph expand(const ExternalRunLookup& external) const override;

  const std::string& size_key() const { return size_key_; }
  const std::vector<double>& sizes() const { return sizes_; }
  const std::vector<double>& Cv_values() const { return Cv_; }

 private:
  using RefinableStudy::RefinableStudy;
  std::string size_key_;  ///< "R_over_d" or "R"
  std::vector<double> sizes_;
  std::vector<double> Cv_;
  bool forward_ = true, backward_ = true;
  BackwardStart backward_start_ = BackwardStart::forward_end;
};

/// Parses a "directions" list of "forward" and/or "backward".
void parse_directions(const nlohmann::json& document, const std::string& file, bool& forward,
                      bool& backward);

}  // namespace sweep::orchestrator
