// `implicit`: SDIRK2 (second order, L-stable) with Newton, for velocity gradients that vary
// within a step or models that are not affine. Steps of at most `Time step`, the last one of
// an interval shortened so that output and switch times are hit exactly.
#include <cmath>

#include "constitutive/integrators/integrator.h"
#include "constitutive/integrators/sdirk2.h"

namespace grainflow::constitutive {
namespace {

class ImplicitIntegrator final : public Integrator {
 public:
  explicit ImplicitIntegrator(const ParameterValues& v) : dt_(v.real("Time step")) {}
  std::string name() const override { return "implicit"; }

  void advance(const Model& model, State& y, double t0, double t1, const LoadingPath& path) override {
    const double h = t1 - t0;
    if (h <= 0) return;
    const int steps = std::max(1, int(std::ceil(h / dt_ - 1e-9)));
    const double k = h / steps;
    const double mid = 0.5 * (t0 + t1);
    const bool constant = path.constant_on(t0, t1);
    const Mat3 Lc = path.L(mid);
    auto at = [&](double t, Mat3& L, Mat3& Ldot) {
      if (constant) {
        L = Lc;
        Ldot.setZero();
      } else {
        // Right limits are taken inside the open interval, never at a jump.
        const double tt = std::min(std::max(t, t0 + 1e-12 * h), t1 - 1e-12 * h);
        L = path.L(t == t1 ? t : tt);
        if (t == t1) L = path.L_before(t1);
        Ldot = path.Ldot(tt);
      }
    };
    for (int s = 0; s < steps; ++s) {
      const double t = t0 + s * k;
      y = sdirk2::step(model, y, t, s + 1 == steps ? t1 - t : k, at, stats_);
    }
  }

 private:
  double dt_;
};

}  // namespace

GRAINFLOW_REGISTER(Integrator, "implicit", "SDIRK2: second-order, L-stable, Newton on each stage", {},
                   [](const ParameterValues& v) { return std::unique_ptr<Integrator>(new ImplicitIntegrator(v)); })

}  // namespace grainflow::constitutive
