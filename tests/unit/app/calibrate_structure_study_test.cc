// The structure study's own arithmetic: ensemble means, the reversal metrics on series whose
// answers are known in closed form, and its settings' checks.
#include <gtest/gtest.h>

#include <cmath>

#include "app/calibrate/structure_study.h"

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

TEST(StructureStudy, ExcessOverTheNoiseFloorAndTheMetricWindow) {
  // Before the switch (t = 10, gamma_dot = 1) p alternates 10 -+ 0.5 (11 samples 9.5 and
  // 10 samples 10.5 over t in [8, 10]): sample variance (21 0.25 - 0.25/21)/20. After it
  // p = 10 to strain 3, then 100 (outside the window): RMS(DEM) over the window is 10, so
  // the floor is that standard deviation / 10; a model 10 % above has NRMS 0.1 and
  // e = sqrt(0.01 - floor^2).
  ReversalComparison c;
  c.switch_time = 10, c.shear_rate = 1, c.metric_strain = 3;
  ComparisonSeries dem, model;
  std::size_t k0 = 0;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    if (t > 10 + 1e-9 && k0 == 0) k0 = std::size_t(i);
    c.t.push_back(t);
    const double p = t <= 10 + 1e-9 ? 10 + (i % 2 ? 0.5 : -0.5) : (t <= 13 + 1e-9 ? 10.0 : 100.0);
    dem.p.push_back(p), dem.sxy.push_back(p), dem.Z.push_back(1);
    model.p.push_back(t > 10 + 1e-9 ? 1.1 * p : p), model.sxy.push_back(model.p.back()), model.Z.push_back(1);
  }
  c.series = {dem, model};
  compute_metrics(c, k0);
  const double floor = std::sqrt((21 * 0.25 - 0.25 / 21) / 20) / 10;
  EXPECT_NEAR(c.floor_p, floor, 1e-12);
  const ReversalMetrics& m = c.series[1].metrics;
  EXPECT_NEAR(m.nrms_p, 0.1, 1e-12);  // the 100s after strain 3 are outside the window
  EXPECT_NEAR(m.excess_p, std::sqrt(0.01 - floor * floor), 1e-12);
  EXPECT_NEAR(m.excess_sxy, m.excess_p, 1e-15);
  // A model inside the floor has no excess.
  c.series[1].p = c.series[0].p;
  for (std::size_t i = k0; i < c.t.size(); ++i) c.series[1].p[i] *= 1.01;
  compute_metrics(c, k0);
  EXPECT_EQ(c.series[1].metrics.excess_p, 0.0);
}

// The Structure section at its defaults, with the study on.
ParameterValues structure_fit_on() {
  ParameterValues v("Structure");
  for (const auto& e : structure_section().entries) v.set(e.name, e.default_value);
  v.set("Fit", "true");
  return v;
}

// The InputError structure_settings(v) throws (empty if none).
std::string settings_error(const ParameterValues& v) {
  try {
    structure_settings(v);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StructureStudy, SettingsNameUnknownParameters) {
  ParameterValues v = structure_fit_on();
  EXPECT_NO_THROW(structure_settings(v));
  v.set("Free parameters", "fabric_rate, network_brake");
  const std::string e = settings_error(v);
  EXPECT_NE(e.find("network_brake"), std::string::npos) << e;
  EXPECT_NE(e.find("network_break"), std::string::npos) << e;  // the list of known names
}

// Search = none needs no free key (it fits nothing); a fit does, and says how to score instead.
TEST(StructureStudy, ScoringWithoutAFitNeedsNoFreeKeyAFitDoes) {
  ParameterValues v = structure_fit_on();
  v.set("Free parameters", "");
  const std::string e = settings_error(v);
  EXPECT_NE(e.find("Structure/Free parameters"), std::string::npos) << e;
  EXPECT_NE(e.find("Search = none"), std::string::npos) << e;
  v.set("Search", "none");
  EXPECT_EQ(structure_settings(v).search, "none");
}

// The structured_zr keys of the section (start values, or the law with Search = none) take
// negative values only where the fit's box does: the phi slopes.
TEST(StructureStudy, OnlyThePhiSlopesMayBeNegative) {
  for (const auto& e : structure_section().entries) {
    if (e.name == "network_break_phi_slope" || e.name == "fabric_amplitude_phi_slope") {
      EXPECT_LT(e.lower, 0) << e.name;
    } else if (e.name == "fabric_rate" || e.name == "network_break" || e.name == "network_rigidity") {
      EXPECT_EQ(e.lower, 0) << e.name;
    }
  }
}

// A turn by `angle` at t = 10 (gamma_dot 0.5, samples every 0.1): Z and p constant before,
// then down linearly to z_min and p_min at t = 11 and back at t = 12. The centred 5-sample
// running mean at the tip has (0.1 + 0.2) 2/5 = 0.12 of the dip filled in (the V's slope is
// 1 per time unit in units of the dip): it reaches 0.88 of the dip.
StructureRun turn(const std::string& kind, double angle, double z_min, double p_min) {
  StructureRun r;
  r.label = kind + " " + std::to_string(angle);
  r.protocol.kind = kind;
  r.protocol.rotation_angle = angle;
  r.protocol.switch_time = 10;
  r.protocol.shear_rate = 0.5;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    if (t > 10 + 1e-9 && r.switch_index == 0) r.switch_index = std::size_t(i);
    const double v = t <= 10 || t >= 12 ? 0.0 : 1 - std::abs(t - 11);  // 0 .. 1 .. 0
    r.t.push_back(t);
    r.Z.push_back(5 * (1 - v * (1 - z_min)));
    const double p = 60 * (1 - v * (1 - p_min));
    r.stress.push_back((Vec6() << -p, -p, -p, 20, 0, 0).finished());
  }
  return r;
}

TEST(StructureStudy, FittedTurnsGiveTheRigidityThresholdTheirDipsImply) {
  // Dips of the running means: Z 1 - 0.88 (1 - 0.9) = 0.912, p 1 - 0.88 (1 - 0.5) = 0.56;
  // zeta_c = (0.912 - 0.56) / (1 - 0.56) = 0.8 (the same as from the dips themselves: the
  // running mean scales both by 0.88).
  const auto dips = fitted_turn_dips({turn("rotation", 60, 0.9, 0.5), turn("reversal", 180, 0.2, 0.0),
                                      turn("rotation", 135, 0.5, 0.1), turn("rotation", 90, 0.99, 0.99),
                                      turn("steady", 0, 1, 1)});
  ASSERT_EQ(dips.size(), 2u);  // the held-out turns (reversal, 135 degrees) and the start-up are left out
  EXPECT_EQ(dips[0].angle, 60);
  EXPECT_NEAR(dips[0].Z_min, 0.912, 1e-12);
  EXPECT_NEAR(dips[0].p_min, 0.56, 1e-12);
  EXPECT_NEAR(dips[0].zeta_c, 0.8, 1e-12);
  EXPECT_NEAR(dips[1].p_min, 1 - 0.88 * 0.01, 1e-12);
  EXPECT_TRUE(std::isnan(dips[1].zeta_c));  // p hardly dips: no threshold to read
}

}  // namespace
}  // namespace grainflow::calibration
