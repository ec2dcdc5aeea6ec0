// The FEM's stress update goes through the one integration step with the method the scene
// names (Integration/Method) and its consistent tangent for the Newton matrix.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

// The planar reversal of examples/flow/planar_reversal.prm (co-rotational Jeffreys, Wi = 1,
// rho = 1, steady start, U -> -U at t = 1), shortened to t = 2 on 16 cells.
Overrides planar_reversal(const std::string& method, double dt) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", dt);
  return {{"Material/Coefficient law", "constant"}, {"Material/c1", "-0.5"}, {"Material/c2", "2"},
          {"Material/c3", "0.1"}, {"Material/c4", "0.2"}, {"Material/tau_p", "1"}, {"Material/tau_f", "inf"},
          {"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "steady"}, {"Boundary/Switch time", "1"},
          {"Boundary/End time", "2"}, {"Output/Interval", "0.125"}, {"Discretization/Cells", "16"},
          {"Discretization/Time step", b}, {"Integration/Method", method}, {"Integration/Tolerance", "1e-10"}};
}

// Moving-wall stress at the multiples of 0.125 (the step sequence hits them for every dt).
std::vector<double> wall_stress(const CouetteResult& r) {
  std::vector<double> s;
  for (const auto& w : r.wall)
    if (w.t > 0 && std::abs(w.t / 0.125 - std::round(w.t / 0.125)) < 1e-9) s.push_back(w.s_upper);
  return s;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

CouetteResult run(const Overrides& o, bool difference_tangent = false) {
  auto scene = make_scene(o);
  scene.settings.discretization.difference_tangent = difference_tangent;
  return run_couette(scene.settings, *scene.model);
}

// cvode (to 1e-10) and exact (one 4th-order Magnus step per coupled step, error ~dt^4)
// integrate the stress of each coupled step to well below the coupled step's own error, so
// with the same velocity steps they agree closely (bound 1e-6 of the peak wall stress;
// measured 1.9e-8 on 16 cells). implicit (SDIRK2) differs from them by its truncation error
// of the stress update alone, which must shrink with the step: measured 3.2e-4 (dt 0.01) and
// 1.3e-4 (dt 0.005) of the peak, a ratio of 2.45 rather than 4 (the largest difference sits
// in the steps just after the reversal, where the stage order 1 of SDIRK2 shows); bounds
// ratio > 2 and 2e-4 at the example's dt = 0.005.
TEST(CouetteIntegration, CvodeMatchesImplicitToTheImplicitTruncationError) {
  std::vector<double> d;
  double d_exact = 0, scale = 0;
  for (const double dt : {0.01, 0.005}) {
    const auto cv = wall_stress(run(planar_reversal("cvode", dt)));
    const auto im = wall_stress(run(planar_reversal("implicit", dt)));
    for (const double s : cv) scale = std::max(scale, std::abs(s));
    d.push_back(max_difference(cv, im));
    if (dt == 0.005) d_exact = max_difference(cv, wall_stress(run(planar_reversal("exact", dt))));
  }
  std::printf("|cvode - implicit| / max|s|: dt 0.01 %.2e, dt 0.005 %.2e (ratio %.2f); |cvode - exact| %.2e\n",
              d[0] / scale, d[1] / scale, d[0] / d[1], d_exact / scale);
  EXPECT_LT(d_exact, 1e-6 * scale);
  EXPECT_GT(d[0] / d[1], 2.0);
  EXPECT_LT(d[1], 2e-4 * scale);
}

// The analytic tangent and the one-extra-update difference converge to the same coupled
// solution (Newton stops at 1e-10 of the residual scale: the wall stresses agree to ~1e-9).
TEST(CouetteIntegration, AnalyticTangentGivesTheDifferenceTangentSolution) {
  const auto o = planar_reversal("implicit", 0.01);
  const auto a = run(o), b = run(o, true);
  double scale = 0;
  for (const double s : wall_stress(b)) scale = std::max(scale, std::abs(s));
  EXPECT_LT(max_difference(wall_stress(a), wall_stress(b)), 1e-8 * scale);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_LE(a.stats.newton_iterations, b.stats.newton_iterations);
  // The difference path pays one more stress update per point and Newton iteration.
  EXPECT_LT(a.stats.stress_updates, b.stats.stress_updates);
}

// The run of scene o stops with an InputError whose message names every one of `words`.
void expect_input_error(const Overrides& o, const std::vector<std::string>& words) {
  auto scene = make_scene(o);
  try {
    run_couette(scene.settings, *scene.model);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

TEST(CouetteIntegration, ExactOnANonAffineLawIsAnInputError) {
  Overrides o = planar_reversal("exact", 0.01);
  o["Material/Model"] = "structured_zr";
  expect_input_error(o, {"exact"});
}

// A law whose stress falls with the shear rate at a fixed structure (c4 < 0: a negative
// instantaneous viscosity) makes the momentum equation ill-posed: refused before the first
// step with an error naming c4, where the run would otherwise grow round-off to 1e150 (a
// table calibrated with c4 = -306 did, at t = 16 of a steady planar flow). c4 = 0 is
// admissible (the Maxwell limit) and runs.
TEST(CouetteIntegration, NegativeInstantaneousViscosityIsAnInputError) {
  Overrides o = planar_reversal("implicit", 0.01);
  o["Material/c4"] = "-0.2";
  expect_input_error(o, {"instantaneous viscosity", "c4"});
  o["Material/c4"] = "0";
  o["Boundary/End time"] = "1.25";
  auto maxwell = make_scene(o);
  const auto r = run_couette(maxwell.settings, *maxwell.model);
  EXPECT_NEAR(r.wall.back().t, 1.25, 1e-12);
}

}  // namespace
}  // namespace grainflow::fem::testing
