#include "sweep/results/line_fit.hpp"

#include <cmath>
#include <stdexcept>

#include "sweep/results/figure.hpp"
#include "sweep/results/power_law_fit.hpp"

namespace sweep::results {

std::optional<LineFit> fit_line_weighted(const std::vector<double>& x, const std::vector<double>& y,
                                         const std::vector<double>& y_err) {
  if (x.size() != y.size() || x.size() != y_err.size())
    throw std::invalid_argument("fit_line_weighted: x, y and y_err differ in size");
  std::vector<double> xs, ys, w;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(std::isfinite(x[i]) && std::isfinite(y[i]))) continue;
    if (!(std::isfinite(y_err[i]) && y_err[i] > 0)) return std::nullopt;
    xs.push_back(x[i]);
    ys.push_back(y[i]);
    w.push_back(1 / (y_err[i] * y_err[i]));
  }
  const std::size_t n = xs.size();
  if (n < 2) return std::nullopt;
  double S = 0, Sx = 0, Sy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    S += w[i];
    Sx += w[i] * xs[i];
    Sy += w[i] * ys[i];
  }
  const double mx = Sx / S, my = Sy / S;
  double Sxx = 0, Sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Sxx += w[i] * (xs[i] - mx) * (xs[i] - mx);
    Sxy += w[i] * (xs[i] - mx) * (ys[i] - my);
  }
  if (!(Sxx > 0)) return std::nullopt;  // all x equal: no slope
  LineFit fit;
  fit.points = n;
  fit.slope = Sxy / Sxx;
  fit.intercept = my - fit.slope * mx;
  fit.slope_error = std::sqrt(1 / Sxx);
  fit.intercept_error = std::sqrt(1 / S + mx * mx / Sxx);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = ys[i] - (my + fit.slope * (xs[i] - mx));
    fit.chi_squared += w[i] * r * r;
  }
  fit.dof = n - 2;
  fit.p_value = chi_squared_survival(fit.chi_squared, fit.dof);
  return fit;
}

std::string describe_line(const LineFit& fit, const std::string& y_unit,
                          const std::string& x_unit) {
  const std::string text = "slope " + display_number(fit.slope, 3) + " +- " +
                           display_number(fit.slope_error, 2) + " " + y_unit + " per " + x_unit +
                           " (" + display_number(fit.intercept, 3) + " +- " +
                           display_number(fit.intercept_error, 2) + " " + y_unit + " at 0; " +
                           std::to_string(fit.points) + " points)";
  if (fit.dof == 0) return text + "; two points: no chi^2 test of the line";
  return text + describe_chi_squared(fit.chi_squared, fit.dof, fit.p_value, "a line");
}

}  // namespace sweep::results
