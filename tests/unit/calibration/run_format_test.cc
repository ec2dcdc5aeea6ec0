// The DEM run format (common/run_format.h) as the calibration reads it: version 2 files from
// the synthetic writer, version-1 files as the DEM wrote them before the version key (aliases
// included), errors naming unknown and missing keys and the file, and the protocols the
// gamma_dot column cannot show alone (rotation) or that it shows as a rate step.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calibration/dem_run.h"
#include "calibration/model_series.h"
#include "calibration/synthetic.h"
#include "calibration/validation.h"
#include "common/io.h"
#include "common/run_format.h"
#include "run_helpers.h"

namespace grainflow::calibration {
namespace {

using test::error_of;
using test::material;
std::string temp_dir(const std::string& name) { return test::temp_dir("grainflow_run_format_", name); }

void write_stress(const std::string& dir, const std::vector<double>& gamma_dot) {
  std::ofstream out(dir + "/stress.csv");
  for (std::size_t i = 0; i < run_format::stress_required_columns().size(); ++i)
    out << (i ? "," : "") << run_format::stress_required_columns()[i];
  out << "\n";
  for (std::size_t r = 0; r < gamma_dot.size(); ++r) {
    out << r << "," << gamma_dot[r];
    for (int c = 0; c < 12; ++c) out << "," << (c == 3 ? 1.0 : 0.0);
    out << ",4\n";
  }
}

TEST(RunFormat, SyntheticRunsCarryTheVersionAndReadBack) {
  const std::string dir = temp_dir("synthetic");
  SyntheticRun s;
  s.protocol = "rotation";
  s.rotation_angle = 135;
  s.end_time = 100;
  s.switch_time = 50;
  write_synthetic_run(dir, *point_model(material(), 0.1), s);
  const std::string text = read_text_file(dir + "/summary.json");
  EXPECT_NE(text.find("\"run_format_version\": 2"), std::string::npos) << text;
  EXPECT_EQ(read_text_file(dir + "/ages.csv").rfind("age_lo,age_hi,live,ended", 0), 0u);
  const DemRun r = read_dem_run(dir, true);
  EXPECT_EQ(r.protocol.kind, "rotation");
  EXPECT_EQ(r.protocol.rotation_angle, 135.0);
  EXPECT_EQ(r.protocol.switch_time, 50.0);
  // The first sample after the switch (t = 50 itself belongs before it, as for a reversal).
  EXPECT_EQ(r.stress.t[r.protocol.switch_index], 50.1);
  EXPECT_EQ(protocol_of(r).rotation_angle, 135.0);
}

TEST(RunFormat, VersionOneSummariesAsTheEngineWroteThemStillRead) {
  const std::string dir = temp_dir("v1");
  write_stress(dir, {0.1, 0.1, 0.1, -0.1, -0.1});
  // Every top-level key of a version-1 DEM summary, and the version-1 aliases.
  std::ofstream(dir + "/summary.json") << R"({"schema": "grainflow.dem.summary", "version": 1, "shear_rate": 0.1,
    "volume_fraction": 0.6, "seed": 3, "protocol": {"kind": "reversal", "end_time": 5, "switch_time": 2.5},
    "contact_law": {"name": "parallel", "parameters": {"kn": 40000}}, "particles": {"number": 864}, "box": [1, 1, 1],
    "time_step": 0.001, "contact_time": 0.05, "tau_f": "inf", "statistics": ["stress"], "steady": {},
    "dimensionless": {}, "tau_p_estimate": {"tau_p": 3}, "contacts_ended_in_window": 10,
    "preparation": {"protocol": "unjammed"}, "performance": {"steps": 1}})";
  const DemRun r = read_dem_run(dir, false);
  EXPECT_EQ(r.protocol.kind, "reversal");
  EXPECT_EQ(r.protocol.switch_time, 2.5);
  EXPECT_EQ(r.protocol.switch_index, 3u);
  EXPECT_EQ(r.summary.preparation, "unjammed");
  EXPECT_EQ(r.summary.contact_law, "parallel");
  EXPECT_EQ(r.summary.contact_parameters.at("kn"), 40000.0);
  EXPECT_EQ(r.summary.seed, 3);
  std::ofstream(dir + "/summary.json") << R"({"gamma_dot": 0.1, "phi": 0.6, "protocol": {"name": "reversal"}})";
  EXPECT_EQ(read_dem_run(dir, false).summary.volume_fraction, 0.6);
  // Version 2 has no aliases.
  std::ofstream(dir + "/summary.json") << R"({"run_format_version": 2, "gamma_dot": 0.1, "volume_fraction": 0.6})";
  const std::string m = error_of([&] { read_dem_run(dir, false); });
  EXPECT_NE(m.find("\"gamma_dot\""), std::string::npos) << m;
  EXPECT_NE(m.find(dir + "/summary.json"), std::string::npos) << m;
}

TEST(RunFormat, UnknownAndMissingKeysNameTheKeyAndFile) {
  const std::string dir = temp_dir("keys");
  write_stress(dir, {0.1, 0.1, 0.1});
  const std::string file = dir + "/summary.json";
  struct Case {
    const char* json;
    const char* key;
  };
  for (const Case& c : {Case{R"({"shear_rate": 0.1, "volume_fraction": 0.6, "temperature": 3})", "\"temperature\""},
                        Case{R"({"shear_rate": 0.1, "volume_fraction": 0.6, "protocol": {"kind": "steady", "tilt": 1}})",
                             "\"protocol.tilt\""},
                        Case{R"({"run_format_version": 2, "shear_rate": 0.1})", "\"volume_fraction\""},
                        Case{R"({"run_format_version": 9, "shear_rate": 0.1, "volume_fraction": 0.6})", "run_format_version"},
                        Case{R"({"shear_rate": 0.1, "volume_fraction": 0.6, "protocol": "spin"})", "spin"}}) {
    std::ofstream(file) << c.json;
    const std::string m = error_of([&] { read_dem_run(dir, false); });
    EXPECT_NE(m.find(c.key), std::string::npos) << c.json << ": " << m;
    EXPECT_NE(m.find(dir), std::string::npos) << m;
  }
}

