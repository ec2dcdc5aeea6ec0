// Synthetic round trip: series made by the constitutive module from known parameters plus
// noise, written in the DEM output format, calibrated; the parameters must come back within
// their reported uncertainty.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "app/calibrate/pipeline.h"
#include "calibration/model_series.h"
#include "calibration/synthetic.h"
#include "common/io.h"
#include "constitutive/steady_shear.h"

namespace grainflow::calibration {
namespace {

std::string temp_dir(const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / ("grainflow_rt_" + name)).string();
  std::filesystem::remove_all(d);
  make_directories(d);
  return d;
}

// The "true" material: a steady stress at gamma_dot = 0.1 with tau_p = 10 (tau_p gamma_dot
// = 1), inverted once to c1..c4; at rest the table law's single-rate dense scaling with
// gamma_min = 1e-4 freezes the stress (tau_p = 1e4), as in the seed-003 cessation.
struct Truth {
  double phi = 0.6, g = 0.1, tau_p = 10, tau_f = INFINITY, rest = 1e-4;
  CalibrationPoint point;
  explicit Truth(double tau_f_ = INFINITY) : tau_f(tau_f_) {
    const constitutive::SteadyShearStress s{-1.0, -1.2, -1.05, 0.35};
    const auto k = constitutive::invert_steady_shear(s, g, tau_p, tau_f);
    point.phi = phi;
    point.gamma_dot = g;
    point.tau_p = {tau_p, 0, "exact"};
    point.tau_f_model = tau_f;
    const double c[4] = {k.c1, k.c2, k.c3, k.c4};
    for (int i = 0; i < 4; ++i) point.c[i] = {c[i], 0, "exact"};
  }
};

// GRAINFLOW_TEST_SEED shifts the noise seeds (to check the coverage of the stated
// uncertainties over many realisations; the suite runs with the default).
unsigned long seed_offset() {
  const char* e = std::getenv("GRAINFLOW_TEST_SEED");
  return e ? std::strtoul(e, nullptr, 10) : 0;
}

std::vector<std::string> write_runs(const std::string& dir, const Truth& truth, double kinetic_fraction,
                                    const std::string& law, unsigned long seed) {
  seed += 1000 * seed_offset();
  const auto model = point_model(truth.point, truth.rest);
  SyntheticRun s;
  s.phi = truth.phi;
  s.gamma_dot = truth.g;
  s.tau_p = truth.tau_p;
  s.noise = 0.02;
  s.kinetic_fraction = kinetic_fraction;
  s.contact_law = law;
  if (law == "serial") s.contact_parameters = {{"K", 40000.0}, {"R", 40000.0 * truth.tau_f}};
  std::vector<std::string> dirs;
  for (const std::string proto : {"steady", "cessation", "reversal"}) {
    s.protocol = proto;
    s.end_time = 200;
    s.switch_time = 100;
    s.seed = seed++;
    dirs.push_back(dir + "/" + proto);
    write_synthetic_run(dirs.back(), *model, s);
  }
  return dirs;
}

void expect_within(const Estimate& e, double truth, double sigmas, const std::string& what) {
  EXPECT_TRUE(std::isfinite(e.sigma) && e.sigma > 0) << what << " has no uncertainty";
  EXPECT_LT(std::abs(e.value - truth), sigmas * e.sigma)
      << what << " = " << e.value << " +- " << e.sigma << ", truth " << truth;
}

TEST(CalibrationRoundTrip, SteadyAndTransientModesRecoverTheParametersWithinThreeSigma) {
  const std::string dir = temp_dir("dry");
  const Truth truth;
  const auto dirs = write_runs(dir, truth, 0.0, "parallel", 11);
  FitSettings fs;
  fs.mode = "both";
  fs.rest_rate = truth.rest;
  const auto runs = read_runs(dirs, fs);
  const CalibrationResult r = calibrate_runs(runs, fs);
  ASSERT_EQ(r.states.size(), 1u);
  const auto& st = r.states[0];
  // tau_p from the age tail (a head of short contacts, tau_head = 0.05, half of all counts).
  expect_within(st.steady_point.tau_p, truth.tau_p, 3, "tau_p");
  EXPECT_LT(st.steady_point.tau_p.sigma / truth.tau_p, 0.05);
  EXPECT_GE(st.tail->tail_start, 0.25);  // the head (mean 0.05) is cut off
  // Dry contacts: no decay after cessation: a lower bound, the model uses inf.
  EXPECT_EQ(st.steady_point.tau_f.kind, "lower_bound");
  EXPECT_GT(st.steady_point.tau_f.value, 100.0);
  EXPECT_TRUE(std::isinf(st.steady_point.tau_f_model));
  for (int i = 0; i < 4; ++i) {
    expect_within(st.steady_point.c[i], truth.point.c[i].value, 3, "steady c" + std::to_string(i + 1));
    ASSERT_TRUE(st.transient);
    expect_within(st.transient->point.c[i], truth.point.c[i].value, 3, "transient c" + std::to_string(i + 1));
  }
  // White noise and the true model: the residual variance is the noise variance.
  EXPECT_NEAR(st.transient->chi2_per_dof, 1.0, 0.1);
  // Held-out reversal: the model reproduces data made by the same model to the noise level.
  bool seen = false;
  for (const auto& v : r.validations)
    if (v.kind == "reversal") {
      seen = true;
      EXPECT_LT(v.nrms_sxy, 0.15) << v.mode;
      EXPECT_NEAR(v.model.zero_crossing_strain, v.dem.zero_crossing_strain, 0.05) << v.mode;
    }
  EXPECT_TRUE(seen);
  // Files: parameters.json readable by the table law's reader with the recovered numbers.
  write_calibration(r, dir + "/out", {{"test", "round trip"}}, false);
  const ParametersFile back = read_parameters_file(dir + "/out/parameters.json");
  EXPECT_DOUBLE_EQ(back.points[0].c[1].value, st.steady_point.c[1].value);
  EXPECT_DOUBLE_EQ(back.gamma_min, truth.rest);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/parameters_transient.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/validation.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/report.md"));
}

TEST(CalibrationRoundTrip, SerialContactsAndTotalStress) {
  // Serial contacts with tau_f = R/K = 20; the contact part is 70 % of the stress, the
  // kinetic part 30 %: Stress = total must give the truth back.
  const std::string dir = temp_dir("serial");
  const Truth truth(20.0);
  const auto dirs = write_runs(dir, truth, 0.3, "serial", 21);
  FitSettings fs;
  fs.mode = "steady";
  fs.part = StressPart::total;
  fs.stress_name = "total";
  fs.rest_rate = truth.rest;
  const CalibrationResult r = calibrate_runs(read_runs(dirs, fs), fs);
  const auto& p = r.states[0].steady_point;
  EXPECT_EQ(p.tau_f.kind, "exact");
  EXPECT_DOUBLE_EQ(p.tau_f_model, 20.0);
  // The DEM decay after cessation is 1/(1/tau_p,rest + 1/tau_f) = 1/(1e-4 + 0.05) ~ 19.96.
  ASSERT_TRUE(r.states[0].tau_f.decay.decays);
  EXPECT_NEAR(r.states[0].tau_f.decay.T, 1 / (1 / 1e4 + 1 / 20.0), 3 * r.states[0].tau_f.decay.sigma_T);
  for (int i = 0; i < 4; ++i) expect_within(p.c[i], truth.point.c[i].value, 3, "c" + std::to_string(i + 1));
}

TEST(CalibrationRoundTrip, FixedTauPNeedsOnlyStressAndSummary) {
  // A cluster run directory with stress.csv and summary.json only: Fixed tau_p = 10 (the
  // truth) gives the steady c back within 3 sigma, with tau_p marked fixed.
  const std::string dir = temp_dir("fixed");
  const Truth truth;
  auto dirs = write_runs(dir, truth, 0.0, "parallel", 31);
  for (const auto& d : dirs) std::filesystem::remove(d + "/ages.csv");
  FitSettings fs;
  fs.mode = "steady";
  fs.fixed_tau_p = truth.tau_p;
  fs.rest_rate = truth.rest;
  const CalibrationResult r = calibrate_runs(read_runs(dirs, fs), fs);
  const auto& p = r.states[0].steady_point;
  EXPECT_EQ(p.tau_p.kind, "fixed");
  EXPECT_DOUBLE_EQ(p.tau_p.value, 10.0);
  for (int i = 0; i < 4; ++i) expect_within(p.c[i], truth.point.c[i].value, 3, "c" + std::to_string(i + 1));
  // Without Fixed tau_p the missing histograms are an error naming the runs.
  fs.fixed_tau_p = 0;
  try {
    calibrate_runs(read_runs(dirs, fs), fs);
    ADD_FAILURE() << "no ages.csv anywhere and no Fixed tau_p was accepted";
  } catch (const InputError& e) {
    for (const auto& d : dirs) EXPECT_NE(std::string(e.what()).find(d), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Fixed tau_p"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace grainflow::calibration
