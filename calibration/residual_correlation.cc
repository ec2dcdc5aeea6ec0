#include "calibration/residual_correlation.h"

#include <algorithm>
#include <cmath>

namespace grainflow::calibration {

double statistical_inefficiency(const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 4) return 1.0;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= double(n);
  double c0 = 0;
  for (double v : x) c0 += (v - mean) * (v - mean);
  c0 /= double(n);
  if (!(c0 > 0)) return 1.0;
  double g = 1.0;
  for (std::size_t t = 1; t < n / 4; ++t) {
    double c = 0;
    for (std::size_t i = 0; i + t < n; ++i) c += (x[i] - mean) * (x[i + t] - mean);
    g += 2 * c / (double(n) * c0);
    if (double(t) >= 5 * 0.5 * g) break;  // Sokal: W >= c tau, c = 5
  }
  return std::max(1.0, g);
}

double covariance_inefficiency(const Eigen::VectorXd& r, const Eigen::MatrixXd& J,
                               const std::vector<ResidualStream>& streams, std::vector<double>* per_stream) {
  double num = 0, den = 0;
  if (per_stream) per_stream->clear();
  for (const auto& s : streams) {
    std::vector<double> x;
    double w = 0;
    for (long k = 0; k < s.count; ++k) {
      const long i = s.begin + k * s.stride;
      x.push_back(r[i]);
      w += J.row(i).squaredNorm();
    }
    const double g = statistical_inefficiency(x);
    if (per_stream) per_stream->push_back(g);
    num += w * g, den += w;
  }
  return den > 0 ? num / den : 1.0;
}

}  // namespace grainflow::calibration