TEST(RunFormat, RateStepsAndRotationsAreRecognised) {
  const std::string dir = temp_dir("kinds");
  write_stress(dir, {0.1, 0.1, 0.1, 0.3, 0.3});
  std::ofstream(dir + "/summary.json") << R"({"shear_rate": 0.1, "volume_fraction": 0.6})";
  DemRun r = read_dem_run(dir, false);
  EXPECT_EQ(r.protocol.kind, "rate_step");
  EXPECT_DOUBLE_EQ(r.protocol.rate_factor, 3.0);
  EXPECT_EQ(r.protocol.switch_index, 3u);
  // A rotation keeps gamma_dot: the summary must say when and by how much.
  write_stress(dir, {0.1, 0.1, 0.1, 0.1, 0.1});
  std::ofstream(dir + "/summary.json")
      << R"({"run_format_version": 2, "shear_rate": 0.1, "volume_fraction": 0.6, "contact_law": {"name": "parallel"},
            "protocol": {"kind": "rotation", "switch_time": 2}})";
  const std::string m = error_of([&] { read_dem_run(dir, false); });
  EXPECT_NE(m.find("rotation_angle"), std::string::npos) << m;
  std::ofstream(dir + "/summary.json") << R"({"run_format_version": 2, "shear_rate": 0.1, "volume_fraction": 0.6,
    "contact_law": {"name": "parallel"}, "protocol": {"kind": "rotation", "switch_time": 2, "rotation_angle": 90}})";
  r = read_dem_run(dir, false);
  EXPECT_EQ(r.protocol.kind, "rotation");
  EXPECT_EQ(r.protocol.rotation_angle, 90.0);
  EXPECT_EQ(r.protocol.switch_index, 3u);
  // gamma_dot flipping to another magnitude is neither a reversal nor a rate step.
  write_stress(dir, {0.1, 0.1, -0.3});
  std::ofstream(dir + "/summary.json") << R"({"shear_rate": 0.1, "volume_fraction": 0.6})";
  EXPECT_NE(error_of([&] { read_dem_run(dir, false); }).find("rate step"), std::string::npos);
}

// The model along a run's protocol: a rotation by 180 degrees is the reversal and a rate step
// by 1 the steady run, sample for sample (the point driver sees the same L).
TEST(RunFormat, ModelSeriesOfTheNewProtocols) {
  const auto model = point_model(material(), 0.1);
  std::vector<double> t;
  for (int i = 0; i <= 400; ++i) t.push_back(i);  // tau_p = 10: 350 after the switch leave e^-35
  auto series = [&](const std::string& kind, double angle, double factor) {
    ProtocolSpec p;
    p.kind = kind;
    p.shear_rate = 0.1;
    p.switch_time = kind == "steady" ? INFINITY : 50.0;
    p.end_time = 400;
    p.rotation_angle = angle;
    p.rate_factor = factor;
    return model_series(*model, p, 0.6, t, kind == "steady" ? t.size() : 51);
  };
  const auto rev = series("reversal", 180, 1), rot = series("rotation", 180, 1);
  const auto steady = series("steady", 180, 1), step = series("rate_step", 180, 1);
  double d_rot = 0, d_step = 0, scale = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    d_rot = std::max(d_rot, (rev[i] - rot[i]).cwiseAbs().maxCoeff());
    d_step = std::max(d_step, (steady[i] - step[i]).cwiseAbs().maxCoeff());
    scale = std::max(scale, steady[i].cwiseAbs().maxCoeff());
  }
  EXPECT_LE(d_rot, 1e-14 * scale);
  EXPECT_LE(d_step, 1e-14 * scale);
  // A 90-degree turn moves the shear stress to the zy component.
  const auto turn = series("rotation", 90, 1);
  EXPECT_NEAR(turn.back()[5], steady.back()[3], 1e-6 * scale);
  EXPECT_NEAR(turn.back()[3], 0.0, 1e-6 * scale);
}

// A DEM rotation by 180 degrees is validated as the reversal it is: the zero crossing of the
// shear stress along the new direction, for the DEM series and the model alike.
TEST(RunFormat, RotationRunsAreValidatedAlongTheNewDirection) {
  const std::string dir = temp_dir("validate");
  const auto model = point_model(material(), 0.1);
  SyntheticRun s;
  s.end_time = 100;
  s.switch_time = 50;
  s.protocol = "reversal";
  write_synthetic_run(dir + "/reversal", *model, s);
  s.protocol = "rotation";
  s.rotation_angle = 180;
  write_synthetic_run(dir + "/rotation", *model, s);
  const Validation a = validate(read_dem_run(dir + "/reversal", false), *model, StressPart::contact, "steady", true);
  const Validation b = validate(read_dem_run(dir + "/rotation", false), *model, StressPart::contact, "steady", true);
  ASSERT_TRUE(std::isfinite(a.dem.zero_crossing_strain));
  EXPECT_DOUBLE_EQ(b.dem.zero_crossing_strain, a.dem.zero_crossing_strain);
  EXPECT_DOUBLE_EQ(b.model.zero_crossing_strain, a.model.zero_crossing_strain);
  EXPECT_DOUBLE_EQ(b.nrms_sxy, a.nrms_sxy);
}

}  // namespace
}  // namespace grainflow::calibration
