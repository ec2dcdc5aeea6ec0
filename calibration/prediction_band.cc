#include "calibration/prediction_band.h"

#include <algorithm>
#include <cmath>

#include "common/parameters.h"

namespace grainflow::calibration {

PredictionBand prediction_band(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& p,
                               const Eigen::MatrixXd& C) {
  if (C.rows() != p.size() || C.cols() != p.size())
    throw InputError("prediction band: the covariance must be n x n for n parameters");
  PredictionBand b;
  b.center = f(p);
  b.sigma = Eigen::VectorXd::Zero(b.center.size());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (C + C.transpose()));
  for (int k = 0; k < p.size(); ++k) {
    const double lambda = eig.eigenvalues()[k];
    if (!(lambda > 0)) continue;
    const Eigen::VectorXd s = std::sqrt(lambda) * eig.eigenvectors().col(k);
    const Eigen::VectorXd d = 0.5 * (f(p + s) - f(p - s));
    if (d.size() != b.center.size()) throw InputError("prediction band: the prediction changed its length");
    b.sigma += d.cwiseAbs2();
  }
  b.sigma = b.sigma.cwiseSqrt();
  return b;
}

double fraction_inside(const std::vector<double>& data, const PredictionBand& band, std::size_t begin, std::size_t end,
                       double z, double noise) {
  end = std::min({end, data.size(), std::size_t(band.center.size())});
  if (begin >= end) return NAN;
  long inside = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double half = z * std::sqrt(band.sigma[long(i)] * band.sigma[long(i)] + noise * noise);
    inside += std::abs(data[i] - band.center[long(i)]) <= half;
  }
  return double(inside) / double(end - begin);
}

}  // namespace grainflow::calibration
