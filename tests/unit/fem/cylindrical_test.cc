// Cylindrical Couette: the Newtonian steady profile (exact), the steady profile with a yield
// stress against the semi-analytic solution of the steady flow curve, and the band it forms.
#include <gtest/gtest.h>

#include <cmath>

#include "fem/common/steady_couette.h"
#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

// Newtonian (eta = 1), R_i = 1, R_o = 2, U = 1, rho = 1, from rest to t = 4 (the slowest mode
// decays like exp(-pi^2 t) in these units): u = A r + B / r, B = U R_i R_o^2 / (R_o^2 - R_i^2),
// A = -B / R_o^2; s_rtheta = -2 eta B / r^2; torque on the material 4 pi eta B.
struct NewtonianErrors {
  double u = 0, s = 0, torque = 0, torque_balance = 0;
};

NewtonianErrors newtonian_cylinder(int cells) {
  Overrides o = jeffreys_material(1.0, 0.0, 1.0);
  o["Geometry/Type"] = "cylindrical";
  o["Boundary/End time"] = "4";
  o["Output/Profiles at"] = "4";
  o["Discretization/Cells"] = std::to_string(cells);
  o["Discretization/Time step"] = "0.02";
  auto scene = make_scene(o);
  const auto r = run_couette(scene.settings, *scene.model);
  const double Ri = 1, Ro = 2, U = 1, B = U * Ri * Ro * Ro / (Ro * Ro - Ri * Ri), A = -B / (Ro * Ro);
  NewtonianErrors e;
  const auto& p = r.profiles.back();
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    e.u = std::max(e.u, std::abs(p.u[i] - (A * p.x[i] + B / p.x[i])));
    e.s = std::max(e.s, std::abs(p.sxy[i] + 2 * B / (p.x[i] * p.x[i])));
  }
  const auto& w = r.wall.back();
  e.torque = std::abs(w.torque_lower / (4 * M_PI * B) - 1);
  e.torque_balance = std::abs(w.torque_lower + w.torque_upper) / w.torque_lower;
  return e;
}

// Measured (Q2): velocity error at the quadrature points 1.2e-5 (16 cells) -> 1.5e-6 (32),
// order 2.9; s_rtheta there 1.2e-3 -> 3.1e-4, order 1.9 (a derivative); the torque from the
// wall reactions is superconvergent, 6e-9 relative; the two torques balance to 4e-9.
TEST(CylindricalCouette, NewtonianSteadyProfileIsExact) {
  const auto c = newtonian_cylinder(16), f = newtonian_cylinder(32);
  std::printf("Newtonian cylindrical: |u err| %.2e -> %.2e (order %.2f), |s err| %.2e -> %.2e (order %.2f), "
              "torque rel. err %.1e, torque balance %.1e\n",
              c.u, f.u, std::log2(c.u / f.u), c.s, f.s, std::log2(c.s / f.s), f.torque, f.torque_balance);
  EXPECT_LT(f.u, 3e-6);
  EXPECT_GT(std::log2(c.u / f.u), 2.7);
  EXPECT_GT(std::log2(c.s / f.s), 1.8);
  EXPECT_LT(c.torque, 1e-6);
  EXPECT_LT(f.torque_balance, 1e-6);
}

// Dense law with a yield stress: tau_f = inf, tau_p = kappa / gamma_eq, constant c2, c4 give
// the steady flow curve s = (c2 + kappa c4 g) / (2 (kappa + 1/kappa)) = 0.5 (1 + g) (Bingham:
// yield stress 0.5, plastic viscosity 0.5) above the floor gamma_min = 1e-6. R_i = 1,
// R_o = 3, U = 1: the band ends inside the gap, at sqrt(|C| / 0.5). The scene starts from the
// semi-analytic profile on an adaptively refined mesh and must stay on it. On a uniform mesh
// with as many cells the interpolation error of the cell holding the band edge is released
// as a slow elastic creep of the plug (gamma_dot ~ 2e-3 there at t = 2): error 1e-2 of U
// against 1.7e-5 adaptive (measured); the torque (reactions) agrees to 2e-6.
Overrides yield_scene() {
  return {{"Geometry/Type", "cylindrical"},   {"Geometry/Outer radius", "3"},
          {"Material/Coefficient law", "dense"}, {"Material/c1", "0"},
          {"Material/c2", "2"},              {"Material/c3", "0"},
          {"Material/c4", "2"},              {"Material/kappa", "1"},
          {"Material/tau_f", "inf"},         {"Material/gamma_min", "1e-6"},
          {"Boundary/Initial state", "steady"}, {"Boundary/End time", "2"},
          {"Output/Profiles at", "2"},       {"Discretization/Cells", "16"},
          {"Discretization/Refinement", "adaptive"}, {"Discretization/Adaptive cycles", "4"},
          {"Discretization/Time step", "0.05"}};
}

struct YieldRun {
  double u_error, torque, seconds;
  int cells;
};

YieldRun yield_run(const Overrides& extra, const SteadyCylindricalCouette& steady) {
  Overrides o = yield_scene();
  for (const auto& [k, v] : extra) o[k] = v;
  auto scene = make_scene(o);
  const auto r = run_couette(scene.settings, *scene.model);
  const auto& p = r.profiles.back();
  double err_u = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) err_u = std::max(err_u, std::abs(p.u[i] - steady.velocity(p.x[i])));
  return {err_u, r.wall.back().torque_lower, r.stats.run_seconds, r.stats.cells};
}

TEST(CylindricalCouette, YieldStressProfileMatchesSemiAnalyticSteadyFlowCurve) {
  auto scene = make_scene(yield_scene());
  const FlowCurve curve(*scene.model, 0.6);
  EXPECT_NEAR(curve.stress(1e-3), 0.5 * (1 + 1e-3), 1e-12);  // the flow curve above
  const SteadyCylindricalCouette steady(curve, 1.0, 3.0, 1.0);
  const auto adaptive = yield_run({}, steady);
  const auto uniform = yield_run({{"Discretization/Refinement", "uniform"},
                                  {"Discretization/Cells", std::to_string(adaptive.cells)}},
                                 steady);
  std::printf("yield-stress cylindrical: band edge r = %.5f; adaptive (%d cells): |u err| %.2e of U, torque %.8f "
              "(semi-analytic %.8f); uniform (same cells): |u err| %.2e\n",
              steady.band_edge(), adaptive.cells, adaptive.u_error, adaptive.torque, steady.torque(),
              uniform.u_error);
  EXPECT_GT(steady.band_edge(), 1.5);
  EXPECT_LT(steady.band_edge(), 2.9);
  EXPECT_LT(adaptive.u_error, 1e-4);
  EXPECT_NEAR(adaptive.torque, steady.torque(), 1e-5 * steady.torque());
  EXPECT_LT(adaptive.u_error, uniform.u_error);
}

}  // namespace
}  // namespace grainflow::fem::testing
