#pragma once
// y = A x^k fitted by least squares on (log x, log y): the finite-size scaling of the
// critical points, Cv_crit ~ (R/d)^k (thesis fig. 5.5 finds k ~ -1).

#include <optional>
#include <string>
#include <vector>

namespace sweep::results {

/// The fewest sizes a figure fits a power law through: a line through two points always
/// fits, so with two sizes the figures show the points only and say why.
inline constexpr std::size_t kMinSizesForFit = 3;

struct PowerLawFit {
  double prefactor = 0;       ///< A
  double exponent = 0;        ///< k
  double exponent_error = 0;  ///< standard error of k (0 with two points: no residual)
  double r_squared = 0;       ///< of the straight line in log-log
  std::size_t points = 0;     ///< points used (x > 0 and y > 0, finite)
  /// Weighted fits only (fit_power_law_weighted): chi^2 of the residuals in units of the
  /// errors, its degrees of freedom (points - 2) and the probability of a chi^2 at least
  /// this large if the power law held (NaN with 0 degrees of freedom: no test).
  bool weighted = false;
  double chi_squared = 0;
  std::size_t dof = 0;
  double p_value = 0;

  double operator()(double x) const;
};

/// Fits the points with x > 0 and y > 0 (others ignored: they have no logarithm);
/// nullopt with fewer than two distinct x.
std::optional<PowerLawFit> fit_power_law(const std::vector<double>& x,
                                         const std::vector<double>& y);

/// Weighted least squares on (log x, log y) with errors sigma_i = y_err_i / y_i of log y:
/// the exponent's standard error from the errors alone (not rescaled by chi^2), chi^2,
/// dof and p. nullopt when fewer than two distinct x have y > 0, or a used point lacks a
/// positive, finite error (the caller then fits without weights and says so).
std::optional<PowerLawFit> fit_power_law_weighted(const std::vector<double>& x,
                                                  const std::vector<double>& y,
                                                  const std::vector<double>& y_err);

/// Q(k/2, chi2/2): the probability that a chi^2 with k degrees of freedom is >= chi2.
double chi_squared_survival(double chi2, std::size_t k);

/// The goodness-of-fit clause of a fit's note: "; chi^2 = ... for k degrees of freedom,
/// p = ...", and ": MODEL does not fit within the errors" when p < 0.05.
std::string describe_chi_squared(double chi2, std::size_t dof, double p, const std::string& model);

/// How a weighted fit reads in a note: "exponent k +- SE, chi^2 = ... for dof ... (p = ...)",
/// or with fewer than 3 points "... fewer than 3 sizes: no chi^2 test of the power law".
std::string describe_fit(const PowerLawFit& fit);

}  // namespace sweep::results
