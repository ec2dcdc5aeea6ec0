// The mu(I) calibration (calibration/mu_i_fit.h, docs/calibration.md "mu(I) from a steady
// sweep"): it recovers known parameters from noisy synthetic points within its stated standard
// errors as often as a one-sigma interval should (coverage), says what too few rates or one
// volume fraction leave undetermined, and reads steady runs in the DEM run format.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "calibration/dem_run.h"
#include "calibration/mu_i_fit.h"
#include "calibration/synthetic.h"
#include "common/json_output.h"
#include "run_helpers.h"

namespace grainflow::calibration {
namespace {

using constitutive::MuIParameters;

MuIParameters truth() {
  MuIParameters p;
  p.mu_s = 0.30;
  p.mu_2 = 0.70;
  p.I_0 = 0.25;
  p.phi_max = 0.62;
  p.phi_slope = 0.35;
  p.grain_diameter = 1;
  p.grain_density = 2.5;
  return p;
}

MuIPoint point(double phi, double I, double sigma_I, double mu, double sigma_mu) {
  MuIPoint q;
  q.phi = phi;
  q.gamma_dot = 0.1;
  q.I = I;
  q.sigma_I = sigma_I;
  q.mu = mu;
  q.sigma_mu = sigma_mu;
  q.grain_diameter = 2;
  q.grain_density = 0.24;
  q.source = "synthetic";
  return q;
}

// Points on the true curves with Gaussian noise of the stated standard errors.
std::vector<MuIPoint> noisy_points(const MuIParameters& t, const std::vector<double>& phis, std::mt19937& rng,
                                   double se_mu = 0.01, double rel_se_I = 0.03) {
  std::normal_distribution<double> n01(0, 1);
  std::vector<MuIPoint> pts;
  for (double phi : phis) {
    const double I_true = (t.phi_max - phi) / t.phi_slope, I = I_true + rel_se_I * I_true * n01(rng);
    pts.push_back(point(phi, I, rel_se_I * I_true, t.friction(I) + se_mu * n01(rng), se_mu));
  }
  return pts;
}

// I from 0.006 to 1.4 (both sides of I_0): every parameter is determined.
const std::vector<double> kPhis = {0.618, 0.61, 0.6, 0.58, 0.55, 0.5, 0.44, 0.38, 0.13};

// 400 replicate fits: the fraction of |estimate - truth| < sigma must be that of a normal
// one-sigma interval, 0.683 (the max(1, chi2/dof) scaling of the covariance raises it a little:
// about 0.72 measured), and within two sigma 0.954. With 400 replicates the binomial standard
// deviation of a fraction is 0.023: the bounds [0.60, 0.82] and > 0.90 are 3.5 of them away.
TEST(MuIFit, StandardErrorsCoverTheTruth) {
  const MuIParameters t = truth();
  std::mt19937 rng(20260401);
  const int reps = 400;
  const double true_values[5] = {t.mu_s, t.mu_2, t.I_0, t.phi_max, t.phi_slope};
  int one[5] = {0}, two[5] = {0};
  for (int r = 0; r < reps; ++r) {
    const MuIFit f = fit_mu_i(noisy_points(t, kPhis, rng), MuIParameters());
    const Estimate* e[5] = {&f.friction.mu_s, &f.friction.mu_2, &f.friction.I_0, &f.dilatancy.phi_max,
                            &f.dilatancy.b};
    for (int k = 0; k < 5; ++k) {
      ASSERT_EQ(e[k]->kind, "estimate");
      const double z = std::abs(e[k]->value - true_values[k]) / e[k]->sigma;
      one[k] += z < 1;
      two[k] += z < 2;
    }
  }
  const char* names[5] = {"mu_s", "mu_2", "I0", "phi_max", "b"};
  for (int k = 0; k < 5; ++k) {
    std::printf("%-8s within 1 sigma %.3f, 2 sigma %.3f\n", names[k], one[k] / double(reps), two[k] / double(reps));
    EXPECT_GT(one[k], 0.60 * reps) << names[k];
    EXPECT_LT(one[k], 0.82 * reps) << names[k];
    EXPECT_GT(two[k], 0.90 * reps) << names[k];
  }
}

// Noise-free points give the truth to the tolerance of the iteration (1e-6 relative).
TEST(MuIFit, ExactPointsGiveTheTruth) {
  const MuIParameters t = truth();
  std::mt19937 rng(1);
  auto pts = noisy_points(t, kPhis, rng, 1e-3, 1e-3);
  for (auto& q : pts) {
    q.I = (t.phi_max - q.phi) / t.phi_slope;
    q.mu = t.friction(q.I);
  }
  const MuIParameters p = fit_mu_i(pts, MuIParameters()).parameters();
  EXPECT_NEAR(p.mu_s, t.mu_s, 1e-6);
  EXPECT_NEAR(p.mu_2, t.mu_2, 1e-6);
  EXPECT_NEAR(p.I_0, t.I_0, 1e-6 * t.I_0);
  EXPECT_NEAR(p.phi_max, t.phi_max, 1e-6);
  EXPECT_NEAR(p.phi_slope, t.phi_slope, 1e-6);
}

// One volume fraction at three rates (the shape of examples/calibration/dry_rate_sweep): b is
// assumed, phi_max = phi + b I* with I* the weighted mean I; rate-dependent I at one phi (as
// soft grains give) is reported, not hidden.
TEST(MuIFit, OnePhiDeterminesOnePointOfTheDilatancyLine) {
  std::vector<MuIPoint> pts;
  for (const double I : {0.017, 0.034, 0.06}) pts.push_back(point(0.6, I, 0.002, 0.35 + 0.2 * I, 0.01));
  MuIParameters assumed;
  assumed.phi_slope = 0.4;
  const MuIFit f = fit_mu_i(pts, assumed);
  EXPECT_EQ(f.dilatancy.b.kind, "assumed");
  EXPECT_EQ(f.dilatancy.b.value, 0.4);
  EXPECT_EQ(f.dilatancy.free, 1);
  const double I_star = (0.017 + 0.034 + 0.06) / 3;  // equal weights
  EXPECT_NEAR(f.dilatancy.phi_max.value, 0.6 + 0.4 * I_star, 1e-8);
  // The three I disagree by 10-20 standard errors: the note says rigid grains would not.
  bool said = false;
  for (const auto& n : f.notes) said = said || n.find("changes with the shear rate") != std::string::npos;
  EXPECT_TRUE(said);
  // Three distinct I: the friction fit frees all three keys (no residual degree of freedom).
  EXPECT_EQ(f.friction.free, 3);
  EXPECT_EQ(f.friction.dof, 0);
}

// The three steady points of the demo's rate sweep (phi = 0.6, gamma_dot = 0.1, 0.2, 0.4;
// docs/calibration.md): mu_e barely rises over I = 0.011..0.040, and the three-key fit runs
// mu_s to its bound 0 with I0 -> 2e-4 (a curve saturated before the first point). The fit is
// redone with I0 held; then no key sits at a bound, the points are matched (chi2 0.21) and the
// rise mu_2 - mu_s = 0.054 +- 0.063 is reported as not determined.
TEST(MuIFit, AFitAtABoundIsRedoneWithTheLastKeyHeld) {
  const std::vector<MuIPoint> pts = {point(0.6, 0.010550, 0.00045, 0.359203, 0.005803),
                                     point(0.6, 0.020697, 0.00062, 0.364164, 0.004474),
                                     point(0.6, 0.039931, 0.00083, 0.365406, 0.002792)};
  const MuIFit f = fit_mu_i(pts, MuIParameters());
  EXPECT_EQ(f.friction.free, 2);
  EXPECT_EQ(f.friction.I_0.kind, "assumed");
  // Weighted linear least squares in (mu_s, mu_2 - mu_s) with I0 = 0.279 (done by hand):
  // mu_s = 0.35890 +- 0.00665, mu_2 - mu_s = 0.0538 +- 0.0634; 1e-4 covers the iteration.
  EXPECT_NEAR(f.friction.mu_s.value, 0.35890, 1e-4);
  EXPECT_NEAR(f.friction.mu_s.sigma, 0.00665, 1e-4);
  EXPECT_NEAR(f.friction.mu_2.value - f.friction.mu_s.value, 0.0538, 1e-3);
  bool refit = false, undetermined = false;
  for (const auto& n : f.notes) {
    refit = refit || n.find("I0 held") != std::string::npos;
    undetermined = undetermined || n.find("mu_2 - mu_s = ") != std::string::npos;
  }
  EXPECT_TRUE(refit);
  EXPECT_TRUE(undetermined);
}

// One rate: mu_2 - mu_s and I0 are held at the assumed values, mu_s makes mu(I) pass through
// the point exactly.
TEST(MuIFit, OneRateHoldsTheShapeAndMatchesThePoint) {
  const MuIParameters assumed;
  const MuIFit f = fit_mu_i({point(0.6, 0.03, 0.002, 0.36, 0.01)}, assumed);
  EXPECT_EQ(f.friction.free, 1);
  EXPECT_EQ(f.friction.I_0.kind, "assumed");
  EXPECT_EQ(f.friction.mu_2.kind, "assumed");
  EXPECT_NEAR(f.parameters().friction(0.03), 0.36, 1e-8);
  EXPECT_NEAR(f.parameters().mu_2 - f.parameters().mu_s, assumed.mu_2 - assumed.mu_s, 1e-12);
  // With one point the stated error of mu_s is that of the point (dmu/dmu_s = 1).
  EXPECT_NEAR(f.friction.mu_s.sigma, 0.01, 1e-6);
  // The flow at that phi has I = 0.03: the law built from the fit reproduces the DEM state.
  EXPECT_NEAR(f.parameters().inertial_number(0.6), 0.03, 1e-10);
  const auto j = mu_i_json(f);
  EXPECT_TRUE(json_all_finite(j));
  EXPECT_EQ(j.at("keys").at("I0").at("kind"), "assumed");
}

// Steady runs of the mu_i law itself in the DEM run format (with the grain written into
// summary.json as the DEM writes it) calibrate back to the law within 3 standard errors.
TEST(MuIFit, SyntheticRunsOfTheLawCalibrateBackToIt) {
  const MuIParameters t = truth();
  const constitutive::MuI law(t);
  std::vector<MuIPoint> pts;
  unsigned long seed = 7;
  for (const double phi : {0.61, 0.58, 0.52, 0.4}) {
    for (const double g : {0.1, 0.3}) {
      const std::string dir = test::temp_dir("mu_i_fit_", std::to_string(phi) + "_" + std::to_string(g));
      SyntheticRun spec;
      spec.phi = phi;
      spec.gamma_dot = g;
      spec.end_time = 60;
      spec.ages = false;
      spec.seed = seed++;
      spec.noise = 0.05 * law.steady_shear_stress(g, phi)(0, 1);
      write_synthetic_run(dir, law, spec);
      // The grain as dem/run.cc writes it (radius, density).
      nlohmann::json s = nlohmann::json::parse(read_text_file(dir + "/summary.json"));
      s["particles"] = {{"radius", 0.5 * t.grain_diameter}, {"density", t.grain_density}};
      write_file_atomic(dir + "/summary.json", s.dump(1));
      pts.push_back(mu_i_point(read_dem_run(dir, false), StressPart::contact, SteadySettings()));
      EXPECT_NEAR(pts.back().I, (t.phi_max - phi) / t.phi_slope, 4 * pts.back().sigma_I) << dir;
    }
  }
  const MuIFit f = fit_mu_i(pts, MuIParameters());
  const Estimate* e[5] = {&f.friction.mu_s, &f.friction.mu_2, &f.friction.I_0, &f.dilatancy.phi_max, &f.dilatancy.b};
  const double v[5] = {t.mu_s, t.mu_2, t.I_0, t.phi_max, t.phi_slope};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(e[k]->value, v[k], 3 * e[k]->sigma) << k;
}

TEST(MuIFit, RunWithoutGrainIsRefusedNamingTheFile) {
  const std::string dir = test::temp_dir("mu_i_fit_", "nograin");
  SyntheticRun spec;
  spec.ages = false;
  spec.end_time = 20;
  write_synthetic_run(dir, constitutive::MuI(truth()), spec);
  const std::string m =
      test::error_of([&] { mu_i_point(read_dem_run(dir, false), StressPart::contact, SteadySettings()); });
  EXPECT_NE(m.find("summary.json"), std::string::npos) << m;
  EXPECT_NE(m.find("particles/radius"), std::string::npos) << m;
}

}  // namespace
}  // namespace grainflow::calibration
