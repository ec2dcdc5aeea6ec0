// What a finite-element solver hands the integration step at a quadrature point: the
// velocity gradient linear in time between its values at the ends of the coupled step, and
// the call of Integrator::integrate over it (the one integration step, integrators/integrator.h).
#pragma once

#include "constitutive/integrators/integrator.h"

namespace grainflow::constitutive {

/// L(t) linear from L0 at t0 to L1 at t1 (constant beyond), no jumps: one step of a solver
/// whose velocity is piecewise linear in time.
class LinearVelocityGradient final : public LoadingPath {
 public:
  LinearVelocityGradient(const Mat3& L0, const Mat3& L1, double t0, double t1)
      : L0_(L0), L1_(L1), t0_(t0), dt_(t1 - t0) {}
  Mat3 L(double t) const override {
    if (t >= t0_ + dt_) return L1_;
    return L0_ + (std::max(t - t0_, 0.0) / dt_) * (L1_ - L0_);
  }
  Mat3 Ldot(double) const override { return (L1_ - L0_) / dt_; }
  bool constant_on(double, double) const override { return L0_ == L1_; }
  double end_time() const override { return t0_ + dt_; }

 private:
  Mat3 L0_, L1_;
  double t0_, dt_;
};

/// One integration step of y over dt with L linear from L_n to L_np1 (t from 0 to dt). No
/// jump inside the step: a jump of L at t_n is applied by the caller with Model::jump first.
inline StepOutcome update_stress(Integrator& integrator, const Model& model, State& y, const Mat3& L_n,
                                 const Mat3& L_np1, double dt, Tangent* tangent = nullptr) {
  return integrator.integrate(model, y, 0.0, dt, LinearVelocityGradient(L_n, L_np1, 0.0, dt), tangent);
}

}  // namespace grainflow::constitutive
