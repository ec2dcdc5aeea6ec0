// `cvode`: SUNDIALS CVODE (BDF, dense direct linear solver, analytic Jacobian from the model):
// the independent reference. Relative tolerance `Tolerance`, absolute tolerance
// Tolerance * stress scale on the stress components. Integration continues across calls
// until reset() (a jump), where CVODE restarts.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <sstream>

#include "constitutive/integrators/integrator.h"

namespace grainflow::constitutive {
namespace {

struct CvodeUserData {
  const Model* model;
  const LoadingPath* path;
  double t0, t1;
  State y, f;
  Eigen::MatrixXd J;
};

// L inside (t0, t1]: at t1 the left limit, so a jump at t1 is not seen early.
void path_at(const CvodeUserData& d, double t, Mat3& L, Mat3& Ldot) {
  if (t >= d.t1) {
    L = d.path->L_before(d.t1);
    Ldot = d.path->Ldot(std::max(d.t0, d.t1 - 1e-12 * std::max(1.0, std::abs(d.t1))));
  } else {
    L = d.path->L(std::max(t, d.t0));
    Ldot = d.path->Ldot(std::max(t, d.t0));
  }
}

int cvode_rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto& d = *static_cast<CvodeUserData*>(user);
  const int n = d.model->state_size();
  Eigen::Map<const Eigen::VectorXd> yv(N_VGetArrayPointer(y), n);
  Mat3 L, Ldot;
  path_at(d, t, L, Ldot);
  d.y = yv;
  d.model->rate(d.y, L, Ldot, d.f);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ydot), n) = d.f;
  return d.f.allFinite() ? 0 : 1;
}

int cvode_jac(realtype t, N_Vector y, N_Vector, SUNMatrix Jm, void* user, N_Vector, N_Vector, N_Vector) {
  auto& d = *static_cast<CvodeUserData*>(user);
  const int n = d.model->state_size();
  Mat3 L, Ldot;
  path_at(d, t, L, Ldot);
  d.y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y), n);
  d.model->rate_jacobian(d.y, L, Ldot, d.J);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) SM_ELEMENT_D(Jm, i, j) = d.J(i, j);
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) {
    std::ostringstream msg;
    msg << "CVODE " << what << " failed with flag " << flag;
    throw NumericalError(msg.str());
  }
}

class CvodeIntegrator final : public Integrator {
 public:
  explicit CvodeIntegrator(const ParameterValues& v)
      : tol_(v.real("Tolerance")), scale_(v.has("Stress scale") ? v.real("Stress scale") : 1.0) {
    check(SUNContext_Create(nullptr, &ctx_), "context");
  }
  ~CvodeIntegrator() override {
    release();
    SUNContext_Free(&ctx_);
  }
  std::string name() const override { return "cvode"; }
  void reset() override { started_ = false; }

 protected:
  // The tangent: central differences of whole CVODE runs. Their error is the run's error
  // (~Tolerance) over the increment plus the increment squared, so the increment is
  // Tolerance^(1/3) relative (tangent error ~Tolerance^(2/3); Newton then converges linearly
  // at that rate, which only costs iterations, never accuracy).
  void step(const Model& model, State& y, double t0, double t1, const LoadingPath& path, Tangent* tangent) override {
    if (tangent) tangent_by_differences(model, y, t0, t1, path, std::cbrt(tol_), *tangent);
    run(model, y, t0, t1, path);
  }

 private:
  void run(const Model& model, State& y, double t0, double t1, const LoadingPath& path) {
    if (t1 <= t0) return;
    const int n = model.state_size();
    data_.model = &model;
    data_.path = &path;
    data_.t0 = t0;
    data_.t1 = t1;
    // CVODE's history is valid only on one smooth piece at constant... restart whenever the
    // caller does not continue the last call or the velocity gradient description changes.
    // The caller continues the last call only if it hands back the state that call returned
    // (a finite-element solver integrates many points from the same time).
    const bool continues = started_ && t0 == last_t_ && n == n_ && path.constant_on(t0, t1) == last_constant_ &&
                           (!last_constant_ || path.L(0.5 * (t0 + t1)) == last_L_) && y == last_y_;
    if (!continues) start(y, t0, n);
    last_constant_ = path.constant_on(t0, t1);
    last_L_ = path.L(0.5 * (t0 + t1));
    check(CVodeSetStopTime(mem_, t1), "SetStopTime");
    realtype tret = t0;
    const int flag = CVode(mem_, t1, y_, &tret, CV_NORMAL);
    if (flag < 0) {
      std::ostringstream msg;
      msg << "CVODE failed (flag " << flag << ") between t = " << t0 << " and " << t1;
      throw NumericalError(msg.str());
    }
    y = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y_), n);
    last_y_ = y;
    last_t_ = t1;
    long nst = 0, nfe = 0, nje = 0, nlu = 0;
    CVodeGetNumSteps(mem_, &nst);
    CVodeGetNumRhsEvals(mem_, &nfe);
    CVodeGetNumJacEvals(mem_, &nje);
    CVodeGetNumLinSolvSetups(mem_, &nlu);
    stats_.steps = base_.steps + nst;
    stats_.rate_evaluations = base_.rate_evaluations + nfe;
    stats_.jacobian_evaluations = base_.jacobian_evaluations + nje;
    stats_.factorizations = base_.factorizations + nlu;
  }

  void start(const State& y, double t0, int n) {
    base_ = stats_;
    release();
    n_ = n;
    y_ = N_VNew_Serial(n, ctx_);
    abstol_ = N_VNew_Serial(n, ctx_);
    for (int i = 0; i < n; ++i) {
      NV_Ith_S(y_, i) = y[i];
      NV_Ith_S(abstol_, i) = tol_ * (i < 6 ? scale_ : 1.0);
    }
    mem_ = CVodeCreate(CV_BDF, ctx_);
    check(CVodeInit(mem_, cvode_rhs, t0, y_), "Init");
    check(CVodeSVtolerances(mem_, tol_, abstol_), "tolerances");
    A_ = SUNDenseMatrix(n, n, ctx_);
    LS_ = SUNLinSol_Dense(y_, A_, ctx_);
    check(CVodeSetLinearSolver(mem_, LS_, A_), "SetLinearSolver");
    check(CVodeSetJacFn(mem_, cvode_jac), "SetJacFn");
    check(CVodeSetUserData(mem_, &data_), "SetUserData");
    check(CVodeSetMaxNumSteps(mem_, 1000000), "SetMaxNumSteps");
    started_ = true;
  }
  void release() {
    if (mem_) CVodeFree(&mem_);
    if (LS_) SUNLinSolFree(LS_);
    if (A_) SUNMatDestroy(A_);
    if (y_) N_VDestroy(y_);
    if (abstol_) N_VDestroy(abstol_);
    mem_ = nullptr;
    LS_ = nullptr;
    A_ = nullptr;
    y_ = abstol_ = nullptr;
  }

  double tol_, scale_;
  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr, abstol_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  CvodeUserData data_{};
  bool started_ = false, last_constant_ = false;
  Mat3 last_L_ = Mat3::Zero();
  State last_y_;
  double last_t_ = 0;
  int n_ = 0;
  IntegratorStats base_;
};

}  // namespace

GRAINFLOW_REGISTER(Integrator, "cvode", "SUNDIALS CVODE, BDF with dense direct solver (reference)", {},
                   [](const ParameterValues& v) { return std::unique_ptr<Integrator>(new CvodeIntegrator(v)); })

}  // namespace grainflow::constitutive
