#pragma once
// What `sweep run` shows while it works: on a terminal, a redrawn block (study progress, ETA,
// one line per running run); otherwise plain, timestamped log lines.

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sweep::orchestrator {

struct InFlightRun {
  std::string label;
  int threads = 1;
  double fraction = 0;    ///< rough fraction of the run done
  double sim_time_s = 0;  ///< simulated time reached
};

struct ProgressSnapshot {
  std::size_t total = 0;  ///< runs of the study known so far
  std::size_t done = 0;   ///< done, this session or earlier
  std::size_t failed = 0, blocked = 0;
  std::vector<InFlightRun> running;
  std::optional<double> eta_s;  ///< from the work left and the rate so far
  double elapsed_s = 0;
};

class ProgressDisplay {
 public:
  virtual ~ProgressDisplay() = default;
  virtual void message(const std::string& line) = 0;
  virtual void run_started(const std::string& label, int threads, const ProgressSnapshot& now) = 0;
  virtual void run_finished(const std::string& label, const std::string& outcome,
                            const ProgressSnapshot& now) = 0;
  /// Called a few times a second.
  virtual void tick(const ProgressSnapshot& now) = 0;
  virtual void close(const ProgressSnapshot& now) = 0;
};

std::unique_ptr<ProgressDisplay> make_progress_display(std::ostream& out, bool terminal);

}  // namespace sweep::orchestrator
