#pragma once
// y = a + b x fitted by weighted least squares: how a phase boundary moves along a grid's
// axis (thesis fig. 5.26-5.28: Cv_crit linear in beta, invariant in kn and m).

#include <optional>
#include <string>
#include <vector>

namespace sweep::results {

struct LineFit {
  double intercept = 0, intercept_error = 0;  ///< a and its standard error
  double slope = 0, slope_error = 0;          ///< b and its standard error
  std::size_t points = 0;
  /// chi^2 of the residuals in units of the errors, its degrees of freedom (points - 2) and
  /// the probability of a chi^2 at least this large if the line held (NaN with dof 0).
  double chi_squared = 0;
  std::size_t dof = 0;
  double p_value = 0;
};

/// Weighted by 1 / y_err^2; the errors of a and b from the errors alone (not rescaled by
/// chi^2). Points with a non-finite x or y are left out; nullopt when fewer than two distinct
/// x remain or a used point lacks a positive, finite error.
std::optional<LineFit> fit_line_weighted(const std::vector<double>& x, const std::vector<double>& y,
                                         const std::vector<double>& y_err);

/// "slope b +- SE Y per X (a +- SE Y at 0; n points); chi^2 = ... for dof ..., p = ...";
/// with two points it says that no chi^2 test is possible.
std::string describe_line(const LineFit& fit, const std::string& y_unit, const std::string& x_unit);

}  // namespace sweep::results
