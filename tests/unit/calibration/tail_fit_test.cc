// The exponential-tail fitter on synthetic age histograms with a non-exponential head.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "calibration/tail_fit.h"
#include "common/parameters.h"

namespace grainflow::calibration {
namespace {

// Expected counts per bin: a gamma(2, 0.02) head (rises then falls: not exponential at all),
// a fast exponential (binary contacts, 0.011 as in seed 003) and the tail exp(-a/tau).
struct Histogram {
  std::vector<double> lo, hi, n;
};

Histogram make(double tau, double total, double scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  Histogram h;
  const double w = 0.05;
  for (int b = 0; b < 200; ++b) {
    const double lo = b * w, hi = (b + 1) * w;
    auto gamma2_cdf = [](double x, double s) { return 1 - std::exp(-x / s) * (1 + x / s); };
    auto exp_cdf = [](double x, double s) { return 1 - std::exp(-x / s); };
    const double mu = total * (0.4 * (gamma2_cdf(hi, 0.02) - gamma2_cdf(lo, 0.02)) +
                               0.3 * (exp_cdf(hi, 0.011) - exp_cdf(lo, 0.011)) + 0.3 * (exp_cdf(hi, tau) - exp_cdf(lo, tau)));
    h.lo.push_back(lo);
    h.hi.push_back(hi);
    // scale > 1: each contact counted `scale` times (snapshots): over-dispersed counts.
    h.n.push_back(scale * double(std::poisson_distribution<long>(mu / scale)(rng)));
  }
  return h;
}

TEST(TailFit, RecoversTauBehindANonExponentialHeadWithCalibratedErrors) {
  const double tau = 1.5;
  int inside_ci = 0, within_3sigma = 0;
  const int R = 40;
  double mean_rel_sigma = 0;
  for (int r = 0; r < R; ++r) {
    const Histogram h = make(tau, 2e4, 1.0, 100 + r);
    const TailFit f = fit_exponential_tail(h.lo, h.hi, h.n, {}, "synthetic");
    inside_ci += f.ci_lo <= tau && tau <= f.ci_hi;
    within_3sigma += std::abs(f.tau - tau) < 3 * f.sigma;
    mean_rel_sigma += f.sigma / tau / R;
    // The head (gamma(2, 0.02) and exp(0.011)) is gone by age ~0.3: 1e-4 of it is left.
    EXPECT_GE(f.tail_start, 0.1) << r;
    EXPECT_LE(f.tail_start, 1.5) << r;
  }
  std::printf("tail fit: %d/%d inside the 95%% interval, %d/%d within 3 sigma, mean sigma/tau = %.4f\n", inside_ci, R,
              within_3sigma, R, mean_rel_sigma);
  // 95 % intervals: at least 33 of 40 (binomial 95 %: P(X <= 32) ~ 2 %).
  EXPECT_GE(inside_ci, 33);
  EXPECT_GE(within_3sigma, 39);
  // 6000 tail contacts: sigma/tau ~ 1/sqrt(N_tail) ~ 0.013 (a bit more for the cut-off).
  EXPECT_GT(mean_rel_sigma, 0.01);
  EXPECT_LT(mean_rel_sigma, 0.03);
}

TEST(TailFit, OverDispersedCountsWidenTheInterval) {
  // Every contact counted 5 times: the deviance shows it and sigma grows by ~sqrt(5).
  const double tau = 1.5;
  int within = 0;
  double disp = 0;
  for (int r = 0; r < 20; ++r) {
    const Histogram h = make(tau, 2e4, 5.0, 300 + r);
    const TailFit f = fit_exponential_tail(h.lo, h.hi, h.n, {}, "synthetic");
    within += std::abs(f.tau - tau) < 3 * f.sigma;
    disp += f.dispersion / 20;
  }
  std::printf("over-dispersed: %d/20 within 3 sigma, mean dispersion %.3f\n", within, disp);
  EXPECT_GE(within, 19);
  EXPECT_NEAR(disp, 5.0, 1.5);
}

TEST(TailFit, GivenTailStartAndTooFewCounts) {
  const Histogram h = make(1.5, 2e4, 1.0, 7);
  TailFitSettings s;
  s.tail_start = 1.0;
  const TailFit f = fit_exponential_tail(h.lo, h.hi, h.n, s, "synthetic");
  EXPECT_NEAR(f.tail_start, 1.0, 1e-12);
  EXPECT_LT(std::abs(f.tau - 1.5), 3 * f.sigma);
  const Histogram few = make(1.5, 50, 1.0, 7);
  try {
    fit_exponential_tail(few.lo, few.hi, few.n, {}, "run7/ages.csv");
    FAIL() << "no error for a histogram with 50 counts";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run7/ages.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace grainflow::calibration
