#pragma once
// Power laws y = A x^b fitted by least squares on log y against log x, with standard errors: unweighted
// (the residuals' scatter sets the errors) or weighted by the points' own errors (seed ensembles), then
// the errors are the covariance's, scaled up by the reduced chi^2 when it exceeds 1.

#include <cstddef>
#include <vector>

namespace booming::analysis {

struct PowerLaw {
  double exponent = 0.0;
  double exponentError = 0.0;
  double prefactor = 0.0;      // A
  double prefactorError = 0.0;
  std::size_t points = 0;
  double chi2PerDof = 0.0;     // weighted fits; the residual variance of log y for unweighted ones
};

// x > 0, y > 0; yErrors empty or one per point (> 0). Throws std::invalid_argument with fewer than 2
// points (3 for errors without given yErrors) or non-positive values.
PowerLaw fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& yErrors = {});

}  // namespace booming::analysis
