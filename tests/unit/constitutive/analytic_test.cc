// The model against closed forms: Jeffreys start-up, steady inversion, the jump rule.
#include <gtest/gtest.h>

#include "constitutive/steady_shear.h"
#include "helpers.h"

namespace grainflow::testing {
namespace {

struct Case {
  double c1, c2, c3, c4, tau_p, tau_f, g;
};
// Weissenberg numbers tau*g from 0.05 to 20, with and without normal-stress production.
const Case kCases[] = {{0.0, 2.0, 0.0, 0.0, 1.0, INFINITY, 1.0},
                       {0.3, 2.0, -0.5, 0.4, 2.0, 3.0, 1.5},
                       {1.0, 0.5, 2.0, 0.1, 10.0, 10.0, 4.0},
                       {0.2, 1.0, 0.3, 0.05, 0.1, INFINITY, 0.5}};

TEST(JeffreysStartup, ExactIntegratorMatchesClosedFormToRounding) {
  for (const Case& c : kCases) {
    auto model = jeffreys(c.c1, c.c2, c.c3, c.c4, c.tau_p, c.tau_f);
    const double r = 1 / c.tau_p + 1 / c.tau_f;
    ShearProtocol p{"startup", c.g, 1.0, 10.0 / r};
    const auto run = run_point(*model, *make_shear_path(p), InitialState::rest, 0.6, method("exact"), 0.05 / r);
    const double scale = jeffreys_startup(c.c1, c.c2, c.c3, c.c4, r, c.g, 1e3 / r).norm();
    double err = 0;
    for (const auto& s : run.samples)
      if (s.t > 0 || s.L.norm() > 0)
        err = std::max(err, (s.sigma - jeffreys_startup(c.c1, c.c2, c.c3, c.c4, r, c.g, s.t)).norm());
    // Exact to rounding: the propagator is a matrix exponential, errors accumulate over ~200 steps.
    EXPECT_LT(err / scale, 1e-12) << "c2=" << c.c2 << " g=" << c.g;
  }
}

TEST(JeffreysStartup, ImplicitAndCvodeMatchClosedForm) {
  const Case c = kCases[1];
  auto model = jeffreys(c.c1, c.c2, c.c3, c.c4, c.tau_p, c.tau_f);
  const double r = 1 / c.tau_p + 1 / c.tau_f;
  ShearProtocol p{"startup", c.g, 1.0, 8.0};
  for (const char* m : {"implicit", "cvode"}) {
    const auto run = run_point(*model, *make_shear_path(p), InitialState::rest, 0.6, method(m, 1e-3, 1e-10), 0.1);
    double err = 0, scale = 0;
    for (const auto& s : run.samples) {
      const Mat3 ref = jeffreys_startup(c.c1, c.c2, c.c3, c.c4, r, c.g, s.t);
      if (s.t > 0) err = std::max(err, (s.sigma - ref).norm());
      scale = std::max(scale, ref.norm());
    }
    // SDIRK2 with h = 1e-3 on rates ~ max(r, g) = 1.5: local error ~ (h g)^2 ~ 2e-6 relative;
    // CVODE at rtol 1e-10 stays well below that.
    EXPECT_LT(err / scale, 2e-6) << m;
  }
}

TEST(SteadyShear, InversionRoundTripRecoversCoefficients) {
  for (const Case& c : kCases) {
    Coefficients k{c.c1, c.c2, c.c3, c.c4, c.tau_p, c.tau_f};
    for (double g : {c.g, -c.g}) {
      const SteadyShearStress s = steady_shear_stress(k, g);
      const Coefficients back = invert_steady_shear(s, g, c.tau_p, c.tau_f);
      const double scale = std::abs(c.c1) + std::abs(c.c2) + std::abs(c.c3) + std::abs(c.c4);
      EXPECT_NEAR(back.c1, c.c1, 1e-13 * scale);
      EXPECT_NEAR(back.c2, c.c2, 1e-13 * scale);
      EXPECT_NEAR(back.c3, c.c3, 1e-12 * scale);
      EXPECT_NEAR(back.c4, c.c4, 1e-12 * scale);
    }
  }
}

TEST(SteadyShear, ModelSteadyStateEqualsClosedFormAndLongStartup) {
  for (const Case& c : kCases) {
    auto model = jeffreys(c.c1, c.c2, c.c3, c.c4, c.tau_p, c.tau_f);
    const Mat3 L = simple_shear(c.g);
    const Mat3 s_model = model->stress(model->steady_state(L, 0.6), L);
    const Mat3 s_formula = steady_shear_stress({c.c1, c.c2, c.c3, c.c4, c.tau_p, c.tau_f}, c.g).tensor();
    EXPECT_LT((s_model - s_formula).norm(), 1e-13 * s_formula.norm());
    const double r = 1 / c.tau_p + 1 / c.tau_f;
    const Mat3 s_late = jeffreys_startup(c.c1, c.c2, c.c3, c.c4, r, c.g, 60 / r);  // e^-60 ~ 1e-26
    EXPECT_LT((s_late - s_formula).norm(), 1e-12 * s_formula.norm());
  }
}

TEST(SteadyShear, InversionRejectsZeroRateAndNoRelaxation) {
  EXPECT_THROW(invert_steady_shear({1, 1, 1, 1}, 0.0, 1, 1), InputError);
  EXPECT_THROW(invert_steady_shear({1, 1, 1, 1}, 1.0, INFINITY, INFINITY), InputError);
  EXPECT_THROW(steady_shear_stress({0, 1, 0, 0, INFINITY, INFINITY}, 1.0), InputError);
}

TEST(PointDriver, ReversalJumpIndependentOfTimeStep) {
  // The jump at a switch is c4 (D+ - D-): sigma_xy changes by -c4 g exactly, for every method
  // and every time step, because the step sequence is cut at the switch.
  const double c4 = 0.4, g = 1.5;
  auto model = jeffreys(0.3, 2.0, -0.5, c4, 2.0, 3.0);
  ShearProtocol p{"reversal", g, 1.37, 3.0};
  for (const char* m : {"exact", "implicit", "cvode"})
    for (double dt : {0.3, 0.01}) {
      const auto run = run_point(*model, *make_shear_path(p), InitialState::steady, 0.6, method(m, dt), 0.25);
      const ProtocolSummary s = summarize(run.samples, p);
      EXPECT_NEAR(s.jump_sxy, -c4 * g, 1e-13) << m << " dt=" << dt;
    }
}

TEST(PointDriver, CessationJumpUsesC4BeforeTheSwitch) {
  // Dense law: c4 = A4 gamma^n4 changes with the rate; the jump takes c4 at the state before.
  auto model = create_model(material({{"Coefficient law", "dense"}, {"kappa", "0.5"}, {"gamma_min", "1e-6"},
                                      {"c2", "1"}, {"c4", "0.2"}, {"n4", "-0.5"}, {"tau_f", "inf"}}));
  const double g = 0.25;
  ShearProtocol p{"cessation", g, 2.0, 4.0};
  const auto run = run_point(*model, *make_shear_path(p), InitialState::steady, 0.6, method("exact"), 0.5);
  const ProtocolSummary s = summarize(run.samples, p);
  const double c4_before = 0.2 * std::pow(g, -0.5);
  EXPECT_NEAR(s.jump_sxy, -c4_before * g / 2, 1e-13);
}

TEST(PointDriver, ZeroCrossingAndResidualAgreeWithClosedForm) {
  // Maxwell fluid (c4 = 0) reversed from steady state: sigma_xy(t) follows the start-up formula
  // with g -> -g started from the steady state at +g; cessation decays as exp(-r t).
  const double c2 = 2.0, tau = 1.0, g = 1.0;
  auto model = jeffreys(0.0, c2, 0.0, 0.0, tau, INFINITY);
  ShearProtocol pc{"cessation", g, 1.0, 3.0};
  const auto rc = run_point(*model, *make_shear_path(pc), InitialState::steady, 0.6, method("exact"), 0.01);
  EXPECT_NEAR(summarize(rc.samples, pc).residual_fraction, std::exp(-2.0), 1e-12);
  ShearProtocol pr{"reversal", g, 1.0, 5.0};
  const auto rr = run_point(*model, *make_shear_path(pr), InitialState::steady, 0.6, method("exact"), 1e-4);
  // Zero crossing: with w = s + i v, w(t) = w_ss- + (w_ss+ - w_ss-) e^{(-1 - i) t} for r = g = 1;
  // found by bisection on the closed form.
  auto sxy = [&](double t) {
    const std::complex<double> lam(-1.0, -g), q(-c2 * g / 2, 0), wpos = c2 * g / 2 / std::complex<double>(1.0, -g);
    const std::complex<double> wneg = -q / lam;
    return (wneg + (wpos - wneg) * std::exp(lam * t)).real();
  };
  double lo = 0, hi = 3;
  for (int i = 0; i < 100; ++i) (sxy(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  // Sampled every 1e-4 with linear interpolation: error ~ (1e-4)^2 * |s''| / 8.
  EXPECT_NEAR(summarize(rr.samples, pr).strain_to_zero_crossing, g * lo, 1e-7);
}

}  // namespace
}  // namespace grainflow::testing
