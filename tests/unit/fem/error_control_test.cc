// Error-controlled time steps (Discretization/Tolerance, fem/common/step_control.h): the
// estimate wall.csv reports against the true error, and the achieved error against the
// tolerance, on problems with an independent reference (the Newtonian start-up series; the
// material-point driver, which a planar gap of negligible density must reproduce).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "constitutive/point_driver/point_driver.h"
#include "fem/common/step_control.h"
#include "fem/common/mesh_steps.h"
#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// The error constants: for equal steps Milne's factor of BDF2 is (2/9) / (2/9 + 1) = 2/11.
TEST(StepControl, MilneFactorOfEqualStepsIsTwoElevenths) {
  EXPECT_NEAR(bdf2_milne_factor(0.1, 0.1, 0.1), 2.0 / 11, 1e-14);
  // Exact on a cubic: y = t^3 with steps 0.3, 0.2, 0.5 (BDF2 solved for y' = 3 t^2 exactly).
  const double t2 = 0, t1 = 0.3, t0 = 0.5, t = 1.0;
  const double h = t - t0, h1 = t0 - t1;
  const double w = h / h1, a0 = (1 + 2 * w) / ((1 + w) * h), a1 = -(1 + w) / h, a2 = w * w / ((1 + w) * h);
  auto y = [](double s) { return s * s * s; };
  const double y_bdf = (3 * t * t - a1 * y(t0) - a2 * y(t1)) / a0;  // the corrector with exact history
  StepHistory history;
  history.push(t2, {y(t2)});
  history.push(t1, {y(t1)});
  history.push(t0, {y(t0)});
  std::vector<double> err;
  history.local_error(t, {y_bdf}, err);
  EXPECT_NEAR(err[0], y_bdf - y(t), 1e-12 * std::abs(y(t)));
}

void report(const char* what, double tol, const Achieved& a) {
  std::printf("%s, Tolerance %.0e: error %.2e (%.2f x tol), estimate %.2e (%.2f x error), %ld steps, %ld rejected, "
              "%.2f s\n",
              what, tol, a.error, a.error / tol, a.estimate, a.estimate / a.error, a.steps, a.rejected, a.seconds);
}

// The Newtonian start-up scene (eta = rho = H = U = 1) on Q3, to t = 1, samples every 0.05.
Overrides newtonian_startup(double tol, int cells) {
  Overrides o = jeffreys_material(1.0, 0.0, 1.0);
  o["Boundary/End time"] = "1";
  o["Output/Interval"] = "0.05";
  o["Discretization/Degree"] = "3";
  o["Discretization/Cells"] = std::to_string(cells);
  o["Discretization/Time step"] = "0.05";
  o["Discretization/Tolerance"] = num(tol);
  return o;
}

// Newtonian start-up (eta = rho = H = U = 1, steady wall stress 1 = the tolerance's unit)
// against the series, wall stresses at t = 0.1 ... 1 every 0.05. Q3, 16 cells: the space
// error is below 1e-7 (PlanarCouette.NewtonianStartupSeries: 32 Q2 cells within 1e-6), so
// what is measured is the time error the estimate describes.
TEST(CouetteErrorControl, NewtonianStartupEstimateBoundsTheSeriesError) {
  const JeffreysStartupSeries exact{1.0, 1.0, 1.0, 0.0, 1.0, 1.0};
  std::vector<double> errors;
  for (const double tol : {1e-2, 1e-3, 1e-4}) {
    const Overrides o = newtonian_startup(tol, 16);
    const Achieved a =
        achieved(o, 0.1, [&](bool upper, double t) { return exact.shear_stress(upper ? exact.H : 0.0, t); });
    report("Newtonian start-up", tol, a);
    EXPECT_LE(a.error, 3 * tol) << tol;
    EXPECT_GE(a.error, tol / 30) << tol;  // not needlessly accurate (the steps follow the tolerance)
    EXPECT_LE(a.estimate, 3 * a.error) << tol;
    EXPECT_GE(a.estimate, a.error / 3) << tol;
    errors.push_back(a.error);
  }
  // Proportional to the tolerance: a decade of tolerance is a decade of error (3 ... 30).
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    EXPECT_GT(errors[i] / errors[i + 1], 3.0);
    EXPECT_LT(errors[i] / errors[i + 1], 30.0);
  }
}

