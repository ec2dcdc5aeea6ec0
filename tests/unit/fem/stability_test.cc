// Stress tests: discontinuous reversal, near-yield wall speeds, tau_f -> 0 (stiff), high
// density (elastic waves); and the momentum / energy balances.
#include <gtest/gtest.h>

#include <cmath>

#include "constitutive/integrators/integrator.h"
#include "constitutive/point_driver/point_driver.h"
#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

double sample(const CouetteResult& r, double t, bool upper = true) {
  for (const auto& w : r.wall)
    if (std::abs(w.t - t) < 1e-9) return upper ? w.s_upper : w.s_lower;
  ADD_FAILURE() << "no sample at t = " << t;
  return NAN;
}

// Co-rotational Jeffreys at Wi = 1 (U = 1, tau = 1), rho = 1, from the steady state, wall
// speed U -> -U at t = 1. The jump launches a viscous/elastic layer whose wall peak is not
// resolvable (it grows like 1/sqrt(t - 1)); at fixed sampling times the wall stress must
// converge under refinement (h and dt halved together: the changes shrink 10x, measured
// 8.2e-3 then 8.2e-4) rather than oscillate, and end near the reversed steady state.
TEST(CouetteStability, DiscontinuousReversalConvergesUnderRefinement) {
  Overrides o = {{"Material/Coefficient law", "constant"}, {"Material/c1", "-0.5"}, {"Material/c2", "2"},
                 {"Material/c3", "0.1"}, {"Material/c4", "0.2"}, {"Material/tau_p", "1"},
                 {"Material/tau_f", "inf"}, {"Boundary/Protocol", "reversal"}, {"Boundary/Initial state", "steady"},
                 {"Boundary/Switch time", "1"}, {"Boundary/End time", "6"}, {"Output/Interval", "0.125"}};
  std::vector<CouetteResult> runs;
  for (const auto& [cells, dt] : {std::pair{8, "0.02"}, std::pair{16, "0.01"}, std::pair{32, "0.005"}}) {
    o["Discretization/Cells"] = std::to_string(cells);
    o["Discretization/Time step"] = dt;
    auto scene = make_scene(o);
    runs.push_back(run_couette(scene.settings, *scene.model));
  }
  double d01 = 0, d12 = 0;
  for (double t = 1.125; t <= 6.0001; t += 0.125)
    for (bool upper : {false, true}) {
      const double a = sample(runs[0], t, upper), b = sample(runs[1], t, upper), c = sample(runs[2], t, upper);
      ASSERT_TRUE(std::isfinite(a) && std::isfinite(b) && std::isfinite(c));
      d01 = std::max(d01, std::abs(a - b));
      d12 = std::max(d12, std::abs(b - c));
    }
  auto scene = make_scene(o);
  const auto Ls = constitutive::simple_shear(-1.0);
  const double steady = scene.model->stress(scene.model->steady_state(Ls, 0.6), Ls)(0, 1);
  std::printf("reversal: max wall-stress change 8->16 cells %.2e, 16->32 %.2e (ratio %.1f); end %.6f, steady %.6f\n",
              d01, d12, d01 / d12, runs[2].wall.back().s_upper, steady);
  EXPECT_GT(d01 / d12, 4.0);
  EXPECT_LT(d12, 2e-3 * std::abs(steady));
  EXPECT_NEAR(runs[2].wall.back().s_upper, steady, 2e-2 * std::abs(steady));  // 5 tau after the switch
}

