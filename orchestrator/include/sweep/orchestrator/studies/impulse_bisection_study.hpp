#pragma once
// "kind": "impulse_bisection" — from a base steady state (disordered for "forward", rotary
// for "backward"), kick a fraction f of the agents tangentially and see whether the state
// changes; bisect (k-section with idle workers) on f per (direction, mode, u, seed).

#include <map>
#include <string>
#include <vector>

#include "sweep/engine/impulse.hpp"
#include "sweep/orchestrator/studies/fraction_bisection.hpp"
#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {

class ImpulseBisectionStudy : public Study {
 public:
  struct Mode {
    engine::ImpulseSpec spec;  ///< mode and position parameters (fraction, u, sense unset)
    std::string label;         ///< "dispersed", "stripe(r0=0.7)", ...
  };

  /// Parses "Cv" (a number, or {"forward": Cv, "backward": Cv}), "directions", "base"
  /// ({"forward_run", "backward_run", "backward_from_Cv"}), "modes", "u", "probe" ({"duration",
  /// "measure", "ordered_V"}), "fraction" ({"low", "high", "tolerance"}) and "verify_bracket".
  static std::unique_ptr<ImpulseBisectionStudy> parse(const nlohmann::json& document,
                                                      const std::string& file);
  static const std::vector<std::string>& keys();

  /// The base runs: per seed, forward: a fresh run at Cv; backward: a fresh run at
  /// backward_from_Cv, then a run at Cv from its state. A base given as a run_id of
  /// another study enters as an external node. Probes come later, from propose().
  RunGraph expand(const ExternalRunLookup& external) const override;
  std::vector<std::string> external_run_ids() const override;

  void restore(RunGraph& graph, const std::vector<ProbeRecord>& probes) override;
  void on_run_done(const RunGraph& graph, std::size_t index, const RunSummary& summary) override;
  void on_run_failed(const RunGraph& graph, std::size_t index) override;
  std::vector<std::size_t> propose(RunGraph& graph, int idle) override;
  std::optional<ProbeOutcome> probe_outcome(const RunGraph& graph, std::size_t index,
                                            const RunSummary& summary) const override;
  DynamicEstimate dynamic_estimate(const RunGraph& graph) const override;
  std::vector<std::string> report() const override;

  /// The searches, for tests and reports.
  struct Search {
    std::string key;        ///< "forward dispersed u=1 seed=1"
    std::string direction;  ///< "forward" or "backward"
    Mode mode;
    double u = 1;
    std::uint64_t seed = 1;
    std::string base_run_id;
    FractionBisection bisection;
    enum class State {
      waiting_for_base,
      searching,
      skipped,
      failed
    } state = State::waiting_for_base;
    std::string why;  ///< for skipped/failed
    int base_sense = 0;
  };
  const std::vector<Search>& searches() const { return searches_; }

 private:
  using Study::Study;
  // The parser's steps, one per block of the study file, then the plan of searches.
  void parse_Cv(const nlohmann::json& document, const std::string& file);
  void parse_base(const nlohmann::json& document, const std::string& file);
  void parse_modes(const nlohmann::json& document, const std::string& file);
  void parse_u(const nlohmann::json& document, const std::string& file);
  void parse_probe(const nlohmann::json& document, const std::string& file);
  void parse_fraction(const nlohmann::json& document, const std::string& file);
  void set_probe_control(const std::string& file);
  void plan_searches();

  ProbeOutcome outcome(const Search& search, const RunSummary& summary) const;
  /// Why a base run cannot start the direction's searches ("": it is in the right phase).
  std::string wrong_phase(const std::string& direction, const RunSummary& base) const;
  RunNode probe_node(const RunGraph& graph, const Search& search, double fraction) const;
  RunConfig base_config_at(double Cv, std::size_t seed_index, const std::string& path) const;

  /// The Cv inside the hysteresis loop, per direction ("forward", "backward").
  double Cv(const std::string& direction) const {
    return direction == "forward" ? Cv_forward_ : Cv_backward_;
  }
  double Cv_forward_ = 0, Cv_backward_ = 0;
  bool forward_ = true, backward_ = true;
  std::string forward_run_, backward_run_;  ///< external bases ("" = prepare here)
  double backward_from_Cv_ = 0;
  std::vector<Mode> modes_;
  std::vector<double> u_;
  double probe_duration_ = 0, probe_measure_ = 0, ordered_V_ = 0.2;
  double low_ = 0, high_ = 1, tolerance_ = 0.02;
  bool verify_bracket_ = true;
  engine::RunControl probe_control_;
  /// Base run_id per direction and seed index.
  std::map<std::string, std::vector<std::string>> base_run_ids_;
  std::vector<Search> searches_;
};

}  // namespace sweep::orchestrator