// Negligible density (rho = 1e-9): the planar gap is the material-point driver (exact
// integration of the affine co-rotational Jeffreys law, Wi = 1) on a reversal from the steady
// state; the steady wall stress 0.55 is the tolerance's unit.
TEST(CouetteErrorControl, NegligibleDensityEstimateBoundsThePointDriverError) {
  Overrides o = {{"Material/Coefficient law", "constant"}, {"Material/c1", "-0.5"}, {"Material/c2", "2"},
                 {"Material/c3", "0.1"}, {"Material/c4", "0.2"}, {"Material/tau_p", "1"}, {"Material/tau_f", "inf"},
                 {"Material/Density", "1e-9"}, {"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "steady"},
                 {"Boundary/Switch time", "1"}, {"Boundary/End time", "3"}, {"Output/Interval", "0.125"},
                 {"Discretization/Cells", "4"}, {"Discretization/Degree", "1"}, {"Discretization/Time step", "0.125"}};
  auto scene = make_scene(o);
  constitutive::ShearProtocol p;
  p.kind = "reversal";
  p.shear_rate = 1.0;
  p.switch_time = 1.0;
  p.end_time = 3.0;
  constitutive::IntegrationSettings is;
  is.method = "exact";
  const auto point = constitutive::run_point(*scene.model, *constitutive::make_shear_path(p),
                                             constitutive::InitialState::steady, 0.6, is, 0.125);
  auto exact = [&](bool, double t) {
    for (const auto& s : point.samples)
      if (std::abs(s.t - t) < 1e-9) return s.sigma(0, 1);
    ADD_FAILURE() << "no point sample at t = " << t;
    return double(NAN);
  };
  const double unit = std::abs(scene.model->steady_shear_stress(1.0, 0.6)(0, 1));
  for (const double tol : {1e-3, 1e-4}) {
    o["Discretization/Tolerance"] = num(tol);
    Achieved a = achieved(o, 0.125, exact);
    a.error /= unit;
    a.estimate /= unit;
    report("negligible density reversal", tol, a);
    EXPECT_LE(a.error, 3 * tol) << tol;
    EXPECT_GE(a.error, tol / 30) << tol;
    // Here the error is not proportional to the tolerance (0.19 -> 0.40 x tol) and the
    // companion at 9 x tol overestimates: measured 1.65 and 1.83 x the error (safe side).
    EXPECT_LE(a.estimate, 3 * a.error) << tol;
    EXPECT_GE(a.estimate, a.error / 3) << tol;
  }
}

// Cells = 0: the mesh follows the tolerance (fem::mesh_for_tolerance) and the estimate's
// companion takes the mesh of its own tolerance, so the estimate covers the space error too.
// Newtonian start-up as above but Q3 on the graded mesh the tolerance gives (6, 6, 10 cells):
// achieved error and estimate within 3 of the tolerance and of the error; the rule grows the
// mesh like Tolerance^(-1/4); Cells = 0 without a tolerance is refused naming the key.
TEST(CouetteErrorControl, CellsFromToleranceKeepTheErrorAndTheEstimateWithinThree) {
  const JeffreysStartupSeries exact{1.0, 1.0, 1.0, 0.0, 1.0, 1.0};
  for (const double tol : {1e-2, 1e-3, 1e-4}) {
    Overrides o = newtonian_startup(tol, 0);
    o["Discretization/Refinement"] = "graded";
    o["Discretization/Grading"] = "4";
    EXPECT_EQ(make_scene(o).settings.discretization.cells, mesh_for_tolerance(tol, CouetteGeometry::planar).cells);
    const Achieved a =
        achieved(o, 0.1, [&](bool upper, double t) { return exact.shear_stress(upper ? exact.H : 0.0, t); });
    report("Newtonian start-up, cells from the tolerance", tol, a);
    EXPECT_LE(a.error, 3 * tol) << tol;
    EXPECT_LE(a.estimate, 3 * a.error) << tol;
    EXPECT_GE(a.estimate, a.error / 3) << tol;
  }
  // Fourth order of Q3: 1e4 times the tolerance, 10 times the cells (to the rounding up).
  EXPECT_NEAR(double(cells_for_tolerance(1e-8, CouetteGeometry::cylindrical)) /
                  cells_for_tolerance(1e-4, CouetteGeometry::cylindrical),
              10.0, 0.5);
  Overrides o = jeffreys_material(1.0, 0.0, 1.0);
  o["Discretization/Cells"] = "0";
  try {
    make_scene(o);
    ADD_FAILURE() << "Cells = 0 without a tolerance was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("Discretization/Cells"), std::string::npos) << e.what();
  }
}

// mesh_for_tolerance: the bulk of cells_for_tolerance's Grading-4 mesh and a wall layer from a
// moving-wall cell of 8 x Tolerance of the gap, growing by 2: the cells fill the gap, the
// smallest is at the moving wall (planar: the top) and no cell is larger than the bulk mesh's
// largest; neighbours differ by at most 2 (the layer meets the bulk's shrunk wall cell).
TEST(CouetteErrorControl, MeshFromTheToleranceResolvesTheMovingWall) {
  for (const double tol : {1e-2, 1e-3, 1e-4, 1e-6, 1e-8})
    for (const auto type : {CouetteGeometry::planar, CouetteGeometry::cylindrical}) {
      DiscretizationSettings d;
      use_mesh_for_tolerance(d, tol, type);
      const auto steps = mesh_steps(1.0, 3.0, d, false);
      const auto bulk = graded_steps(1.0, 3.0, cells_for_tolerance(tol, type), 4.0, false);
      ASSERT_EQ(int(steps.size()), d.cells);
      double sum = 0;
      for (const double h : steps) sum += h;
      EXPECT_NEAR(sum, 2.0, 1e-12);
      EXPECT_EQ(*std::min_element(steps.begin(), steps.end()), steps.back());
      EXPECT_LE(steps.back(), 2.0 * wall_cell_for_tolerance(tol) * (1 + 1e-12)) << tol;
      EXPECT_LE(*std::max_element(steps.begin(), steps.end()), *std::max_element(bulk.begin(), bulk.end()) * (1 + 1e-12));
      for (std::size_t i = 1; i < steps.size(); ++i) {
        EXPECT_LE(steps[i] / steps[i - 1], 2.0 * (1 + 1e-12)) << tol << " " << i;
        EXPECT_GE(steps[i] / steps[i - 1], 0.5 * (1 - 1e-12)) << tol << " " << i;
      }
      if (tol <= 1e-4) {
        EXPECT_NEAR(steps.back(), 2.0 * wall_cell_for_tolerance(tol), 1e-12) << tol;
      }
    }
}

// The dense law's start-up from rest (benchmark scene 3 to t = 0.5, moving-wall stress every
// 0.125): its error is the layer the jump starts at the moving wall, which the Grading-4 mesh of
// the bulk rule alone left at 1.1e-3 for Tolerance 1e-4 (docs/flow.md, Known limits). With the
// wall layer and a first step within the wall cell's diffusion time the error against a run at
// 1e-5 is within 3 x of the tolerance (measured 0.79 x).
TEST(CouetteErrorControl, DenseStartupWallLayerMeetsTheTolerance) {
  auto scene_at = [](double tol) {
    return Overrides{{"Material/Coefficient law", "dense"}, {"Material/c1", "0"}, {"Material/c2", "2"},
                     {"Material/c3", "0"}, {"Material/c4", "2"}, {"Material/kappa", "1"},
                     {"Material/tau_f", "inf"}, {"Material/gamma_min", "1e-6"}, {"Boundary/End time", "0.5"},
                     {"Output/Interval", "0.125"}, {"Discretization/Degree", "3"}, {"Discretization/Cells", "0"},
                     {"Discretization/Time step", "0.125"}, {"Discretization/Tolerance", num(tol)}};
  };
  auto moving = [&](double tol) {
    auto scene = make_scene(scene_at(tol));
    std::vector<double> s;
    const auto r = run_couette(scene.settings, *scene.model);
    // The criterion gives the dense law the layer (fem::needs_wall_layer).
    EXPECT_TRUE(r.stats.wall_layer) << tol;
    for (const auto& w : r.wall)
      if (w.row && w.t > 0) s.push_back(w.s_upper);
    return s;
  };
  // The reference's own error is ~7e-6 of the peak (docs/flow.md), 1/20 of the run's.
  const auto ref = moving(1e-5);
  const double tol = 1e-4;
  const auto s = moving(tol);
  ASSERT_EQ(s.size(), ref.size());
  double err = 0, peak = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    err = std::max(err, std::abs(s[i] - ref[i]));
    peak = std::max(peak, std::abs(ref[i]));
  }
  std::printf("dense start-up, Tolerance %.0e: error %.2e of the peak (%.2f x tol)\n", tol, err / peak, err / peak / tol);
  EXPECT_LE(err / peak, 3 * tol);
}

