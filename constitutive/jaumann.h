// The co-rotational (Jaumann) rate, defined once for the whole project:
//   D_J A/Dt = dA/dt + v.grad A - W.A + A.W
// Solvers that move along material points (no advection) use the two helpers below.
#pragma once

#include "constitutive/tensor.h"

namespace grainflow::constitutive {

/// The spin terms that turn a Jaumann rate into a material time derivative:
/// dA/dt = D_J A/Dt + spin_terms(A, W), spin_terms(A, W) = W.A - A.W.
inline Mat3 spin_terms(const Mat3& A, const Mat3& W) { return W * A - A * W; }

/// Jaumann rate of A given its material time derivative dA/dt.
inline Mat3 jaumann_rate(const Mat3& dA_dt, const Mat3& A, const Mat3& W) { return dA_dt - spin_terms(A, W); }

}  // namespace grainflow::constitutive
