#include "sweep/results/power_law_fit.hpp"

#include <cmath>
#include <stdexcept>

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

}  // namespace sweep::results