// fem::needs_wall_layer: the dense law's memory, relaxation rate gamma_eq / kappa, is not affine
// in the rate and needs the wall layer, also inside structured_zr; the constant law's (Jeffreys,
// Newtonian: a constant relaxation time, the spin linear in the rate) is, and mu(I) has none:
// neither needs it.
TEST(CouetteErrorControl, WallLayerOnlyForLawsThatForgetInStrain) {
  auto needs = [](const Overrides& o) {
    const auto scene = make_scene(o);
    return needs_wall_layer(*scene.model, scene.settings.material.volume_fraction, 1.0);
  };
  EXPECT_FALSE(needs(jeffreys_material(0.2, 2.0, 1.0)));
  EXPECT_FALSE(needs(jeffreys_material(1.0, 0.0, 1.0)));
  const Overrides dense = {{"Material/Coefficient law", "dense"}, {"Material/c2", "2"}, {"Material/c4", "2"},
                           {"Material/kappa", "1"}, {"Material/tau_f", "inf"}};
  EXPECT_TRUE(needs(dense));
  Overrides structured = dense;
  structured["Material/Model"] = "structured_zr";
  EXPECT_TRUE(needs(structured));
  EXPECT_FALSE(needs({{"Material/Model", "mu_i"}, {"Material/Volume fraction", "0.6"}}));
}

