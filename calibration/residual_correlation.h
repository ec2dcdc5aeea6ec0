// Correlated residuals widen a fit's covariance. The DEM's series are sampled far more finely
// than they decorrelate (sigma_xy keeps its fluctuations over a strain of ~0.5), and the
// misfit of a law is smooth in time; the least-squares covariance s^2 (J^T J)^-1 counts every
// sample as independent and is too small by about the statistical inefficiency g = 1 + 2
// sum_t rho(t) of the residuals (docs/structure.md, "Prediction bands").
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace grainflow::calibration {

/// g = 1 + 2 sum_{t=1}^{W} rho(t) of the series x (its mean removed), with Sokal's automatic
/// window: the smallest W >= 5 tau(W), tau(W) = g(W)/2. At least 1 (anticorrelated series
/// are not credited); 1 for a constant series or fewer than 4 samples; the window stays
/// below a quarter of the series, so a series shorter than its correlation gives a lower bound.
double statistical_inefficiency(const std::vector<double>& x);

/// One stream of residuals: the entries of r at rows begin, begin + stride, ... (count of them).
struct ResidualStream {
  long begin = 0, stride = 1, count = 0;
};

/// The inefficiency of each stream of r, and their mean weighted by the stream's share of
/// J^T J's trace (what the stream tells the fit): the factor of the covariance.
double covariance_inefficiency(const Eigen::VectorXd& r, const Eigen::MatrixXd& J,
                               const std::vector<ResidualStream>& streams, std::vector<double>* per_stream = nullptr);

}  // namespace grainflow::calibration
