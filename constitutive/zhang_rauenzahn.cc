#include "constitutive/zhang_rauenzahn.h"

#include "constitutive/jaumann.h"
#include "constitutive/steady_shear.h"
#include "constitutive/zr_production.h"

namespace grainflow::constitutive {

ZhangRauenzahn::ZhangRauenzahn(std::unique_ptr<CoefficientLaw> law) : law_(std::move(law)) {}

Coefficients ZhangRauenzahn::coefficients(const State& y, const Mat3& L) const {
  return law_->evaluate(y[kPhi], Kinematics(L).gamma_eq);
}

// The Voigt matrix of a -> spin_terms(a, W) - inv_tau a on symmetric a, written out: with
// W_xy = p, W_xz = q, W_yz = r, spin_terms(a, W) = W a + (W a)^T has xx = 2 (p a_xy + q a_xz),
// xy = p (a_yy - a_xx) + q a_yz + r a_xz, and so on. Every entry is one product of the
// unit-vector construction (column j = to_voigt(spin_terms(E_j, W) - inv_tau E_j)), so the two
// agree bit for bit (constitutive tests); written out it costs no 3 x 3 products.
Eigen::Matrix<double, 6, 6> corotational_relaxation_operator(const Mat3& W, double inv_tau) {
  const double p = W(0, 1), q = W(0, 2), r = W(1, 2), t = inv_tau;
  Eigen::Matrix<double, 6, 6> A;
  A << -t, 0, 0, 2 * p, 2 * q, 0,   //
      0, -t, 0, -2 * p, 0, 2 * r,   //
      0, 0, -t, 0, -2 * q, -2 * r,  //
      -p, p, 0, -t, r, q,           //
      -q, 0, q, -r, -t, p,          //
      0, -r, r, -q, -p, -t;
  return A;
}

Mat3 ZhangRauenzahn::production(double phi, const Kinematics& k, const Coefficients& c, const Mat3& Ldot) const {
  return zr_production(k, c) + c4_rate_term(*law_, phi, k, Ldot);
}

Mat3 ZhangRauenzahn::stress(const State& y, const Mat3& L) const {
  const Kinematics k(L);
  return from_voigt(y.head<6>()) + law_->evaluate(y[kPhi], k.gamma_eq).c4 * k.D;
}

void ZhangRauenzahn::rate(const State& y, const Mat3& L, const Mat3& Ldot, State& ydot) const {
  const Kinematics k(L);
  const double phi = y[kPhi];
  const Coefficients c = law_->evaluate(phi, k.gamma_eq);
  const Mat3 S = from_voigt(y.head<6>());
  ydot.resize(7);
  ydot.head<6>() = to_voigt(spin_terms(S, k.W) - c.inv_tau() * S + production(phi, k, c, Ldot));
  ydot[kPhi] = -phi * k.D.trace();
}

void ZhangRauenzahn::rate_jacobian(const State& y, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& J) const {
  if (law_->depends_on_phi()) {
    Model::rate_jacobian(y, L, Ldot, J);
    return;
  }
  const Kinematics k(L);
  J = Eigen::MatrixXd::Zero(7, 7);
  J.topLeftCorner<6, 6>() = corotational_relaxation_operator(k.W, law_->evaluate(y[kPhi], k.gamma_eq).inv_tau());
  J(kPhi, kPhi) = -k.D.trace();
}

bool ZhangRauenzahn::affine_rate(double phi, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& A,
                                 Eigen::VectorXd& b) const {
  const Kinematics k(L);
  // With phi changing (tr D != 0) a phi-dependent law makes the rate non-linear in the state.
  if (law_->depends_on_phi() && k.D.trace() != 0) return false;
  const Coefficients c = law_->evaluate(phi, k.gamma_eq);
  A = Eigen::MatrixXd::Zero(7, 7);
  b = Eigen::VectorXd::Zero(7);
  A.topLeftCorner<6, 6>() = corotational_relaxation_operator(k.W, c.inv_tau());
  A(kPhi, kPhi) = -k.D.trace();
  b.head<6>() = to_voigt(production(phi, k, c, Ldot));
  return true;
}

State ZhangRauenzahn::steady_state(const Mat3& L, double phi) const {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  const Kinematics k(L);
  const Coefficients c = law_->evaluate(phi, k.gamma_eq);
  if (!(c.inv_tau() > 0)) throw NumericalError("no steady state: tau_p and tau_f of the Material/Coefficient law are both infinite (it never relaxes)");
  const Eigen::Matrix<double, 6, 6> A6 = corotational_relaxation_operator(k.W, c.inv_tau());
  State y = rest_state(phi);
  y.head<6>() = A6.fullPivLu().solve(-to_voigt(production(phi, k, c, Mat3::Zero())));
  return y;
}

Mat3 ZhangRauenzahn::steady_shear_stress(double gamma_dot, double phi) const {
  if (gamma_dot == 0) return Mat3::Zero();
  return constitutive::steady_shear_stress(law_->evaluate(phi, std::abs(gamma_dot)), gamma_dot).tensor();
}

void ZhangRauenzahn::jump(State& y, const Mat3& L_before, const Mat3& L_after) const {
  // sigma jumps by c4(before) (D+ - D-): sigma_p absorbs (c4(before) - c4(after)) D+.
  const Kinematics kb(L_before), ka(L_after);
  const double c4b = law_->evaluate(y[kPhi], kb.gamma_eq).c4;
  const double c4a = law_->evaluate(y[kPhi], ka.gamma_eq).c4;
  if (c4b != c4a) y.head<6>() += (c4b - c4a) * to_voigt(ka.D);
}

GRAINFLOW_REGISTER(Model, "zhang_rauenzahn",
                   "Zhang-Rauenzahn Jaumann-rate stress evolution (docs/model.md, Zhang-Rauenzahn law)", {},
                   [](const ParameterValues& v) {
                     return std::unique_ptr<Model>(new ZhangRauenzahn(create_coefficient_law(v)));
                   })

}  // namespace grainflow::constitutive
