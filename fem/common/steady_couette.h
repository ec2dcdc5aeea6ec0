// Steady Couette flow from the steady flow curve, without a mesh: the reference the solvers
// are checked against and the `steady` initial state of the cylindrical scene.
//
// Steady cylindrical Couette (inner wall R_i moving at U, outer R_o fixed): momentum
// (r^2 s_rtheta)' = 0 gives s_rtheta = C / r^2; the flow curve s = f(gamma_dot) inverted point
// by point gives gamma_dot(r) = f^-1(C / r^2); gamma_dot = r (u/r)' and u(R_o) = 0 give
// u(r) = -r * integral_r^R_o gamma_dot(r')/r' dr'; C follows from u(R_i) = U.
#pragma once

#include <vector>

#include "constitutive/model.h"

namespace grainflow::fem {

/// Steady simple shear of a model at fixed volume fraction: sigma_xy(g) is odd in g and
/// assumed increasing (a monotone flow curve).
class FlowCurve {
 public:
  FlowCurve(const constitutive::Model& model, double phi);
  /// Steady Cauchy stress under simple shear at rate g (the model's own flow curve).
  constitutive::Mat3 tensor(double g) const;
  double stress(double g) const { return tensor(g)(0, 1); }
  /// g with stress(g) = s (relative accuracy ~1e-14).
  double rate(double s) const;
  /// Rate where the coefficient law has a kink (its gamma_min floor; 0 if none).
  double kink_rate() const { return kink_rate_; }
  const constitutive::Model& model() const { return model_; }
  double phi() const { return phi_; }

 private:
  const constitutive::Model& model_;
  double phi_;
  double kink_rate_ = 0;
};

class SteadyCylindricalCouette {
 public:
  SteadyCylindricalCouette(const FlowCurve& curve, double inner_radius, double outer_radius, double wall_speed);
  /// s_rtheta(r) = C / r^2 (negative for U > 0: co-moving basis with x = theta, y = r).
  double shear_stress(double r) const { return C_ / (r * r); }
  double shear_rate(double r) const { return curve_.rate(shear_stress(r)); }
  double velocity(double r) const;
  /// Torque per unit length the inner cylinder applies to the material, -2 pi R_i^2 s(R_i).
  double torque() const;
  /// Radius beyond which |gamma_dot| < the law's kink rate (R_o if none): the band edge.
  double band_edge() const;
  double C() const { return C_; }

 private:
  /// -integral_a^b gamma_dot(r)/r dr at the current C.
  double integral(double C, double a, double b) const;
  const FlowCurve& curve_;
  double Ri_, Ro_, U_, C_ = 0;
  std::vector<double> r_, u_;  // fine table of the profile, cubic Hermite in between
};

}  // namespace grainflow::fem
