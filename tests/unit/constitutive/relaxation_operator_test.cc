// The written-out corotational relaxation operator (constitutive/zhang_rauenzahn.cc) against
// its definition, column j = to_voigt(spin_terms(E_j, W) - inv_tau E_j) for the Voigt unit
// tensors E_j: every entry of the definition is a single product of W or inv_tau with 0, 1 or
// 2, so the two must agree exactly (no tolerance), for any spin.
#include <gtest/gtest.h>

#include <random>

#include "constitutive/jaumann.h"
#include "constitutive/zhang_rauenzahn.h"

using namespace grainflow::constitutive;

TEST(RelaxationOperator, WrittenOutEqualsTheUnitTensorConstructionBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 200; ++trial) {
    Mat3 L;
    for (int i = 0; i < 9; ++i) L(i / 3, i % 3) = u(rng);
    const Mat3 W = 0.5 * (L - L.transpose());
    const double inv_tau = std::abs(u(rng));
    const Eigen::Matrix<double, 6, 6> A = corotational_relaxation_operator(W, inv_tau);
    for (int j = 0; j < 6; ++j) {
      const Mat3 E = from_voigt(Vec6::Unit(j));
      const Vec6 col = to_voigt(spin_terms(E, W) - inv_tau * E);
      for (int i = 0; i < 6; ++i) ASSERT_EQ(A(i, j), col[i]) << "entry (" << i << ", " << j << "), trial " << trial;
    }
    // And it is the operator: A s = to_voigt(spin_terms(S, W) - inv_tau S) for a symmetric S.
    Vec6 s;
    for (int i = 0; i < 6; ++i) s[i] = u(rng);
    const Vec6 direct = to_voigt(spin_terms(from_voigt(s), W) - inv_tau * from_voigt(s));
    EXPECT_LT((A * s - direct).norm(), 1e-13 * (1 + direct.norm()));
  }
}