// Dense law (yield stress, tau_p = kappa / gamma_eq) at wall speeds 10 and 2 times the floor
// gamma_min = 1e-6 (U/H = 1e-5, 2e-6): start-up over a strain of 2 kappa with steps of
// end/100 (1000 and 5000 time units), negligible density (the point-driver limit; with
// rho = 1 the viscous diffusion time 20 is resolved by none of these steps). The flow must stay
// homogeneous and match the point driver (same model, exact integration) to 1e-5 of the
// stress: no Newton failure or drift near the floor.
TEST(CouetteStability, NearYieldWallSpeedsMatchPointDriver) {
  for (const double U : {1e-5, 2e-6}) {
    const double end = 1.0 / U, dt = end / 100;
    Overrides o = {{"Material/Coefficient law", "dense"}, {"Material/c1", "-1"}, {"Material/c2", "1"},
                   {"Material/c3", "0.05"}, {"Material/c4", "0.1"}, {"Material/kappa", "0.5"},
                   {"Material/tau_f", "inf"}, {"Material/gamma_min", "1e-6"}, {"Material/Density", "1e-9"},
                   {"Boundary/Wall speed", std::to_string(U)},
                   {"Boundary/End time", std::to_string(end)}, {"Output/Interval", std::to_string(end / 10)},
                   {"Discretization/Cells", "8"}, {"Discretization/Time step", std::to_string(dt)}};
    auto scene = make_scene(o);
    const auto flow = run_couette(scene.settings, *scene.model);
    constitutive::ShearProtocol p;
    p.kind = "startup";
    p.shear_rate = U;
    p.end_time = end;
    const auto point = constitutive::run_point(*scene.model, *constitutive::make_shear_path(p),
                                               constitutive::InitialState::rest, 0.6, {}, end / 10);
    double diff = 0, scale = 0;
    for (const auto& s : point.samples) {
      if (s.t == 0) continue;
      scale = std::max(scale, std::abs(s.sigma(0, 1)));
      diff = std::max(diff, std::abs(sample(flow, s.t) - s.sigma(0, 1)));
    }
    std::printf("near yield U/H = %.0e: relative difference to the point driver %.2e (stress %.4f, %ld steps)\n", U,
                diff / scale, scale, flow.stats.steps);
    EXPECT_LT(diff / scale, 1e-5);
  }
}

// tau_f = 1e-6 (stiff: dt/tau = 1000) with c2 = 2/tau_f: the Jeffreys fluid has total viscosity
// eta = eta_s + G tau = c2 tau / 2 = 1 and relaxes in 1e-6, so the start-up must follow the
// Newtonian series with eta = 1 (corrections O(tau / t) = 1e-5) as accurately as the
// Newtonian run does at this step (1.1e-4 at dt = 1e-3, test NewtonianStartupSeries).
TEST(CouetteStability, StiffForceRelaxationGivesViscousLimit) {
  const double tau = 1e-6;
  Overrides o = {{"Material/Coefficient law", "constant"}, {"Material/c1", "0"}, {"Material/c2", std::to_string(2 / tau)},
                 {"Material/c3", "0"}, {"Material/c4", "0.5"}, {"Material/tau_p", "inf"},
                 {"Material/tau_f", std::to_string(tau)}, {"Boundary/End time", "1"}, {"Output/Interval", "0.05"},
                 {"Discretization/Cells", "32"}, {"Discretization/Time step", "0.001"}};
  auto scene = make_scene(o);
  const auto r = run_couette(scene.settings, *scene.model);
  const JeffreysStartupSeries exact{1.0, 1.0, 1.0, 0.0, 1.0, 1.0};
  double err = 0;
  for (double t : {0.1, 0.2, 0.5, 1.0})
    for (bool upper : {false, true}) err = std::max(err, std::abs(sample(r, t, upper) - exact.shear_stress(upper, t)));
  std::printf("tau_f = 1e-6: max wall-stress error against the Newtonian series %.2e (%ld steps, %ld cuts)\n", err,
              r.stats.steps, r.stats.step_cuts);
  EXPECT_LT(err, 2e-4);
  EXPECT_EQ(r.stats.step_cuts, 0);
}

