#pragma once
// Search for the critical impulse fraction: the smallest fraction whose impulse changes the
// state, assuming outcomes are monotone in the fraction. Pure bookkeeping (no runs), so it
// can be driven by the engine or by a test double.
//
// The bracket follows from the recorded outcomes alone: high = the smallest fraction that
// transitioned, low = the largest below it that did not. A session that resumes from the
// database therefore rebuilds the same bracket, whatever order probes finished in.

#include <map>
#include <set>
#include <vector>

namespace sweep::orchestrator {

class FractionBisection {
 public:
  enum class Verdict {
    searching,
    found,          ///< high - low <= tolerance
    above_bracket,  ///< even the bracket's high end did not transition
    below_bracket,  ///< already its low end transitioned
  };

  /// Searches [low, high]; with `verify_bracket` the two ends are probed first, otherwise
  /// low is taken as "no" and high as "yes".
  FractionBisection(double low, double high, double tolerance, bool verify_bracket);

  /// A probe at `fraction` was started / finished.
  void issued(double fraction);
  void record(double fraction, bool transitioned);

  /// Fractions to probe now: the unverified ends first (both at once), then up to k points
  /// evenly inside the bracket (k-section; at least one, no more than the tolerance needs).
  /// Empty while probes inside the bracket are still running, or when the search is over.
  std::vector<double> next(int k) const;

  Verdict verdict() const;
  bool done() const { return verdict() != Verdict::searching; }
  double low() const;
  double high() const;
  /// Middle of the final bracket.
  double critical() const { return 0.5 * (low() + high()); }
  std::size_t probes() const { return outcomes_.size(); }
  /// Outcomes that contradict monotonicity (a "no" above the bracket's high end).
  std::size_t contradictions() const;

 private:
  double low_, high_, tolerance_;
  bool verify_;
  std::map<double, bool> outcomes_;
  std::multiset<double> in_flight_;
};

}  // namespace sweep::orchestrator
