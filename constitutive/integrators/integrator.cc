#include "constitutive/integrators/integrator.h"

#include <sstream>

#include "constitutive/stress_update.h"

namespace grainflow::constitutive {

StepOutcome Integrator::integrate(const Model& model, State& y, double t0, double t1, const LoadingPath& path,
                                  Tangent* tangent) {
  StepOutcome out;
  if (tangent) tangent->dsigma_dL.setZero();
  const State y0 = y;
  try {
    step(model, y, t0, t1, path, tangent);
  } catch (const NumericalError& e) {
    y = y0;
    reset();
    out.ok = false;
    out.dt_scale = kFailureScale;
    out.message = e.what();
  }
  return out;
}

void Integrator::advance(const Model& model, State& y, double t0, double t1, const LoadingPath& path) {
  const StepOutcome r = integrate(model, y, t0, t1, path);
  if (!r.ok) throw NumericalError(r.message);
}

void Integrator::tangent_by_differences(const Model& model, const State& y0, double t0, double t1,
                                        const LoadingPath& path, double epsilon, Tangent& tangent) {
  const Mat3 L0 = path.L(t0), L1 = path.L_before(t1);
  const double e = epsilon * std::max(1.0, L1.cwiseAbs().maxCoeff());
  for (int k = 0; k < 9; ++k) {
    if (!tangent.wants(k)) continue;
    Mat3 E = Mat3::Zero();
    E(k / 3, k % 3) = e;
    State yp = y0, ym = y0;
    reset();
    step(model, yp, t0, t1, LinearVelocityGradient(L0, L1 + E, t0, t1), nullptr);
    reset();
    step(model, ym, t0, t1, LinearVelocityGradient(L0, L1 - E, t0, t1), nullptr);
    tangent.dsigma_dL.col(k) =
        (to_voigt(model.stress(yp, L1 + E)) - to_voigt(model.stress(ym, L1 - E))) / (2 * e);
  }
  // The perturbed runs must not be continued by the next call.
  reset();
}

IntegrationSettings integration_settings(const ParameterValues& v) {
  IntegrationSettings s;
  s.method = v.text("Method");
  s.time_step = v.real("Time step");
  s.tolerance = v.real("Tolerance");
  if (!(s.time_step > 0)) throw InputError("Integration/Time step must be positive");
  if (!(s.tolerance > 0 && s.tolerance < 1)) throw InputError("Integration/Tolerance must lie in (0, 1)");
  return s;
}

std::unique_ptr<Integrator> create_integrator(const IntegrationSettings& s) {
  ParameterValues v("Integration");
  std::ostringstream dt, tol, scale;
  dt.precision(17);
  tol.precision(17);
  scale.precision(17);
  dt << s.time_step;
  tol << s.tolerance;
  scale << s.stress_scale;
  v.set("Method", s.method);
  v.set("Time step", dt.str());
  v.set("Tolerance", tol.str());
  v.set("Stress scale", scale.str());
  return IntegratorRegistry::instance().create(s.method, v);
}

std::unique_ptr<Integrator> create_integrator(const IntegrationSettings& s, const Model&, const LoadingPath&) {
  return create_integrator(s);
}

}  // namespace grainflow::constitutive
