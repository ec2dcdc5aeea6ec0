#include "fem/common/banded_lu.h"

#include <algorithm>
#include <cmath>

extern "C" {
void dgbtrf_(const int* m, const int* n, const int* kl, const int* ku, double* ab, const int* ldab, int* ipiv,
             int* info);
void dgbtrs_(const char* trans, const int* n, const int* kl, const int* ku, const int* nrhs, const double* ab,
             const int* ldab, const int* ipiv, double* b, const int* ldb, int* info);
}

namespace grainflow::fem {

void BandedLU::reset(int n, int kl, int ku) {
  n_ = n;
  kl_ = kl;
  ku_ = ku;
  band_.assign(std::size_t(ldab()) * n_, 0.0);
  pivots_.assign(n_, 0);
}

bool BandedLU::factorize() {
  // LAPACK factorizes NaN without complaint: a non-finite entry is a failed step.
  if (!std::all_of(band_.begin(), band_.end(), [](double v) { return std::isfinite(v); })) return false;
  const int ld = ldab();
  int info = 0;
  dgbtrf_(&n_, &n_, &kl_, &ku_, band_.data(), &ld, pivots_.data(), &info);
  return info == 0;
}

void BandedLU::solve(double* b) const {
  const int ld = ldab(), one = 1;
  int info = 0;
  dgbtrs_("N", &n_, &kl_, &ku_, &one, band_.data(), &ld, pivots_.data(), b, &n_, &info);
}

}  // namespace grainflow::fem
