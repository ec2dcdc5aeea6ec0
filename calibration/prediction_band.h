// The band a parameter covariance gives a model prediction (docs/structure.md, "Prediction
// bands"): along each principal axis v_k of the covariance C = sum_k lambda_k v_k v_k^T the
// prediction f is evaluated at p +- sqrt(lambda_k) v_k, and
//   var f_i = sum_k ((f_i(p + s_k) - f_i(p - s_k)) / 2)^2,
// which is the linearised variance g_i^T C g_i when f is linear over one sigma (and, unlike
// a difference step of 1e-6, is not swamped by the integrator's tolerance).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <vector>

namespace grainflow::calibration {

struct PredictionBand {
  Eigen::VectorXd center;  // f(p)
  Eigen::VectorXd sigma;   // one standard deviation of f from the parameter covariance
};

/// f: parameters -> the predicted series (any fixed length). Directions with lambda_k <= 0
/// carry no uncertainty. Evaluates f 1 + 2 n times.
PredictionBand prediction_band(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& p,
                               const Eigen::MatrixXd& covariance);

/// Fraction of the samples i in [begin, end) with |data_i - center_i| <= z sqrt(sigma_i^2 + noise^2)
/// (noise = 0: the parameter band alone; the DEM's own scatter added: the band a new DEM
/// series should fall in).
double fraction_inside(const std::vector<double>& data, const PredictionBand& band, std::size_t begin, std::size_t end,
                       double z, double noise = 0);

}  // namespace grainflow::calibration
