// The calibration takes runs as they come (docs/calibration.md, "Runs as they come"): restart
// branches that start sheared, ages from whichever run has them, fine-then-coarse output
// weighted by information, replicas averaged only when they say so, fabric per run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "app/calibrate/pipeline.h"
#include "app/calibrate/structure_study.h"
#include "calibration/model_series.h"
#include "calibration/synthetic.h"
#include "common/io.h"
#include "constitutive/steady_shear.h"

namespace grainflow::calibration {
namespace {

std::string temp_dir(const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / ("grainflow_import_" + name)).string();
  std::filesystem::remove_all(d);
  make_directories(d);
  return d;
}

// A steady stress at gamma_dot = 0.1 with tau_p = 10, inverted to c1..c4 (c4 D is most of
// sigma_xy, as in the dry DEM); at rest the single-rate dense scaling with gamma_min = 1e-4.
CalibrationPoint truth() {
  const constitutive::SteadyShearStress s{-1.0, -1.2, -1.05, 0.35};
  const auto k = constitutive::invert_steady_shear(s, 0.1, 10, INFINITY);
  CalibrationPoint p;
  p.phi = 0.6;
  p.gamma_dot = 0.1;
  p.tau_p = {10, 0, "exact"};
  p.tau_f_model = INFINITY;
  const double c[4] = {k.c1, k.c2, k.c3, k.c4};
  for (int i = 0; i < 4; ++i) p.c[i] = {c[i], 0, "exact"};
  return p;
}
constexpr double kRest = 1e-4;

TEST(CalibrateImport, RestartBranchesWithoutTheirStartUpAndAgesFromTheReversalOnly) {
  // The usual LAMMPS layout: a start-up (steady run from rest, no ages), then branches that
  // start sheared at t = 50 (their lead of steady rows) and switch at 100; only the reversal
  // branch has contact ages.
  const std::string dir = temp_dir("branches");
  const auto model = point_model(truth(), kRest);
  SyntheticRun s;
  s.noise = 0.02;
  s.end_time = 200;
  s.switch_time = 100;
  std::vector<std::string> dirs;
  for (const std::string proto : {"steady", "cessation", "reversal"}) {
    s.protocol = proto;
    s.initial_state = proto == "steady" ? "rest" : "steady";
    s.start_time = proto == "steady" ? 0 : 50;
    s.ages = proto == "reversal";
    s.seed += 1;
    dirs.push_back(dir + "/" + proto);
    write_synthetic_run(dirs.back(), *model, s);
  }
  FitSettings fs;
  fs.mode = "both";
  fs.rest_rate = kRest;
  const auto runs = read_runs(dirs, fs);
  const CalibrationResult r = calibrate_runs(runs, fs);
  const auto& p = r.states.at(0).steady_point;
  // tau_p from the reversal's steady window (the synthetic histogram's tail is 10).
  EXPECT_LT(std::abs(p.tau_p.value - 10), 3 * p.tau_p.sigma) << p.tau_p.value << " +- " << p.tau_p.sigma;
  for (int i = 0; i < 4; ++i)
    EXPECT_LT(std::abs(p.c[i].value - truth().c[i].value), 3 * p.c[i].sigma + 1e-3 * std::abs(truth().c[i].value))
        << "steady c" << i + 1;
  // The held-out reversal, predicted from its steady start: within the noise (a start from
  // rest at t = 50 would miss the first tau_p after it by the whole steady stress).
  for (const auto& v : r.validations) {
    if (v.kind != "reversal") continue;
    EXPECT_LT(v.nrms_sxy, 2 * v.floor_sxy + 0.02) << v.mode << ": NRMS " << v.nrms_sxy << ", floor " << v.floor_sxy;
    EXPECT_EQ(v.t.front(), 50.0);
  }
  ASSERT_TRUE(r.states[0].transient);
  for (int i = 0; i < 4; ++i) {
    const auto& c = r.states[0].transient->point.c[i];
    EXPECT_LT(std::abs(c.value - truth().c[i].value), 4 * c.sigma + 1e-3 * std::abs(truth().c[i].value)) << "transient c" << i + 1;
  }
}

// The model of a transient fit at the fitted point, sampled on a common grid.
std::vector<Vec6> fitted_curve(const CalibrationResult& r) {
  const auto m = point_model(r.states.at(0).transient->point, kRest);
  ProtocolSpec p;
  p.shear_rate = 0.1;
  p.end_time = 100;
  std::vector<double> t;
  for (int i = 0; i <= 200; ++i) t.push_back(0.5 * i);
  return model_series(*m, p, 0.6, t, t.size());
}

double largest_difference(const std::vector<Vec6>& a, const std::vector<Vec6>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).head<4>().cwiseAbs().maxCoeff());
  return d;
}

