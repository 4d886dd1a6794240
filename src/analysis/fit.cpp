#include "fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace booming::analysis {

PowerLaw fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& yErrors) {
  const std::size_t n = x.size();
  if (y.size() != n || (!yErrors.empty() && yErrors.size() != n)) throw std::invalid_argument("power law: x, y and errors differ in length");
  if (n < 2) throw std::invalid_argument("power law: fewer than 2 points");
  const bool weighted = !yErrors.empty();
  double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  std::vector<double> lx(n), ly(n), w(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0)) throw std::invalid_argument("power law: x and y must be positive");
    lx[i] = std::log(x[i]);
    ly[i] = std::log(y[i]);
    if (weighted) {
      if (!(yErrors[i] > 0.0)) throw std::invalid_argument("power law: errors must be positive");
      const double s = yErrors[i] / y[i];  // error of log y
      w[i] = 1.0 / (s * s);
    }
    sw += w[i];
    sx += w[i] * lx[i];
    sy += w[i] * ly[i];
    sxx += w[i] * lx[i] * lx[i];
    sxy += w[i] * lx[i] * ly[i];
  }
  const double det = sw * sxx - sx * sx;
  if (!(det > 0.0)) throw std::invalid_argument("power law: the x values must not all be equal");
  PowerLaw p;
  p.points = n;
  p.exponent = (sw * sxy - sx * sy) / det;
  const double logA = (sxx * sy - sx * sxy) / det;
  p.prefactor = std::exp(logA);
  double chi2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = ly[i] - logA - p.exponent * lx[i];
    chi2 += w[i] * r * r;
  }
  const double dof = n > 2 ? static_cast<double>(n - 2) : 0.0;
  // Covariance of (log A, b): (1/det) [[sxx, -sx], [-sx, sw]], times the residual variance (unweighted) or
  // times max(1, chi2/dof) (weighted).
  double scale = 1.0;
  if (!weighted) {
    if (n < 3) throw std::invalid_argument("power law: 3 points at least for an error without given errors");
    scale = chi2 / dof;
    p.chi2PerDof = scale;
  } else {
    p.chi2PerDof = dof > 0.0 ? chi2 / dof : 0.0;
    scale = std::max(1.0, p.chi2PerDof);
  }
  p.exponentError = std::sqrt(scale * sw / det);
  p.prefactorError = p.prefactor * std::sqrt(scale * sxx / det);
  return p;
}

}  // namespace booming::analysis