// Where the criterion skips the layer it changes nothing beyond the tolerance: the Jeffreys
// planar reversal from its steady state (benchmark scene 1 to t = 2, moving-wall stress every
// 0.125) at Tolerance 1e-3 on the bulk mesh alone (the automatic choice: 6 cells) and with the
// layer forced (10 cells) are both within 3 x of the tolerance of a run at 1e-5 (measured 0.45
// and 0.55 x), and the bulk mesh is the smaller one.
TEST(CouetteErrorControl, JeffreysReversalWithoutTheWallLayerMeetsTheTolerance) {
  auto moving = [](double tol, WallLayer layer, CouetteStats& stats) {
    auto scene = make_scene({{"Material/Coefficient law", "constant"}, {"Material/c1", "-0.5"}, {"Material/c2", "2"},
                             {"Material/c3", "0.1"}, {"Material/c4", "0.2"}, {"Material/tau_p", "1"},
                             {"Material/tau_f", "inf"}, {"Boundary/Protocol", "reversal"},
                             {"Boundary/Initial state", "steady"}, {"Boundary/End time", "2"},
                             {"Output/Interval", "0.125"}, {"Discretization/Degree", "3"},
                             {"Discretization/Cells", "0"}, {"Discretization/Time step", "0.125"},
                             {"Discretization/Tolerance", num(tol)}});
    scene.settings.discretization.wall_layer = layer;
    const auto r = run_couette(scene.settings, *scene.model);
    stats = r.stats;
    std::vector<double> s;
    for (const auto& w : r.wall)
      if (w.row && w.t > 0) s.push_back(w.s_upper);
    return s;
  };
  CouetteStats ref_stats, skip, kept;
  const auto ref = moving(1e-5, WallLayer::automatic, ref_stats);
  EXPECT_FALSE(ref_stats.wall_layer);
  const double tol = 1e-3;
  const auto without = moving(tol, WallLayer::automatic, skip);
  const auto with = moving(tol, WallLayer::always, kept);
  EXPECT_FALSE(skip.wall_layer);
  EXPECT_TRUE(kept.wall_layer);
  EXPECT_LT(skip.cells, kept.cells);
  ASSERT_EQ(without.size(), ref.size());
  ASSERT_EQ(with.size(), ref.size());
  double e_without = 0, e_with = 0, peak = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    e_without = std::max(e_without, std::abs(without[i] - ref[i]));
    e_with = std::max(e_with, std::abs(with[i] - ref[i]));
    peak = std::max(peak, std::abs(ref[i]));
  }
  std::printf("Jeffreys reversal, Tolerance %.0e: error %.2f x tol without the wall layer (%d cells), %.2f x with it "
              "(%d cells)\n",
              tol, e_without / peak / tol, skip.cells, e_with / peak / tol, kept.cells);
  EXPECT_LE(e_without / peak, 3 * tol);
  EXPECT_LE(e_with / peak, 3 * tol);
}

