// Time stepping of the momentum balance: variable-step BDF2 (L-stable, second order; a step
// ratio above 1 + sqrt(2) would make it unstable, so larger ratios restart with backward
// Euler), with the wall speed from the protocol. The stress at each quadrature point is
// advanced by the constitutive module's SDIRK2 update over the same step, with L linear in
// time between the step ends; both are second order, so the coupled step is.
#pragma once

#include <cmath>
#include <vector>

#include "fem/common/couette_settings.h"

namespace grainflow::fem {

/// du/dt at t_{n+1} ~ a0 u_{n+1} + a1 u_n + a2 u_{n-1}.
struct BdfCoefficients {
  double a0, a1, a2;
  static BdfCoefficients euler(double h) { return {1.0 / h, -1.0 / h, 0.0}; }
  static BdfCoefficients bdf2(double h, double h_prev) {
    const double w = h / h_prev;
    return {(1 + 2 * w) / ((1 + w) * h), -(1 + w) / h, w * w / ((1 + w) * h)};
  }
  /// Largest h / h_prev for which variable-step BDF2 stays zero-stable (with a margin).
  static constexpr double max_ratio = 2.4;
};

/// Speed of the moving wall, U(t) = Wall speed * gamma_dot(t) of the Boundary's shear history
/// at unit rate (common/shear_history.h).
class WallMotion {
 public:
  explicit WallMotion(const BoundarySettings& b);
  /// Speed just after t (right limit).
  double after(double t) const;
  /// Speed just before t (left limit); before t = 0: 0 from rest, U from the steady state.
  double before(double t) const;
  /// Times in [0, end) where the speed jumps.
  std::vector<double> jumps() const;

 private:
  BoundarySettings b_;
};

}  // namespace grainflow::fem
