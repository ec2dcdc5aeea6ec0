// Steady window and block averages on series with known statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "calibration/steady_window.h"
#include "common/parameters.h"

namespace grainflow::calibration {
namespace {

// AR(1) noise x_i = a x_{i-1} + e_i on every component about a known mean, plus an optional
// start-up transient A exp(-t / T) on sigma_xy and sigma_yy.
StressSeries ar1_series(std::size_t n, double a, unsigned seed, double A = 0, double T = 1, double drift = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> e(0.0, 1.0);
  StressSeries s;
  Vec6 x = Vec6::Zero();
  const Vec6 mean = (Vec6() << -1, -2, -1.5, 0.5, 0, 0).finished() * 100;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 6; ++k) x[k] = a * x[k] + e(rng);
    const double t = 0.1 * i;
    Vec6 v = mean + x;
    v[3] += A * std::exp(-t / T) + drift * t;
    v[1] -= A * std::exp(-t / T);
    s.t.push_back(t);
    s.gamma_dot.push_back(0.1);
    s.Z.push_back(5.0);
    s.contact.push_back(v);
    s.kinetic.push_back(Vec6::Zero());
  }
  return s;
}

TEST(SteadyWindow, BlockErrorsAreCalibratedForCorrelatedNoise) {
  // a = 0.9: var of the mean = 1/(1-a)^2 / n, statistical inefficiency (1+a)/(1-a) = 19.
  const int R = 50;
  const std::size_t n = 20000;
  int within2 = 0;
  double mean_ineff = 0, mean_ratio = 0;
  SteadySettings st;
  st.start_strain = 0;
  st.drift_z = 8;  // about the standard errors, not the drift test (100 draws of it here)
  for (int r = 0; r < R; ++r) {
    const auto s = ar1_series(n, 0.9, 1000 + r);
    const auto avg = steady_average(s, StressPart::contact, s.size(), st, "ar1");
    const double se = avg.se()[3];
    within2 += std::abs(avg.mean[3] - 50.0) < 2 * se;
    mean_ineff += avg.inefficiency[3] / R;
    mean_ratio += se / (10.0 / std::sqrt(double(n))) / R;
  }
  std::printf("AR(1): %d/%d within 2 SE, mean inefficiency %.2f (19), mean SE / exact %.3f\n", within2, R, mean_ineff,
              mean_ratio);
  // 10 blocks: (mean - mu)/SE ~ t_9, P(|t| < 2) = 0.92; 40 of 50 is 3 binomial sigmas below.
  EXPECT_GE(within2, 40);
  // E[SE]/exact for 9 dof is c4(10) = 0.973; the average over 50 runs has ~4 % scatter.
  EXPECT_NEAR(mean_ratio, 0.97, 0.1);
  EXPECT_NEAR(mean_ineff, 19.0, 3.0);
}

TEST(SteadyWindow, MserCutsTheStartUpTransient) {
  // Transient of 20 noise sigmas decaying on T = 5 (50 samples): the bias falls below the
  // noise after t = T ln 20 = 15, below the standard error of the mean after ~T ln(20 sqrt(n)) = 35.
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto s = ar1_series(4000, 0.0, seed, 20.0, 5.0);
    const auto avg = steady_average(s, StressPart::contact, s.size(), {}, "transient");
    EXPECT_GE(avg.t_begin, 10.0) << seed;
    EXPECT_LE(avg.t_begin, 60.0) << seed;
    EXPECT_LT(std::abs(avg.mean[3] - 50.0), 3 * avg.se()[3]) << seed;
  }
}

TEST(SteadyWindow, DriftingRunIsRefusedWithItsName) {
  // A ramp of 2 noise sigmas over the run: the window halves differ by ~ many SE.
  const auto s = ar1_series(4000, 0.0, 3, 0.0, 1.0, 2.0 / 400.0);
  try {
    steady_average(s, StressPart::contact, s.size(), {}, "runs/drifting");
    FAIL() << "a drifting run was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("runs/drifting: never reached steady state"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace grainflow::calibration
