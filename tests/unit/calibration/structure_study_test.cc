// The structure study's own arithmetic: ensemble means, the reversal metrics on series whose
// answers are known in closed form, and its settings' checks.
#include <gtest/gtest.h>

#include <cmath>

#include "calibration/structure_study.h"

namespace grainflow::calibration {
namespace {

StructureRun run_with(double offset, std::size_t n = 5) {
  StructureRun r;
  r.label = "r";
  r.protocol.kind = "reversal";
  r.switch_index = 2;
  for (std::size_t i = 0; i < n; ++i) {
    r.t.push_back(0.1 * double(i));
    r.stress.push_back(Vec6::Constant(double(i) + offset));
    r.Z.push_back(4 + offset);
    r.fabric.push_back(Vec6::Constant(0.01 * offset));
  }
  return r;
}

TEST(StructureStudy, EnsembleMeanAveragesSampleBySampleAndRejectsOtherGrids) {
  const StructureRun m = ensemble_mean({run_with(0), run_with(1), run_with(5)});
  ASSERT_EQ(m.t.size(), 5u);
  for (std::size_t i = 0; i < m.t.size(); ++i) {
    EXPECT_DOUBLE_EQ(m.stress[i][3], double(i) + 2.0);
    EXPECT_DOUBLE_EQ(m.Z[i], 6.0);
    EXPECT_DOUBLE_EQ(m.fabric[i][0], 0.02);
  }
  EXPECT_NE(m.label.find("mean of 3"), std::string::npos);
  EXPECT_THROW(ensemble_mean({run_with(0), run_with(0, 6)}), InputError);
}

TEST(StructureStudy, MetricsOfAPiecewiseLinearReversalAreExact) {
  // gamma_dot = 0.5, switch at t = 10, samples every 0.1: p = 10 before, then falls linearly
  // to 1 at t = 12 (strain 1) and is back at 10 at t = 14 (strain 2). The metrics work on
  // 5-sample running means: at the tip of the V the mean is 1 + 4.5 (0.1 + 0.2) 2/5 = 1.54
  // (ratio 0.154); 90 % rebuild is at the first sample whose mean reaches
  // 1.54 + 0.9 (10 - 1.54) = 9.154: t = 13.9 (mean 9.46; at 13.8 it is 9.10), strain 1.95.
  ReversalComparison c;
  c.switch_time = 10, c.shear_rate = 0.5;
  ComparisonSeries dem, model;
  dem.name = "DEM", model.name = "model";
  std::size_t k0 = 0;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    if (t > 10 + 1e-9 && k0 == 0) k0 = std::size_t(i);
    c.t.push_back(t);
    double p = 10;
    if (t > 10 && t <= 12) p = 10 - 4.5 * (t - 10);
    if (t > 12 && t <= 14) p = 1 + 4.5 * (t - 12);
    dem.p.push_back(p);
    dem.sxy.push_back(t <= 10 ? 3.0 : -3.0);
    dem.Z.push_back(p / 2);
    model.p.push_back(1.1 * p);
    model.sxy.push_back(1.1 * dem.sxy.back());
    model.Z.push_back(p / 2);
  }
  c.series = {dem, model};
  compute_metrics(c, k0);
  const ReversalMetrics& d = c.series[0].metrics;
  EXPECT_NEAR(d.p_min_ratio, 0.154, 1e-9);
  EXPECT_NEAR(d.p_min_strain, 1.0, 1e-9);
  EXPECT_NEAR(d.p_rebuild90_strain, 1.95, 1e-9);
  EXPECT_NEAR(d.zero_crossing_strain, 0.05, 1e-9);       // the first sample after the switch
  EXPECT_TRUE(std::isnan(d.nrms_sxy));                   // the DEM is the reference
  // A model 10 % above the DEM everywhere has NRMS 0.1 exactly.
  EXPECT_NEAR(c.series[1].metrics.nrms_p, 0.1, 1e-12);
  EXPECT_NEAR(c.series[1].metrics.nrms_sxy, 0.1, 1e-12);
  EXPECT_NEAR(c.series[1].metrics.nrms_Z, 0.0, 1e-15);
}

TEST(StructureStudy, SettingsNameUnknownParameters) {
  ParameterValues v("Structure");
  for (const auto& e : structure_section().entries) v.set(e.name, e.default_value);
  v.set("Fit", "true");
  EXPECT_NO_THROW(structure_settings(v));
  v.set("Free parameters", "fabric_rate, network_brake");
  try {
    structure_settings(v);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("network_brake"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("network_break"), std::string::npos);  // the list of known names
  }
}

}  // namespace
}  // namespace grainflow::calibration
