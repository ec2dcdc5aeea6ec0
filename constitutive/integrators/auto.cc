// `auto` (the default): `exact` wherever the model's rate is affine in the state for the
// current velocity gradient, `cvode` elsewhere (benchmarks/structure_work_precision: on the
// non-affine structured_zr law CVODE reaches a stress error of 1e-6 12-110 times faster than
// fixed SDIRK2 steps).
#include "constitutive/integrators/integrator.h"

namespace grainflow::constitutive {
namespace {

class AutoIntegrator final : public Integrator {
 public:
  explicit AutoIntegrator(const ParameterValues& v)
      : exact_(IntegratorRegistry::instance().create("exact", v)),
        implicit_(IntegratorRegistry::instance().create("cvode", v)) {}
  std::string name() const override { return "auto"; }
  void reset() override {
    exact_->reset();
    implicit_->reset();
  }

 protected:
  void step(const Model& model, State& y, double t0, double t1, const LoadingPath& path, Tangent* tangent) override {
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    const double mid = 0.5 * (t0 + t1);
    Integrator& use = model.affine_rate(y[Model::kPhi], path.L(mid), path.Ldot(mid), A, b) ? *exact_ : *implicit_;
    const StepOutcome r = use.integrate(model, y, t0, t1, path, tangent);
    if (!r.ok) throw NumericalError(r.message);
    const auto& e = exact_->stats();
    const auto& i = implicit_->stats();
    stats_.steps = e.steps + i.steps;
    stats_.rate_evaluations = e.rate_evaluations + i.rate_evaluations;
    stats_.jacobian_evaluations = e.jacobian_evaluations + i.jacobian_evaluations;
    stats_.factorizations = e.factorizations + i.factorizations;
  }

 private:
  std::unique_ptr<Integrator> exact_, implicit_;  // implicit_: the non-affine integrator (cvode)
};

}  // namespace

GRAINFLOW_REGISTER(Integrator, "auto", "exact where the rate is affine in the state, cvode elsewhere", {},
                   [](const ParameterValues& v) { return std::unique_ptr<Integrator>(new AutoIntegrator(v)); })

}  // namespace grainflow::constitutive
