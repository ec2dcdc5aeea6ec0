// The memoryless mu(I) law (constitutive/mu_i.h) through the Couette solver: a planar start-up
// from rest reaches the analytic steady wall stress mu(I) p, p = rho_s (gamma_dot d / I)^2,
// I = (phi_max - phi)/b, and the steady initial state of the flow curve is that stress at once.
#include <gtest/gtest.h>

#include <cmath>

#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

// H = 1, U = 1: gamma_dot = 1. I = (0.63 - 0.6)/0.3 = 0.1, p = (0.05/0.1)^2 = 0.25,
// mu = 0.383 + 0.26/(1 + 2.79) = 0.4516, sigma_xy = 0.1129. The tangent viscosity
// 2 sigma_xy / gamma_dot = 0.226 with rho = 1 gives the slowest mode's time H^2 rho/(pi^2 eta)
// = 0.45 near the steady state; from rest the interior starts with zero tangent viscosity
// (sigma_xy ~ gamma_dot^2), so the start-up is slower at first: the wall stresses were 6e-6
// from steady at t = 6 and 1e-9 at t = 10 (measured).
Overrides mu_i_flow(const std::string& initial, const std::string& method) {
  return {{"Material/Model", "mu_i"},       {"Material/mu_s", "0.383"},       {"Material/mu_2", "0.643"},
          {"Material/I0", "0.279"},         {"Material/phi_max", "0.63"},     {"Material/phi_slope", "0.3"},
          {"Material/grain_diameter", "0.05"}, {"Material/grain_density", "1"}, {"Material/Volume fraction", "0.6"},
          {"Material/Density", "1"},        {"Boundary/Protocol", "startup"}, {"Boundary/Wall speed", "1"},
          {"Boundary/End time", "10"},       {"Boundary/Initial state", initial}, {"Discretization/Cells", "16"},
          {"Discretization/Time step", "0.02"}, {"Integration/Method", method}};
}

double analytic_wall_stress() {
  const double I = (0.63 - 0.6) / 0.3, p = 1.0 * std::pow(1.0 * 0.05 / I, 2);
  return (0.383 + (0.643 - 0.383) / (1 + 0.279 / I)) * p;
}

// Both walls carry the analytic stress at the end (the profile is uniform in steady planar
// Couette and linear u is exact in the elements). Bound 1e-7 relative: the transient has
// decayed to ~1e-9 at t = 10; auto (exact: no state to integrate) and implicit (SDIRK2) alike.
TEST(MuICouette, PlanarStartupReachesTheAnalyticWallStress) {
  const double s = analytic_wall_stress();
  for (const char* method : {"auto", "implicit"}) {
    auto scene = make_scene(mu_i_flow("rest", method));
    const CouetteResult r = run_couette(scene.settings, *scene.model);
    ASSERT_FALSE(r.wall.empty());
    const WallSample& w = r.wall.back();
    std::printf("%s: wall stress %.10g %.10g, analytic %.10g, %d steps\n", method, w.s_lower, w.s_upper, s,
                int(r.wall.size()));
    EXPECT_NEAR(w.s_upper, s, 1e-7 * s) << method;
    EXPECT_NEAR(w.s_lower, s, 1e-7 * s) << method;
    // Early on the moving wall carries more than the steady stress (the layer next to it shears
    // faster than U/H) and the fixed wall less: the flow did start from rest.
    bool transient = false;
    for (const auto& x : r.wall)
      if (x.t > 0 && x.t < 0.5 && std::abs(x.s_lower - s) > 0.1 * s) transient = true;
    EXPECT_TRUE(transient) << method;
  }
}

TEST(MuICouette, SteadyInitialStateIsTheFlowCurveStress) {
  const double s = analytic_wall_stress();
  auto o = mu_i_flow("steady", "auto");
  o["Boundary/End time"] = "0.5";
  auto scene = make_scene(o);
  const CouetteResult r = run_couette(scene.settings, *scene.model);
  // Exact linear profile and a memoryless law: the stress is s everywhere from t = 0; the
  // Newton residual stops at 1e-3 of the tolerance: 1e-9 relative.
  for (const auto& w : r.wall) {
    EXPECT_NEAR(w.s_upper, s, 1e-9 * s) << "t = " << w.t;
    EXPECT_NEAR(w.s_lower, s, 1e-9 * s) << "t = " << w.t;
  }
}

// Cylindrical Couette from the steady flow curve (fem/common/steady_couette.h inverts
// sigma = mu(I) rho_s d^2 gamma_dot^2 / I^2): the torque is the same on both walls,
// s_inner R_i^2 = s_outer R_o^2 (R_o/R_i = 2: a ratio of 4), and stays so (steady).
// 1e-6 relative: the tabulated steady profile is interpolated onto 16 cells (measured 3e-11 in
// a grainflow flow run of this scene with Time step 0.05).
TEST(MuICouette, CylindricalSteadyProfileCarriesOneTorque) {
  auto o = mu_i_flow("steady", "auto");
  o["Geometry/Type"] = "cylindrical";
  o["Geometry/Inner radius"] = "1";
  o["Geometry/Outer radius"] = "2";
  o["Boundary/End time"] = "1";
  auto scene = make_scene(o);
  const CouetteResult r = run_couette(scene.settings, *scene.model);
  ASSERT_FALSE(r.wall.empty());
  for (const auto& w : {r.wall.front(), r.wall.back()}) {
    EXPECT_NEAR(w.s_lower / w.s_upper, 4.0, 1e-6 * 4) << "t = " << w.t;
    EXPECT_GT(std::abs(w.s_lower), 0.0);
  }
}

}  // namespace
}  // namespace grainflow::fem::testing
