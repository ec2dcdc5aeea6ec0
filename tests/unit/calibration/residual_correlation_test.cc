// The statistical inefficiency of a series against the closed form of AR(1) noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "calibration/residual_correlation.h"

namespace grainflow::calibration {
namespace {

std::vector<double> ar1(double c, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> x(n);
  double e = n01(rng);
  for (auto& v : x) v = e, e = c * e + std::sqrt(1 - c * c) * n01(rng);
  return x;
}

TEST(ResidualCorrelation, InefficiencyOfAR1NoiseIsOnePlusCOverOneMinusC) {
  // g = (1 + c)/(1 - c); the estimate over 20000 samples has a relative error of about
  // sqrt(2 (2 W + 1)/n) ~ 0.05-0.15 for these windows: 25 % is beyond 2 of them.
  for (double c : {0.0, 0.5, 0.9}) {
    const double g = statistical_inefficiency(ar1(c, 20000, 7)), exact = (1 + c) / (1 - c);
    EXPECT_NEAR(g, exact, 0.25 * exact) << c;
  }
  // The ratio between them is what widens a covariance: correlated noise is not white.
  EXPECT_GT(statistical_inefficiency(ar1(0.9, 20000, 8)), 10);
}

TEST(ResidualCorrelation, ConstantAndShortSeriesAreOne) {
  EXPECT_EQ(statistical_inefficiency(std::vector<double>(100, 2.5)), 1.0);
  EXPECT_EQ(statistical_inefficiency({1, 2, 3}), 1.0);
}

TEST(ResidualCorrelation, CovarianceFactorWeighsTheStreamsByWhatTheyTellTheFit) {
  // Two interleaved streams of 4000 samples: white noise (g = 1) and AR(1) at c = 0.8 (g = 9);
  // the Jacobian gives the correlated one three times the weight.
  const std::size_t n = 4000;
  const auto a = ar1(0.0, n, 3), b = ar1(0.8, n, 4);
  Eigen::VectorXd r(2 * long(n));
  Eigen::MatrixXd J(2 * long(n), 1);
  for (std::size_t i = 0; i < n; ++i) r[2 * long(i)] = a[i], r[2 * long(i) + 1] = b[i], J(2 * long(i), 0) = 1, J(2 * long(i) + 1, 0) = std::sqrt(3.0);
  std::vector<double> per;
  const double g = covariance_inefficiency(r, J, {{0, 2, long(n)}, {1, 2, long(n)}}, &per);
  ASSERT_EQ(per.size(), 2u);
  EXPECT_NEAR(per[0], 1.0, 0.2);
  EXPECT_NEAR(per[1], 9.0, 2.5);
  EXPECT_NEAR(g, (per[0] + 3 * per[1]) / 4, 1e-12);
}

}  // namespace
}  // namespace grainflow::calibration
