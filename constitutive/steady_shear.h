// Steady simple shear u_x = g*y of the Zhang-Rauenzahn law (docs/model.md, Zhang-Rauenzahn law), both ways.
// This is the only place in the project that defines the inversion; calibration calls it.
#pragma once

#include "constitutive/coefficients.h"
#include "constitutive/tensor.h"

namespace grainflow::constitutive {

/// Steady stress components in simple shear at rate g.
struct SteadyShearStress {
  double sxx = 0, syy = 0, szz = 0, sxy = 0;
  Mat3 tensor() const {
    Mat3 s = Mat3::Zero();
    s(0, 0) = sxx;
    s(1, 1) = syy;
    s(2, 2) = szz;
    s(0, 1) = s(1, 0) = sxy;
    return s;
  }
};

/// Steady stress from coefficients (tau = 1/(1/tau_p + 1/tau_f) must be finite; g != 0).
SteadyShearStress steady_shear_stress(const Coefficients& k, double g);

/// c1..c4 from one steady stress tensor and tau_p, tau_f (copied into the result); g != 0:
///   c1 = c/tau, c2 = (a - b) + 2 s/(tau g), c3 = 2((a + b)/tau - 2 c1)/g^2,
///   c4 = (2 g s + (b - a)/tau)/g^2.
Coefficients invert_steady_shear(const SteadyShearStress& s, double g, double tau_p, double tau_f);

}  // namespace grainflow::constitutive
