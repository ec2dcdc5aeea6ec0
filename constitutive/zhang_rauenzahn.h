// The Zhang-Rauenzahn law (docs/model.md, Zhang-Rauenzahn law):
//   D_J sigma/Dt + sigma/tau = c1 I + c2 D + c3 D.D + c4 D_J D/Dt,  1/tau = 1/tau_p + 1/tau_f,
// integrated through the split sigma = sigma_p + c4 D, which removes dD/dt:
//   D_J sigma_p/Dt + sigma_p/tau = c1 I + (c2 - c4/tau) D + c3 D.D - (dc4/dt) D,
// and dphi/dt = -phi tr(D). The state holds sigma_p and phi.
#pragma once

#include <memory>

#include "constitutive/coefficient_law.h"
#include "constitutive/model.h"

namespace grainflow::constitutive {

class ZhangRauenzahn final : public Model {
 public:
  explicit ZhangRauenzahn(std::unique_ptr<CoefficientLaw> law);

  std::string name() const override { return "zhang_rauenzahn"; }
  State steady_state(const Mat3& L, double phi) const override;
  Mat3 stress(const State& y, const Mat3& L) const override;
  void rate(const State& y, const Mat3& L, const Mat3& Ldot, State& ydot) const override;
  void rate_jacobian(const State& y, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& J) const override;
  void jump(State& y, const Mat3& L_before, const Mat3& L_after) const override;
  /// The closed form of constitutive/steady_shear.h.
  Mat3 steady_shear_stress(double gamma_dot, double phi) const override;
  double flow_curve_kink_rate() const override { return law_->gamma_min(); }
  bool affine_rate(double phi, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& A,
                   Eigen::VectorXd& b) const override;

  const CoefficientLaw& law() const { return *law_; }
  /// Coefficients at the state y under L (the floor gamma_min applied by the law).
  Coefficients coefficients(const State& y, const Mat3& L) const;

 private:
  /// Production terms c1 I + (c2 - c4/tau) D + c3 D.D - (dc4/dt) D of the sigma_p equation.
  Mat3 production(double phi, const Kinematics& k, const Coefficients& c, const Mat3& Ldot) const;
  std::unique_ptr<CoefficientLaw> law_;
};

/// d(sigma_p)/dt = A_spin(W, 1/tau) sigma_p + ..., as a 6x6 operator on Voigt vectors.
Eigen::Matrix<double, 6, 6> corotational_relaxation_operator(const Mat3& W, double inv_tau);

}  // namespace grainflow::constitutive
