// `exact`: where L is constant the law is an affine linear ODE y' = A y + b, solved in
// closed form with a matrix exponential. The propagator is cached: a run at
// constant L and output interval pays one matrix exponential. Where L varies smoothly
// (oscillatory, file histories) the same augmented system is advanced by the fourth-order
// Magnus integrator with two Gauss points per step.
#include <unsupported/Eigen/MatrixFunctions>

#include "constitutive/integrators/integrator.h"

namespace grainflow::constitutive {
namespace {

class ExactIntegrator final : public Integrator {
 public:
  explicit ExactIntegrator(const ParameterValues& v) : dt_(v.real("Time step")) {}
  std::string name() const override { return "exact"; }

 protected:
  // The tangent: central differences of this step, which is a smooth function of L(t1) (a
  // matrix exponential or a fixed number of Magnus steps); increment 1e-6 relative, so
  // truncation and rounding are both ~1e-10 relative.
  void step(const Model& model, State& y, double t0, double t1, const LoadingPath& path, Tangent* tangent) override {
    if (tangent) {
      tangent_by_differences(model, y, t0, t1, path, 1e-6, *tangent);
    }
    advance_exactly(model, y, t0, t1, path);
  }

 private:
  void advance_exactly(const Model& model, State& y, double t0, double t1, const LoadingPath& path) {
    const double h = t1 - t0;
    if (h <= 0) return;
    const int n = model.state_size();
    if (path.constant_on(t0, t1)) {
      const Mat3 L = path.L(0.5 * (t0 + t1));
      // The affine operator is a function of (L, phi) alone: a repeated step at the same L,
      // phi and h reuses the propagator without evaluating the model.
      // Output times k*dt make h differ in its last bits from step to step: equal within 1e-13.
      const bool hit = std::abs(h - h_) <= 1e-13 * h && L == cachedL_ && y[Model::kPhi] == cachedPhi_ && &model == cachedModel_;
      if (!hit) {
        affine(model, y, L, Mat3::Zero(), t0);
        cachedL_ = L;
        cachedPhi_ = y[Model::kPhi];
        cachedModel_ = &model;
        // y(h) = y* + e^{Ah} (y0 - y*) with the fixed point y* = -A^-1 b. Written this way a
        // stiff A (tau_f -> 0) costs no accuracy: e^{Ah} underflows to 0 and y* comes from one
        // LU solve. Where A is singular (no relaxation), the augmented exponential is used.
        // Any fixed point will do (the phi row of A may vanish): accept the LU solution when it
        // solves A y* = -b to rounding.
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(A_);
        const Eigen::VectorXd ystar = lu.solve(-b_);
        const double residual = (A_ * ystar + b_).norm();
        Phi_ = (A_ * h).exp();
        if (ystar.allFinite() && residual <= 1e-13 * (A_.norm() * ystar.norm() + b_.norm())) {
          Gamma_ = ystar - Phi_ * ystar;
        } else {
          Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
          M.topLeftCorner(n, n) = A_ * h;
          M.topRightCorner(n, 1) = b_ * h;
          const Eigen::MatrixXd E = M.exp();
          Phi_ = E.topLeftCorner(n, n);
          Gamma_ = E.topRightCorner(n, 1);
        }
        h_ = h;
      }
      y = Phi_ * y + Gamma_;
      ++stats_.steps;
      return;
    }
    // Fourth-order Magnus on the augmented system: Omega = h/2 (M1 + M2) + sqrt(3)/12 h^2 [M2, M1].
    const int steps = std::max(1, int(std::ceil(h / dt_ - 1e-9)));
    if (n == 7)
      magnus<8>(model, y, t0, h / steps, steps, path);  // the ZR state: fixed-size, no heap
    else
      magnus<Eigen::Dynamic>(model, y, t0, h / steps, steps, path);
  }

  template <int N>
  void magnus(const Model& model, State& y, double t0, double k, int steps, const LoadingPath& path) {
    using Mat = Eigen::Matrix<double, N, N>;
    using Vec = Eigen::Matrix<double, N, 1>;
    const int n = model.state_size();
    const double c1 = 0.5 - std::sqrt(3.0) / 6.0, c2 = 0.5 + std::sqrt(3.0) / 6.0;
    Vec ya(n + 1);
    ya.head(n) = y;
    ya[n] = 1.0;
    Mat M1 = Mat::Zero(n + 1, n + 1), M2 = Mat::Zero(n + 1, n + 1);
    State yn(n);
    for (int s = 0; s < steps; ++s) {
      const double t = t0 + s * k;
      const double ta = t + c1 * k, tb = t + c2 * k;
      yn = ya.head(n);
      affine(model, yn, path.L(ta), path.Ldot(ta), ta);
      M1.topLeftCorner(n, n) = A_;
      M1.topRightCorner(n, 1) = b_;
      affine(model, yn, path.L(tb), path.Ldot(tb), tb);
      M2.topLeftCorner(n, n) = A_;
      M2.topRightCorner(n, 1) = b_;
      const Mat Omega = 0.5 * k * (M1 + M2) + (std::sqrt(3.0) / 12.0) * k * k * (M2 * M1 - M1 * M2);
      ya = Omega.exp() * ya;
      ++stats_.steps;
    }
    y = ya.head(n);
  }

  void affine(const Model& model, const State& y, const Mat3& L, const Mat3& Ldot, double t) {
    if (!model.affine_rate(y[Model::kPhi], L, Ldot, A_, b_))
      throw InputError("integration method 'exact' needs a rate that is affine in the state (model " + model.name() +
                       " is not, at t = " + std::to_string(t) + "): use implicit or cvode");
    ++stats_.rate_evaluations;
  }
  double dt_;
  Eigen::MatrixXd A_, Phi_;
  Eigen::VectorXd b_, Gamma_;
  double h_ = -1, cachedPhi_ = NAN;
  Mat3 cachedL_ = Mat3::Constant(NAN);
  const Model* cachedModel_ = nullptr;
};

}  // namespace

GRAINFLOW_REGISTER(Integrator, "exact",
                   "matrix exponential for constant L (exact to rounding), 4th-order Magnus where L varies", {},
                   [](const ParameterValues& v) { return std::unique_ptr<Integrator>(new ExactIntegrator(v)); })

}  // namespace grainflow::constitutive
