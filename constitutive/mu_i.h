// `mu_i`: the mu(I) rheology of dense granular flow (GDR MiDi 2004; Jop, Forterre & Pouliquen
// 2006) with phi(I) for volume-controlled flow (docs/model.md, "mu(I) law").
//
//   I = gamma_eq d sqrt(rho_s / p),  gamma_eq = sqrt(2 D:D) (the project's shear-rate invariant)
//   mu(I) = mu_s + (mu_2 - mu_s) / (1 + I_0 / I),   phi(I) = phi_max - b I
//
// At a fixed volume fraction phi (the DEM's and the point driver's volume-controlled scenes)
// phi(I) is inverted: I = (phi_max - phi) / b, p = rho_s (gamma_eq d / I)^2, and the Cauchy
// stress (tension positive) is the tensorial form of Jop et al. 2006:
//
//   sigma = -p 1 + mu(I) p 2 D' / gamma_eq',   D' = dev D, gamma_eq' = sqrt(2 D':D')
//
// (sigma_xy = mu(I) p in simple shear). The law has no memory: the state is the seven common
// entries with the structural stress y[0..5] identically zero and phi in y[6]; the stress is a
// function of (L, phi) alone, so a jump of L is a jump of the stress and Model::jump has nothing
// to do. At gamma_eq = 0 the stress is zero for every phi (the law says nothing about static
// packings); a flowing state with phi >= phi_max does not exist (I -> 0, p -> inf): NumericalError.
#pragma once

#include "constitutive/model.h"

namespace grainflow::constitutive {

struct MuIParameters {
  // mu_s, mu_2, I_0 of Jop et al. 2006 for glass beads (order of magnitude only); phi_max, b
  // so that the default phi = 0.6 of subsection Material flows at I = 0.1; d and rho_s of the
  // DEM's default grain (radius 1, mass 1).
  double mu_s = 0.383;                          // friction at I -> 0 [-]
  double mu_2 = 0.643;                          // friction at I -> inf [-]
  double I_0 = 0.279;                           // inertial number of the mid-point [-]
  double phi_max = 0.63;                        // volume fraction at I -> 0 [-]
  double phi_slope = 0.3;                       // b in phi(I) = phi_max - b I [-]
  double grain_diameter = 2.0;                  // d [length]
  double grain_density = 0.238732414637843;     // rho_s = 3 / (4 pi) [mass / length^3]

  /// mu(I); mu_s at I = 0.
  double friction(double I) const;
  /// I = (phi_max - phi) / b; NumericalError naming phi and phi_max where phi >= phi_max.
  double inertial_number(double phi) const;
  /// p = rho_s (gamma_eq d / I)^2.
  double pressure(double gamma_eq, double I) const;
  /// InputError naming the key where a value is outside the law's domain (mu_2 < mu_s).
  void check() const;
};

class MuI final : public Model {
 public:
  explicit MuI(const MuIParameters& p);

  std::string name() const override { return "mu_i"; }
  /// The rest state; NumericalError where phi >= phi_max and L shears (no flowing state).
  State steady_state(const Mat3& L, double phi) const override;
  Mat3 stress(const State& y, const Mat3& L) const override;
  /// Only phi changes: dphi/dt = -phi tr D.
  void rate(const State& y, const Mat3& L, const Mat3& Ldot, State& ydot) const override;
  void rate_jacobian(const State& y, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& J) const override;
  /// Nothing to do: the stress follows L at once.
  void jump(State& y, const Mat3& L_before, const Mat3& L_after) const override;
  /// The rate is linear in the state for every L: the `exact` integrator applies.
  bool affine_rate(double phi, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& A,
                   Eigen::VectorXd& b) const override;

  const MuIParameters& parameters() const { return p_; }

 private:
  MuIParameters p_;
};

/// The keys of subsection Material/mu_i (mu_s, mu_2, I0, phi_max, phi_slope, grain_diameter,
/// grain_density), checked.
MuIParameters mu_i_parameters(const ParameterValues& material);

}  // namespace grainflow::constitutive
