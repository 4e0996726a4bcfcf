#pragma once
// What the scheduler reads and writes about runs while a study runs: the subset of the
// Store it uses, behind an interface so that a test can put a failing store in its place.
// StoreLedger forwards every call to a Store; its errors (StoreError) are store faults.

#include <optional>
#include <string>
#include <vector>

#include "sweep/orchestrator/store/store.hpp"

namespace sweep::orchestrator {

class RunLedger {
 public:
  virtual ~RunLedger() = default;
  /// The database's name, for messages.
  virtual std::string name() const = 0;
  virtual void add_runs(const StudyDefinition& study, const RunGraph& graph,
                        const std::vector<std::size_t>& indices) = 0;
  virtual std::optional<RunStatus> status(const std::string& run_id) = 0;
  virtual std::optional<RunSummary> summary(const std::string& run_id) = 0;
  virtual void set_status(const std::string& run_id, RunStatus status,
                          const std::string& reason = "") = 0;
  virtual void mark_running(const std::string& run_id, int threads) = 0;
  /// A finished run of any kind, with its probe outcome when it is a bisection probe.
  virtual void record(const FinishedRun& run, const AnyRunResult& result) = 0;
  virtual void record_failed(const std::string& run_id, const std::string& reason,
                             double wall_s) = 0;
};

/// The ledger of a `sweep run`: the study's database.
class StoreLedger : public RunLedger {
 public:
  explicit StoreLedger(Store& store) : store_(store) {}
  std::string name() const override { return store_.path(); }
  void add_runs(const StudyDefinition& study, const RunGraph& graph,
                const std::vector<std::size_t>& indices) override {
    store_.add_runs(study, graph, indices);
  }
  std::optional<RunStatus> status(const std::string& run_id) override {
    return store_.status(run_id);
  }
  std::optional<RunSummary> summary(const std::string& run_id) override {
    return store_.summary(run_id);
  }
  void set_status(const std::string& run_id, RunStatus status,
                  const std::string& reason = "") override {
    store_.set_status(run_id, status, reason);
  }
  void mark_running(const std::string& run_id, int threads) override {
    store_.mark_running(run_id, threads);
  }
  void record(const FinishedRun& run, const AnyRunResult& result) override {
    store_.record(run, result);
  }
  void record_failed(const std::string& run_id, const std::string& reason, double wall_s) override {
    store_.record_failed(run_id, reason, wall_s);
  }

 private:
  Store& store_;
};

}  // namespace sweep::orchestrator