// High density: Maxwell-like (G = 1, tau = 100, eta_s = 1e-3), rho = 100: wave speed
// c = sqrt(G/rho) = 0.1, impedance Z = sqrt(rho G) = 10, transit time H/c = 10. Until the
// reflection returns (t = 20) the moving-wall stress is that of the half-space (telegraph
// equation): Z U exp(-t/2tau) I0(t/2tau). Refining (32 -> 64 -> 128 cells, dt = h/(2c))
// must not make it ring: its maximum over 1 < t < 19 (the overshoot after the start-up,
// measured 1.024, 1.006, 0.996 Z U) does not grow with refinement and stays below 1.03 Z U,
// and the error at t = 5, 10, 15 falls with refinement (measured 6.9e-3, 4.4e-3, 9.3e-4).
TEST(CouetteStability, HighDensityElasticWavesMatchImpedanceWithoutRinging) {
  const double U = 1e-3, Z = 10, tau = 100;
  double last_err = 1e-2, last_peak = 1.03;
  for (const auto& [cells, dt] : {std::pair{32, "0.15625"}, std::pair{64, "0.078125"}, std::pair{128, "0.0390625"}}) {
    Overrides o = jeffreys_material(1e-3, 1.0, tau);
    o["Material/Density"] = "100";
    o["Boundary/Wall speed"] = std::to_string(U);
    o["Boundary/End time"] = "19";
    o["Output/Interval"] = "0.5";
    o["Discretization/Cells"] = std::to_string(cells);
    o["Discretization/Time step"] = dt;
    auto scene = make_scene(o);
    const auto r = run_couette(scene.settings, *scene.model);
    double peak = 0, t_peak = 0;
    for (const auto& w : r.wall)
      if (w.t > 1 && w.s_upper / (Z * U) > peak) peak = w.s_upper / (Z * U), t_peak = w.t;
    double err = 0;
    for (double t : {5.0, 10.0, 15.0}) {
      const double x = t / (2 * tau), exact = Z * U * std::exp(-x) * std::cyl_bessel_i(0.0, x);
      err = std::max(err, std::abs(sample(r, t) / exact - 1));
    }
    std::printf("elastic waves, %3d cells: peak/(Z U) %.4f at t = %.2f, max relative error at t = 5, 10, 15: %.2e\n",
                cells, peak, t_peak, err);
    EXPECT_LT(peak, 1.03);
    EXPECT_LT(peak, last_peak + 1e-3);
    EXPECT_LT(err, last_err);
    last_err = err;
    last_peak = peak;
  }
}

// Balances after the start-up layer (t in [0.5, 3]), Jeffreys at Wi = 1, rho = 1, reversal
// at t = 1.5 excluded by splitting the interval: momentum change = wall impulse, and
// kinetic energy change = wall work - stress work, both to the trapezoid error of the
// bookkeeping, O(dt^2): measured 3e-7 of the wall impulses and 1e-6 of the wall work.
TEST(CouetteBalance, MomentumAndEnergyBalancesPlanarAndCylindrical) {
  for (const std::string type : {"planar", "cylindrical"}) {
    Overrides o = {{"Geometry/Type", type}, {"Material/Coefficient law", "constant"}, {"Material/c1", "-0.5"},
                   {"Material/c2", "2"}, {"Material/c3", "0.1"}, {"Material/c4", "0.2"}, {"Material/tau_p", "1"},
                   {"Material/tau_f", "inf"}, {"Boundary/End time", "3"}, {"Output/Interval", "0.5"},
                   {"Discretization/Cells", "32"}, {"Discretization/Time step", "0.002"}};
    auto scene = make_scene(o);
    const auto r = run_couette(scene.settings, *scene.model);
    const WallSample *a = nullptr, *b = &r.wall.back();
    for (const auto& w : r.wall)
      if (!a && std::abs(w.t - 0.5) < 1e-9) a = &w;
    ASSERT_TRUE(a);
    const double dP = b->momentum - a->momentum, J = b->wall_impulse - a->wall_impulse;
    const double dK = b->kinetic_energy - a->kinetic_energy, W = b->wall_work - a->wall_work,
                 S = b->stress_work - a->stress_work;
    std::printf("%s balances on [0.5, 3]: momentum %.3e vs impulse %.3e (diff %.1e); kinetic %.3e vs work - "
                "stress work %.3e (diff %.1e of the wall work %.3e)\n",
                type.c_str(), dP, J, dP - J, dK, W - S, (dK - (W - S)) / W, W);
    const double impulses = (b->t - a->t) * (std::abs(b->s_lower) + std::abs(b->s_upper)) *
                            (type == "planar" ? 1.0 : 9.0);  // r^2 s: up to R_o^2 = 4 ... scale
    EXPECT_NEAR(dP, J, 2e-6 * impulses);
    EXPECT_NEAR(dK, W - S, 1e-5 * std::abs(W));
  }
}

}  // namespace
}  // namespace grainflow::fem::testing
