// LU factorization of the Couette Newton matrix in LAPACK's band storage (dgbtrf/dgbtrs,
// partial pivoting). A 1D finite-element matrix couples a dof only with the dofs of its two
// neighbouring cells, so its bandwidth is a few times the degree whatever the number of cells:
// the factorization costs O(n k^2) where the general sparse direct solver paid its set-up for
// every Newton iteration (an eighth of a cylindrical Couette run at 28 Q3 cells). No deal.II
// here: the solver copies its matrix in (CouetteSolver::solve).
#pragma once

#include <vector>

namespace grainflow::fem {

class BandedLU {
 public:
  /// An n x n zero matrix with kl sub- and ku super-diagonals.
  void reset(int n, int kl, int ku);
  /// a(i, j) = v; |i - j| must lie inside the band.
  void set(int i, int j, double v) { band_[std::size_t(j) * ldab() + (kl_ + ku_ + i - j)] = v; }
  /// Factorizes in place; false if the matrix is singular or not finite.
  bool factorize();
  /// b <- A^-1 b (b of length n) for the factorized A.
  void solve(double* b) const;

 private:
  int ldab() const { return 2 * kl_ + ku_ + 1; }
  int n_ = 0, kl_ = 0, ku_ = 0;
  std::vector<double> band_;  // LAPACK band storage, column major, 2 kl + ku + 1 rows
  std::vector<int> pivots_;
};

}  // namespace grainflow::fem
