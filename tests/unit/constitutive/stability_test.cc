// Stability under stiff and extreme loading: limits are asserted, not just "no crash".
#include <gtest/gtest.h>

#include "constitutive/steady_shear.h"
#include "helpers.h"

namespace grainflow::testing {
namespace {

TEST(Stability, WeissenbergSweepFromMilliToKilo) {
  // Wi = tau g from 1e-3 to 1e3: every method reaches the analytic steady state (after 40 tau
  // the start-up transient is e^-40) and never produces NaN.
  for (double wi = 1e-3; wi <= 1e3 * 1.0001; wi *= 10) {
    const double tau = 1.0, g = wi / tau;
    auto model = jeffreys(0.1, 1.0, 0.2, 0.05, tau, INFINITY);
    ShearProtocol p{"startup", g, 1.0, 40 * tau};
    const Mat3 ss = steady_shear_stress({0.1, 1.0, 0.2, 0.05, tau, INFINITY}, g).tensor();
    for (const char* m : {"exact", "implicit", "cvode"}) {
      // implicit: 40 tau in steps of min(tau, 1/g)/20 (bounded work: 800*max(1, Wi) steps)
      const double dt = std::min(tau, 1.0 / g) / 20;
      const auto run = run_point(*model, *make_shear_path(p), InitialState::rest, 0.6, method(m, dt, 1e-10), 40 * tau);
      const Mat3 s = run.samples.back().sigma;
      ASSERT_TRUE(s.allFinite()) << m << " Wi=" << wi;
      EXPECT_LT((s - ss).norm(), 1e-5 * ss.norm()) << m << " Wi=" << wi;
    }
  }
}

TEST(Stability, StiffForceRelaxationGivesViscousLimit) {
  // tau_f = 1e-9: sigma = tau (c1 I + c2 D + c3 D.D + c4 D_J D) + O(tau^2), reached within a
  // few tau after the start-up jump, with time steps up to 1e7 tau.
  const double tau_f = 1e-9, g = 2.0;
  const double c1 = 0.5, c2 = 3.0, c3 = 1.0, c4 = 0.7;
  auto model = jeffreys(c1, c2, c3, c4, INFINITY, tau_f);
  Mat3 limit = Mat3::Zero();
  // D = g/2 (ex ey + ey ex), D.D = g^2/4 diag(1,1,0), D_J D = -W.D + D.W = g^2/2 diag(-1, 1, 0).
  limit(0, 0) = tau_f * (c1 + c3 * g * g / 4 - c4 * g * g / 2);
  limit(1, 1) = tau_f * (c1 + c3 * g * g / 4 + c4 * g * g / 2);
  limit(2, 2) = tau_f * c1;
  limit(0, 1) = limit(1, 0) = tau_f * c2 * g / 2;
  ShearProtocol p{"startup", g, 1.0, 0.1};
  for (const char* m : {"exact", "implicit", "cvode"})
    for (double dt : {1e-2, 1e-4}) {
      // Ten or more steps: SDIRK2's damping |R(z)| ~ 1.4/(gamma z) per step at z = h/tau >= 1e5.
      const auto run = run_point(*model, *make_shear_path(p), InitialState::rest, 0.6, method(m, dt, 1e-8), 0.1);
      const Mat3 s = run.samples.back().sigma;
      ASSERT_TRUE(s.allFinite());
      // Second-order terms are (tau g)^2 ~ 4e-18 relative; rounding in sigma_p + c4 D
      // cancels |c4 D| ~ 0.7 to ~1e-16 absolute against |limit| ~ 3e-9: 1e-6 relative.
      EXPECT_LT((s - limit).norm(), 1e-6 * limit.norm()) << m << " dt=" << dt;
    }
}

TEST(Stability, TimeStepsOfHundredTauStayBoundedAndConverge) {
  // L-stability: steps of 100 tau give the steady state, not an oscillation.
  const double tau = 0.01, g = 1.0;
  auto model = jeffreys(0.1, 1.0, 0.2, 0.05, tau, INFINITY);
  ShearProtocol p{"reversal", g, 5.0, 10.0};
  const auto run = run_point(*model, *make_shear_path(p), InitialState::steady, 0.6, method("implicit", 100 * tau), 1.0);
  const Mat3 ss = steady_shear_stress({0.1, 1.0, 0.2, 0.05, tau, INFINITY}, -g).tensor();
  for (const auto& s : run.samples) ASSERT_TRUE(s.sigma.allFinite());
  // SDIRK2 amplification R(z) = (1 + (1 - 2 gamma) z)/(1 - gamma z)^2 = -0.044 at z = -100:
  // the reversal transient of sigma_p (from the steady state at +g to the one at -g) shrinks
  // by |R| per step (the spin adds a rotation of g h = 1 rad per step, |R| changes < 1 %), so
  // 5 steps after the reversal it is below |R|^5 |sigma_p(+g) - sigma_p(-g)|, up to sqrt 2
  // between the Voigt norm of the state and the Frobenius norm of the stress.
  const double gm = 1 - 1 / std::sqrt(2.0), z = -100;
  const double R = (1 + (1 - 2 * gm) * z) / ((1 - gm * z) * (1 - gm * z));
  const double transient = (model->steady_state(simple_shear(g), 0.6) - model->steady_state(simple_shear(-g), 0.6)).norm();
  EXPECT_LT((run.samples.back().sigma - ss).norm(), 1.05 * std::sqrt(2.0) * std::pow(std::abs(R), 5) * transient);
  // ... and never grows: the deviation from the new steady state decreases step by step.
  double prev = INFINITY;
  for (const auto& s : run.samples)
    if (s.t > 5.0) {
      const double d = (s.sigma - ss).norm();
      EXPECT_LT(d, prev);
      prev = d;
    }
}

TEST(Stability, ReversalEveryStep) {
  // A square wave of period 2 h through the file protocol: a jump at every step. The stress
  // stays bounded by the Maxwell envelope and the jumps are exactly -+c4 g.
  const double tau = 1.0, g = 1.0, c4 = 0.3, h = 0.05;
  auto model = jeffreys(0.0, 1.0, 0.0, c4, tau, INFINITY);
  std::vector<double> t;
  std::vector<Mat3> L;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const double sgn = k % 2 ? -1.0 : 1.0;
    t.push_back(k * h);
    L.push_back(simple_shear(sgn * g));
    t.push_back((k + 1) * h);
    L.push_back(simple_shear(sgn * g));
  }
  const auto path = make_tabulated_path(t, L);
  for (const char* m : {"exact", "implicit", "cvode"}) {
    const auto run = run_point(*model, *path, InitialState::rest, 0.6, method(m, h / 4, 1e-9), h);
    double max_s = 0;
    int jumps = 0;
    for (std::size_t i = 0; i + 1 < run.samples.size(); ++i) {
      ASSERT_TRUE(run.samples[i].sigma.allFinite()) << m;
      max_s = std::max(max_s, std::abs(run.samples[i].sigma(0, 1)));
      if (run.samples[i].t == run.samples[i + 1].t && run.samples[i].t > 0) {
        ++jumps;
        const double d = run.samples[i + 1].sigma(0, 1) - run.samples[i].sigma(0, 1);
        EXPECT_NEAR(std::abs(d), c4 * g, 1e-12) << m;  // D_xy changes by g
      }
    }
    EXPECT_EQ(jumps, n - 1) << m;
    // |sigma_p,xy| <= steady Maxwell value c2 g tau/2 bound (the square wave never lets it
    // build beyond the steady magnitude); plus the viscous part c4 g/2.
    EXPECT_LT(max_s, 1.0 * g * tau / 2 + c4 * g / 2 + 1e-12) << m;
  }
}

TEST(Stability, DenseLawViscoplasticLimitAtRest) {
  // Dense law: tau_p = kappa / max(gamma, gamma_min). After cessation, tau_p = kappa/gamma_min
  // = 1e5: the stress keeps its value (a yield stress) instead of relaxing.
  auto model = create_model(material({{"Coefficient law", "dense"}, {"kappa", "0.1"}, {"gamma_min", "1e-6"},
                                      {"c2", "1"}, {"n2", "0"}, {"c4", "0"}, {"tau_f", "inf"}}));
  ShearProtocol p{"cessation", 0.1, 10.0, 110.0};
  for (const char* m : {"exact", "implicit", "cvode"}) {
    const auto run = run_point(*model, *make_shear_path(p), InitialState::steady, 0.6, method(m, 0.5, 1e-10), 1.0);
    const ProtocolSummary s = summarize(run.samples, p);
    // exp(-100 / 1e5) = 0.999: residual within 1e-3 of 1.
    EXPECT_NEAR(s.residual_fraction, std::exp(-100.0 * 1e-6 / 0.1), 1e-6) << m;
    // Near-yield slow start-up: the steady stress is rate independent in the dense limit
    // (sigma_xy -> c2 kappa / 2 / (1 + kappa^2)).
  }
  for (double g : {1e-2, 1e-4, 1e-5}) {
    const Mat3 L = simple_shear(g);
    const double sxy = model->stress(model->steady_state(L, 0.6), L)(0, 1);
    EXPECT_NEAR(sxy, 0.5 * 0.1 / (1 + 0.01), 1e-12) << g;
  }
}

}  // namespace
}  // namespace grainflow::testing