TEST(CalibrateImport, FineThenCoarseOutputGivesTheFitOfTheUniformlySampledRun) {
  // A start-up written every 0.1 and the same written every 0.02 to t = 20, then every 0.5.
  // tau_p is fixed at 6 against the data's 10, so the law cannot fit everywhere and where the
  // samples lie matters: with each sample weighted by the time it stands for both grids
  // minimise the same time integral of the squared misfit.
  const std::string dir = temp_dir("intervals");
  const auto model = point_model(truth(), kRest);
  SyntheticRun s;
  s.noise = 1e-4;
  s.end_time = 200;
  s.ages = false;
  write_synthetic_run(dir + "/uniform", *model, s);
  for (int i = 0; i < 1000; ++i) s.times.push_back(0.02 * i);
  for (int i = 0; i <= 360; ++i) s.times.push_back(20 + 0.5 * i);
  write_synthetic_run(dir + "/two_intervals", *model, s);
  FitSettings fs;
  fs.mode = "transient";
  fs.fixed_tau_p = 6;
  fs.rest_rate = kRest;
  // The noise is tiny next to the transient: the window from strain 10 (e^-10 of it left),
  // drift not judged.
  fs.steady.start_strain = 10;
  fs.steady.drift_z = 1e9;
  const auto uniform = calibrate_runs(read_runs({dir + "/uniform"}, fs), fs);
  auto runs = read_runs({dir + "/two_intervals"}, fs);
  const auto two = calibrate_runs(runs, fs);
  const double scale = std::abs(uniform.states[0].steady.mean[3]);
  const double d_info = largest_difference(fitted_curve(uniform), fitted_curve(two));
  // Weighted by counts instead (every weight 1): the fine start-up dominates.
  for (auto& w : runs[0].stress.interval_weight) w = 1;
  const double d_count = largest_difference(fitted_curve(uniform), fitted_curve(calibrate_runs(runs, fs)));
  // The trapezoidal weights of the two grids differ from the rectangle rule of the uniform one
  // by O(dt^2 / tau^2) of the integrand, dt = 0.5, tau = 6: 1 %; on a misfit of a few percent
  // of the stress that is below 1e-3 of it (measured 4.6e-4; weighted by counts 0.34).
  EXPECT_LT(d_info, 1e-3 * scale) << "information weights: " << d_info / scale << ", counts: " << d_count / scale;
  EXPECT_GT(d_count, 5 * d_info) << "counts: " << d_count / scale << ", information: " << d_info / scale;
}

StructureRun run_of(const std::string& dir, const SyntheticRun& s, const std::string& name) {
  write_synthetic_run(dir + "/" + name, *point_model(truth(), kRest), s);
  return structure_run_of(read_dem_run(dir + "/" + name, false), StressPart::contact);
}

TEST(CalibrateImport, OnlyRunsThatSayTheyAreReplicasAreAveraged) {
  const std::string dir = temp_dir("replicas");
  SyntheticRun s;
  s.end_time = 5;
  s.noise = 0.01;
  s.ages = false;
  std::vector<StructureRun> runs;
  for (const std::string prep : {"unjammed", "unjammed", "jammed"}) {
    s.preparation = prep;
    s.seed += 1;
    runs.push_back(run_of(dir, s, prep + std::to_string(s.seed)));
  }
  // Same times, protocol and contact law: the two unjammed seeds merge, the jammed start-up
  // stays apart.
  auto out = average_replicas(runs);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NE(out[0].label.find("mean of 2"), std::string::npos) << out[0].label;
  EXPECT_EQ(out[1].preparation, "jammed");
  // Runs that do not state their preparation (a foreign summary) are never anyone's replicas,
  // unless they name the scene they replicate.
  s.preparation = "";
  runs = {run_of(dir, s, "a"), run_of(dir, s, "b")};
  EXPECT_EQ(average_replicas(runs).size(), 2u);
  s.replica_of = "seed003 in LAMMPS";
  runs = {run_of(dir, s, "c"), run_of(dir, s, "d")};
  EXPECT_EQ(average_replicas(runs).size(), 1u);
  // Different protocols never merge, even under one scene name.
  s.protocol = "cessation";
  s.switch_time = 2.5;
  runs.push_back(run_of(dir, s, "e"));
  EXPECT_EQ(average_replicas(runs).size(), 2u);
}

TEST(CalibrateImport, FabricOptionalPerRun) {
  // Twelve replicas with stress and Z, two of them with the fabric: the stress is the mean of
  // twelve, the fabric the mean of the two that have it.
  std::vector<StructureRun> runs;
  for (int k = 0; k < 12; ++k) {
    StructureRun r;
    r.label = "r" + std::to_string(k);
    r.replica = "scene";
    r.protocol.kind = "steady";
    for (int i = 0; i < 4; ++i) {
      r.t.push_back(0.1 * i);
      r.stress.push_back(Vec6::Constant(double(k)));
      r.Z.push_back(4 + 0.1 * k);
      if (k >= 10) r.fabric.push_back(Vec6::Constant(0.01 * k));
    }
    runs.push_back(r);
  }
  const auto out = average_replicas(runs);
  ASSERT_EQ(out.size(), 1u);
  const StructureRun& m = out[0];
  ASSERT_EQ(m.fabric.size(), 4u);
  EXPECT_DOUBLE_EQ(m.stress[2][3], 5.5);       // mean of 0..11
  EXPECT_NEAR(m.Z[2], 4.55, 1e-12);
  EXPECT_NEAR(m.fabric[2][0], 0.105, 1e-15);  // mean of 0.10, 0.11
  EXPECT_NE(m.label.find("fabric of 2"), std::string::npos) << m.label;
}

}  // namespace
}  // namespace grainflow::calibration
