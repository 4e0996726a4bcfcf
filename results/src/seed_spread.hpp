#pragma once
// What the slurry figures draw where several runs (seeds) share a point of a study's grid:
// the mean and the sample standard deviation of their values, and the label most of them
// carry with how many did.

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace sweep::results {

/// True when the rows (of a view with a `seed` column) hold more than one seed: the
/// figures then draw over the seeds; a study of one seed keeps its figures of single runs.
template <typename Rows>
bool several_seeds(const Rows& rows) {
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows.text(i, "seed") != rows.text(0, "seed")) return true;
  return false;
}

/// Mean and sample standard deviation (n - 1) of the finite values, and how many there
/// were: NaN and 0 without any, spread 0 for one.
struct SeedSpread {
  double mean = std::nan("");
  double sd = std::nan("");
  int n = 0;
};

inline SeedSpread seed_spread(const std::vector<double>& values) {
  SeedSpread s;
  double sum = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++s.n;
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  double squares = 0;
  for (double v : values)
    if (std::isfinite(v)) squares += (v - s.mean) * (v - s.mean);
  s.sd = s.n > 1 ? std::sqrt(squares / (s.n - 1)) : 0.0;
  return s;
}

/// The label most runs of a point carry (a tie goes to the one first in `order`, then to
/// the alphabetically first), how many carry it and how many runs there are.
struct Majority {
  std::string label;
  int count = 0;
  int runs = 0;
  bool unanimous() const { return count == runs; }
};

inline Majority majority_of(const std::vector<std::string>& labels,
                            const std::vector<std::string>& order) {
  std::map<std::string, int> counts;
  for (const std::string& l : labels) ++counts[l];
  Majority m;
  m.runs = static_cast<int>(labels.size());
  const auto rank = [&order](const std::string& l) {
    for (std::size_t k = 0; k < order.size(); ++k)
      if (order[k] == l) return k;
    return order.size();
  };
  for (const auto& [label, count] : counts)
    if (count > m.count || (count == m.count && rank(label) < rank(m.label)))
      m.label = label, m.count = count;
  return m;
}

/// "rolling" when every run gave it, else "cataracting 2/3".
inline std::string majority_text(const Majority& m) {
  return m.unanimous() ? m.label
                       : m.label + " " + std::to_string(m.count) + "/" + std::to_string(m.runs);
}

}  // namespace sweep::results
