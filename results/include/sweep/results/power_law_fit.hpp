#pragma once
// y = A x^k fitted by least squares on (log x, log y): the finite-size scaling of the
// critical points, Cv_crit ~ (R/d)^k (thesis fig. 5.5 finds k ~ -1).

#include <optional>
#include <vector>

namespace sweep::results {

struct PowerLawFit {
  double prefactor = 0;       ///< A
  double exponent = 0;        ///< k
  double exponent_error = 0;  ///< standard error of k (0 with two points: no residual)
  double r_squared = 0;       ///< of the straight line in log-log
  std::size_t points = 0;     ///< points used (x > 0 and y > 0, finite)

  double operator()(double x) const;
};

/// Fits the points with x > 0 and y > 0 (others ignored: they have no logarithm);
/// nullopt with fewer than two distinct x.
std::optional<PowerLawFit> fit_power_law(const std::vector<double>& x,
                                         const std::vector<double>& y);

}  // namespace sweep::results
