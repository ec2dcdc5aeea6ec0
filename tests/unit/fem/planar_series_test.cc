// Planar start-up against the analytic series (Newtonian; linear Jeffreys / Maxwell).
#include <gtest/gtest.h>

#include <cmath>

#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

double value_at(const CouetteResult& r, double t, bool upper) {
  for (const auto& w : r.wall)
    if (std::abs(w.t - t) < 1e-9) return upper ? w.s_upper : w.s_lower;
  ADD_FAILURE() << "no sample at t = " << t;
  return NAN;
}

// Newtonian fluid (G = 0: c2 = c4 / tau_p leaves no structural stress), viscosity eta = 1,
// rho = H = U = 1 (diffusion time rho H^2 / eta = 1). The series converges fast for t > 0.
TEST(PlanarCouette, NewtonianStartupSeries) {
  Overrides o = jeffreys_material(1.0, 0.0, 1.0);
  o["Boundary/End time"] = "1";
  o["Output/Interval"] = "0.05";
  o["Discretization/Cells"] = "32";
  o["Discretization/Degree"] = "2";
  o["Discretization/Time step"] = "0.005";
  auto scene = make_scene(o);
  const auto r = run_couette(scene.settings, *scene.model);
  const JeffreysStartupSeries exact{1.0, 1.0, 1.0, 0.0, 1.0, 1.0};
  double max_err = 0;
  for (double t : {0.05, 0.1, 0.2, 0.5, 1.0}) {
    for (bool upper : {false, true}) {
      const double e = std::abs(value_at(r, t, upper) - exact.shear_stress(upper ? 1.0 : 0.0, t));
      max_err = std::max(max_err, e);
      std::printf("t=%g upper=%d fem=%.8f exact=%.8f\n", t, upper, value_at(r, t, upper), exact.shear_stress(upper ? 1.0 : 0.0, t));
    }
  }
  std::printf("Newtonian start-up: max |wall stress error| = %.3e (steps %ld, %.3f s)\n", max_err, r.stats.steps,
              r.stats.run_seconds);
  EXPECT_LT(max_err, 1e-4);
}

}  // namespace
}  // namespace grainflow::fem::testing
