#include "sweep/results/power_law_fit.hpp"

#include <cmath>
#include <stdexcept>

#include "sweep/results/figure.hpp"
#include "sweep/results/line_fit.hpp"

namespace sweep::results {

double PowerLawFit::operator()(double x) const {
  return prefactor * std::pow(x, exponent);
}

std::optional<PowerLawFit> fit_power_law(const std::vector<double>& x,
                                         const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_power_law: x and y differ in size");
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] > 0 && y[i] > 0) {
      lx.push_back(std::log(x[i]));
      ly.push_back(std::log(y[i]));
    }
  }
  const std::size_t n = lx.size();
  if (n < 2) return std::nullopt;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += lx[i];
    my += ly[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (lx[i] - mx) * (lx[i] - mx);
    sxy += (lx[i] - mx) * (ly[i] - my);
    syy += (ly[i] - my) * (ly[i] - my);
  }
  if (sxx <= 0) return std::nullopt;  // all x equal: no slope
  PowerLawFit fit;
  fit.points = n;
  fit.exponent = sxy / sxx;
  fit.prefactor = std::exp(my - fit.exponent * mx);
  double residual = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = ly[i] - (my + fit.exponent * (lx[i] - mx));
    residual += r * r;
  }
  fit.r_squared = syy > 0 ? 1.0 - residual / syy : 1.0;
  fit.exponent_error = n > 2 ? std::sqrt(residual / static_cast<double>(n - 2) / sxx) : 0.0;
  return fit;
}

namespace {

// Regularized lower incomplete gamma P(a, x) by its series (x < a + 1), the upper Q(a, x)
// by its continued fraction (Lentz) otherwise.
double gamma_series_p(double a, double x) {
  double term = 1 / a, sum = term;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

double gamma_fraction_q(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

std::string describe_chi_squared(double chi2, std::size_t dof, double p, const std::string& model) {
  std::string text = "; chi^2 = " + display_number(chi2, 3) + " for " + std::to_string(dof) +
                     " degree" + (dof == 1 ? "" : "s") + " of freedom, p = " + display_number(p, 2);
  if (p < 0.05) text += ": " + model + " does not fit within the errors";
  return text;
}

double chi_squared_survival(double chi2, std::size_t k) {
  if (k == 0 || !(chi2 >= 0)) return NAN;
  const double a = 0.5 * static_cast<double>(k), x = 0.5 * chi2;
  if (x == 0) return 1;
  return x < a + 1 ? 1 - gamma_series_p(a, x) : gamma_fraction_q(a, x);
}

std::optional<PowerLawFit> fit_power_law_weighted(const std::vector<double>& x,
                                                  const std::vector<double>& y,
                                                  const std::vector<double>& y_err) {
  if (x.size() != y.size() || x.size() != y_err.size())
    throw std::invalid_argument("fit_power_law_weighted: x, y and y_err differ in size");
  // A weighted line through (log x, log y), log y's error y_err / y.
  std::vector<double> lx, ly, sigma;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] > 0 && y[i] > 0)) continue;
    if (!(std::isfinite(y_err[i]) && y_err[i] > 0)) return std::nullopt;
    lx.push_back(std::log(x[i]));
    ly.push_back(std::log(y[i]));
    sigma.push_back(y_err[i] / y[i]);
  }
  const std::optional<LineFit> line = fit_line_weighted(lx, ly, sigma);
  if (!line) return std::nullopt;
  PowerLawFit fit;
  fit.weighted = true;
  fit.points = line->points;
  fit.exponent = line->slope;
  fit.prefactor = std::exp(line->intercept);
  fit.exponent_error = line->slope_error;
  fit.chi_squared = line->chi_squared;
  fit.dof = line->dof;
  fit.p_value = line->p_value;
  // r^2 in the weighted sense, the sums in the order the line fit takes them.
  double S = 0, Sy = 0;
  std::vector<double> w;
  for (double s : sigma) w.push_back(1 / (s * s));
  for (std::size_t i = 0; i < ly.size(); ++i) {
    S += w[i];
    Sy += w[i] * ly[i];
  }
  const double my = Sy / S;
  double syy = 0;
  for (std::size_t i = 0; i < ly.size(); ++i) syy += w[i] * (ly[i] - my) * (ly[i] - my);
  fit.r_squared = syy > 0 ? 1 - fit.chi_squared / syy : 1.0;
  return fit;
}

std::string describe_fit(const PowerLawFit& fit) {
  std::string text = "exponent " + display_number(fit.exponent, 3) + " +- " +
                     display_number(fit.exponent_error, 2) + " (" + std::to_string(fit.points) +
                     " sizes, " + (fit.weighted ? "weighted by the errors" : "unweighted") + ")";
  if (!fit.weighted) return text;
  if (fit.dof == 0)
    return text +
           "; fewer than 3 sizes: no chi^2 test of the power law (a line through two "
           "points fits exactly)";
  return text + describe_chi_squared(fit.chi_squared, fit.dof, fit.p_value, "the power law");
}

}  // namespace sweep::results
