// The stress update a finite-element solver calls at each quadrature point: one step of an
// L-stable second-order scheme (SDIRK2) with L linear in time between L_n and L_np1, and
// the consistent tangent d sigma_np1 / d L_np1.
#pragma once

#include <Eigen/Dense>

#include "constitutive/model.h"

namespace grainflow::constitutive {

struct StressUpdateResult {
  State y;                              // state at t_n + dt
  Mat3 sigma;                           // Cauchy stress at t_n + dt
  Eigen::Matrix<double, 6, 9> tangent;  // d sigma (Voigt) / d L_np1 (row-major L: xx xy xz yx yy yz zx zy zz)
};

/// Advances y_n over dt with L(t) linear from L_n to L_np1. No jump inside the step: a jump
/// of L at t_n is applied by the caller with Model::jump before calling this.
StressUpdateResult update_stress(const Model& model, const State& y_n, const Mat3& L_n, const Mat3& L_np1,
                                 double dt, bool want_tangent = true);

}  // namespace grainflow::constitutive