// The dense-law planar reversal from the steady state (the benchmark's scene 5 material: yield
// stress 0.5 in units of the steady stress), reversed at t = 1, Cells = 0.
Overrides dense_planar_reversal(double tol, double end) {
  return {{"Material/Coefficient law", "dense"}, {"Material/c1", "0"}, {"Material/c2", "2"},
          {"Material/c3", "0"}, {"Material/c4", "2"}, {"Material/kappa", "1"},
          {"Material/tau_f", "inf"}, {"Material/gamma_min", "1e-6"},
          {"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "steady"},
          {"Boundary/Switch time", "1"}, {"Boundary/End time", num(end)},
          {"Output/Interval", "0.125"}, {"Discretization/Degree", "3"},
          {"Discretization/Cells", "0"}, {"Discretization/Time step", "0.125"},
          {"Discretization/Tolerance", num(tol)}};
}

// At a loose tolerance the mesh from the tolerance has no wall layer (the bulk's wall cell is
// within the rule), nor has that of 9 x Tolerance, so a looser companion shares the error the
// missing layer leaves and does not see it: on the dense-law planar reversal at 1e-2 the
// estimate was 0.10 x the error. The companion is then the finer run at Tolerance / 4 (with the
// layer): the estimate must be within 3 x of the error against a run at 1e-5.
TEST(CouetteErrorControl, EstimateSeesTheMissingWallLayerAtLooseTolerances) {
  auto rows = [&](double tol) {
    auto scene = make_scene(dense_planar_reversal(tol, 2.0));
    return run_couette(scene.settings, *scene.model).wall;
  };
  const auto ref = rows(1e-5), loose = rows(1e-2);
  double err = 0, est = 0, peak = 0;
  std::size_t k = 0;
  for (const auto& w : loose) {
    if (!w.row || w.t <= 0) continue;
    while (k < ref.size() && !(ref[k].row && std::abs(ref[k].t - w.t) < 1e-9)) ++k;
    ASSERT_LT(k, ref.size()) << w.t;
    err = std::max(err, std::abs(w.s_upper - ref[k].s_upper));
    est = std::max(est, w.error_estimate);
  }
  for (const auto& w : ref)
    if (w.row) peak = std::max(peak, std::abs(w.s_upper));
  std::printf("dense reversal, Tolerance 1e-2: error %.2e of the peak, estimate / error %.2f\n", err / peak, est / err);
  EXPECT_LE(est, 3 * err);
  EXPECT_GE(est, err / 3);
}

// The steps after a jump at a small tolerance: on the dense-law planar reversal from the steady
// state the fixed wall does not feel the reversal for a while, its stress constant but for the
// solve's noise (Newton stops at 1e-3 Tolerance), which the per-unit-step criterion, allowed
// error ~ Tolerance h / (t - t_jump), took for a step error: at Tolerance 1e-7 the steps stayed
// at the first step's 3e-11 (minutes for 1e-6 of time). The error test now ignores errors
// below 10 x the solve's accuracy. Measured: 8205 steps (1404 rejected) to t - t_jump = 1e-6,
// ~3500 per decade, which is the moving wall's own error control (the layer's stress ~
// (t - t_jump)^(-1/2) allows h / (t - t_jump) ~ sqrt(3 Tolerance)); without the floor 33170.
TEST(CouetteErrorControl, StepsAfterAJumpGrowPastTheSolvesNoise) {
  auto scene = make_scene(dense_planar_reversal(1e-7, 1.000001));
  const auto r = run_couette(scene.settings, *scene.model);
  std::printf("dense reversal, Tolerance 1e-7, to 1e-6 after the jump: %ld steps, %ld rejected, %.2f s\n",
              long(r.stats.steps), long(r.stats.rejected_steps), r.stats.run_seconds);
  EXPECT_LT(r.stats.steps, 10000);
  ASSERT_FALSE(r.wall.empty());
  EXPECT_NEAR(r.wall.back().t, 1.000001, 1e-12);
}

}  // namespace
}  // namespace grainflow::fem::testing
