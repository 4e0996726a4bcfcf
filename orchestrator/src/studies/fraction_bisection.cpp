#include "sweep/orchestrator/studies/fraction_bisection.hpp"

#include <algorithm>
#include <cmath>

namespace sweep::orchestrator {

FractionBisection::FractionBisection(double low, double high, double tolerance, bool verify_bracket)
    : low_(low), high_(high), tolerance_(tolerance), verify_(verify_bracket) {}

void FractionBisection::issued(double fraction) {
  in_flight_.insert(fraction);
}

void FractionBisection::record(double fraction, bool transitioned) {
  if (auto it = in_flight_.find(fraction); it != in_flight_.end()) in_flight_.erase(it);
  outcomes_[fraction] = transitioned;
}

double FractionBisection::high() const {
  for (const auto& [f, yes] : outcomes_)
    if (yes) return f;
  return high_;
}

double FractionBisection::low() const {
  const double hi = high();
  double lo = low_;
  for (const auto& [f, yes] : outcomes_)
    if (!yes && f < hi) lo = std::max(lo, f);
  return lo;
}

std::size_t FractionBisection::contradictions() const {
  const double hi = high();
  return static_cast<std::size_t>(
      std::count_if(outcomes_.begin(), outcomes_.end(),
                    [&](const auto& o) { return !o.second && o.first > hi; }));
}

FractionBisection::Verdict FractionBisection::verdict() const {
  if (verify_) {
    auto at_low = outcomes_.find(low_);
    if (at_low != outcomes_.end() && at_low->second) return Verdict::below_bracket;
    auto at_high = outcomes_.find(high_);
    if (at_high != outcomes_.end() && !at_high->second && high() >= high_)
      return Verdict::above_bracket;
  }
  // The slack keeps a bracket that is the tolerance up to round-off from one more round.
  return high() - low() <= tolerance_ * (1 + 1e-9) ? Verdict::found : Verdict::searching;
}

std::vector<double> FractionBisection::next(int k) const {
  if (done()) return {};
  k = std::max(k, 1);
  const auto flying = [&](double f) { return in_flight_.count(f) > 0; };
  if (verify_) {
    std::vector<double> ends;
    for (double f : {low_, high_})
      if (!outcomes_.count(f) && !flying(f)) ends.push_back(f);
    // Ends still unknown: probe them (both at once), nothing inside until they are in.
    const bool ends_pending = !outcomes_.count(low_) || !outcomes_.count(high_);
    if (ends_pending) return ends;
  }
  const double lo = low(), hi = high();
  for (double f : in_flight_)
    if (f > lo && f < hi) return {};
  // More points than (hi - lo) / tolerance would narrow the bracket past the tolerance.
  const double intervals = std::ceil((hi - lo) / tolerance_ - 1e-9);
  k = std::max(1, std::min(k, static_cast<int>(intervals) - 1));
  std::vector<double> fractions;
  for (int i = 1; i <= k; ++i) fractions.push_back(lo + (hi - lo) * i / (k + 1));
  return fractions;
}

}  // namespace sweep::orchestrator
