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

struct SeriesError {
  double max_abs = 0;  // over the checked times and both walls
  double seconds = 0;
};

SeriesError compare(const Overrides& o, const JeffreysStartupSeries& exact, std::initializer_list<double> times) {
  auto scene = make_scene(o);
  const auto r = run_couette(scene.settings, *scene.model);
  SeriesError e;
  for (double t : times)
    for (bool upper : {false, true})
      e.max_abs = std::max(e.max_abs, std::abs(value_at(r, t, upper) - exact.shear_stress(upper ? exact.H : 0.0, t)));
  e.seconds = r.stats.run_seconds;
  return e;
}

// Newtonian fluid (G = 0: c2 = c4 / tau_p leaves no structural stress), viscosity eta = 1,
// rho = H = U = 1 (diffusion time rho H^2 / eta = 1). Wall stresses at t = 0.1 ... 1 (from
// 1.78 at the moving plate and 0.29 at the fixed one to the steady 1) against the series.
// The time error dominates (128 cells change the result by < 1e-6) and is second order:
// measured 1.0e-4 at dt = 1e-3 and 2.7e-5 at dt = 5e-4 (largest at t = 0.1, where the
// layer from the jump at t = 0 is still thin).
TEST(PlanarCouette, NewtonianStartupSeries) {
  Overrides o = jeffreys_material(1.0, 0.0, 1.0);
  o["Boundary/End time"] = "1";
  o["Output/Interval"] = "0.05";
  o["Discretization/Cells"] = "32";
  const JeffreysStartupSeries exact{1.0, 1.0, 1.0, 0.0, 1.0, 1.0};
  o["Discretization/Time step"] = "0.001";
  const auto coarse = compare(o, exact, {0.1, 0.2, 0.5, 1.0});
  o["Discretization/Time step"] = "0.0005";
  const auto fine = compare(o, exact, {0.1, 0.2, 0.5, 1.0});
  std::printf("Newtonian start-up: max wall-stress error %.3e (dt 1e-3), %.3e (dt 5e-4), order %.2f; %.2f s\n",
              coarse.max_abs, fine.max_abs, std::log2(coarse.max_abs / fine.max_abs), fine.seconds);
  EXPECT_LT(fine.max_abs, 4e-5);
  EXPECT_GT(std::log2(coarse.max_abs / fine.max_abs), 1.7);
}

// Linear Jeffreys fluid: G = 1, tau = 1, eta_s = 0.1 (c4 = 0.2, c2 = 2.2), rho = H = 1: the
// start-up launches a shear wave (speed sqrt(G/rho) = 1, front width ~ eta_s/sqrt(rho G))
// that reflects between the plates while the structural stress relaxes. U = 1e-3 keeps the
// co-rotational (normal-stress) coupling at Wi^2 = 1e-6 relative, below the tolerance.
// Measured with 64 Q2 cells and dt = 2e-3: 2.1e-8, i.e. 2e-5 of G U/H = 1e-3.
TEST(PlanarCouette, JeffreysStartupSeries) {
  Overrides o = jeffreys_material(0.1, 1.0, 1.0);
  o["Boundary/Wall speed"] = "1e-3";
  o["Boundary/End time"] = "3";
  o["Output/Interval"] = "0.25";
  o["Discretization/Cells"] = "64";
  o["Discretization/Time step"] = "0.002";
  const JeffreysStartupSeries exact{1.0, 1.0, 0.1, 1.0, 1.0, 1e-3};
  const auto e = compare(o, exact, {0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0});
  std::printf("Jeffreys start-up: max wall-stress error %.3e of G U/H = 1e-3; %.2f s\n", e.max_abs, e.seconds);
  EXPECT_LT(e.max_abs, 5e-8);
}

}  // namespace
}  // namespace grainflow::fem::testing
