// The band LU of the Newton matrix (fem/common/banded_lu.h) against a dense LU of the same
// matrix (Eigen, an independent path): a random band matrix on which partial pivoting must
// swap rows (diagonal 100 times smaller than the first sub-diagonal), solution to 1e-12
// relative (the matrix is dominated by its sub-diagonal, well conditioned); a singular and a
// non-finite matrix are reported.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "fem/common/banded_lu.h"

namespace grainflow::fem::testing {
namespace {

TEST(BandedLU, SolvesABandMatrixLikeADenseLU) {
  const int n = 40, kl = 3, ku = 2;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  BandedLU lu;
  lu.reset(n, kl, ku);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - kl); j <= std::min(n - 1, i + ku); ++j) {
      const double v = i == j ? 0.01 * u(rng) : (i == j + 1 ? 5.0 + u(rng) : u(rng));
      lu.set(i, j, v);
      dense(i, j) = v;
    }
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = u(rng);
  std::vector<double> x(b.data(), b.data() + n);
  ASSERT_TRUE(lu.factorize());
  lu.solve(x.data());
  const Eigen::VectorXd xe = dense.fullPivLu().solve(b);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], xe[i], 1e-12 * (1 + xe.norm())) << i;

  BandedLU singular;
  singular.reset(3, 1, 1);
  singular.set(0, 0, 1);
  singular.set(1, 0, 1);  // column 1 and 2 zero
  EXPECT_FALSE(singular.factorize());
  BandedLU nan;
  nan.reset(2, 0, 0);
  nan.set(0, 0, 1);
  nan.set(1, 1, NAN);
  EXPECT_FALSE(nan.factorize());
}

}  // namespace
}  // namespace grainflow::fem::testing
