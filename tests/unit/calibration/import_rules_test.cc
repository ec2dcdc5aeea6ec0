// Runs as they come (docs/calibration.md, "Runs as they come"): what the reader makes of a
// run that starts in a sheared steady state, of strict and version-aware summaries, and the
// information weight of every sample (interval, ensemble size, standard errors).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calibration/dem_run.h"
#include "calibration/model_series.h"
#include "calibration/structure_fit.h"
#include "calibration/synthetic.h"
#include "common/csv_table.h"
#include "common/io.h"
#include "common/run_format.h"
#include "run_helpers.h"

namespace grainflow::calibration {
namespace {

using test::error_of;
using test::material;
std::string temp_dir(const std::string& name) { return test::temp_dir("grainflow_import_rules_", name); }

// The law's steady stress at the run's rate: what a run that starts sheared starts with.
Vec6 steady_stress(const constitutive::Model& m, double gamma_dot) {
  constitutive::Mat3 L = constitutive::Mat3::Zero();
  L(0, 1) = gamma_dot;
  return constitutive::to_voigt(m.stress(m.steady_state(L, 0.6), L));
}

TEST(ImportRules, ARestartBranchStartsTheLawInItsSteadyStateNotFromItsMeasuredStress) {
  const auto model = point_model(material(), 0.1);
  const Vec6 ss = steady_stress(*model, 0.1);
  const std::string dir = temp_dir("branch");
  SyntheticRun s;
  s.protocol = "reversal";
  s.initial_state = "steady";
  s.start_time = 25;  // a lead of steady rows before the switch at 50
  s.switch_time = 50;
  s.end_time = 80;
  write_synthetic_run(dir + "/lead", *model, s);
  const DemRun run = read_dem_run(dir + "/lead", false);
  EXPECT_EQ(run.summary.initial_state, "steady");
  EXPECT_EQ(run.protocol.kind, "reversal");
  EXPECT_EQ(run.protocol.switch_time, 50.0);
  const auto m = model_series(*model, protocol_of(run), 0.6, run.stress.t, run.protocol.switch_index);
  // From the first sample on the law is in its steady state, viscous part included once: the
  // stress is the steady stress (exactly, up to the integrator's tolerance), not the measured
  // stress taken as structural plus c4 D again.
  const double c4D = 5 * 0.1 / 2;  // c4 D_xy
  ASSERT_GT(c4D, 0.1 * std::abs(ss[3]));
  for (std::size_t i = 0; i < run.protocol.switch_index; ++i)
    EXPECT_NEAR(m[i][3], ss[3], 1e-6 * std::abs(ss[3])) << "t = " << run.stress.t[i];
  // A start from rest at t0 would be far from it at t0.
  ProtocolSpec from_rest = protocol_of(run);
  from_rest.steady_start = false;
  const auto r = model_series(*model, from_rest, 0.6, run.stress.t, run.protocol.switch_index);
  EXPECT_GT(std::abs(r[0][3] - ss[3]), 0.1 * std::abs(ss[3]));

  // The structure study's integration of the same run: the steady start, not the measured
  // stress taken as structure (which adds c4 D a second time on top of it).
  StructureRun sr = structure_run_of(run, StressPart::contact);
  EXPECT_TRUE(sr.steady_start);
  sr.measured_start = true;  // the study sets it for every run; the steady start wins
  StructureIntegration integ;
  integ.method = "cvode";
  const auto ms = structure_series(*model, sr, integ);
  EXPECT_NEAR(ms.stress.front()[3], ss[3], 1e-6 * std::abs(ss[3]));
  sr.steady_start = sr.protocol.steady_start = false;
  const auto twice = structure_series(*model, sr, integ);
  EXPECT_GT(std::abs(twice.stress.front()[3] - ss[3]), 0.5 * c4D) << "the old start counted c4 D again";

  // A branch that switches at its first sample (no steady rows kept): the rate before it is
  // the summary's, and the series after the switch is the lead run's, sample for sample.
  SyntheticRun b = s;
  std::vector<double> t;
  for (std::size_t i = run.protocol.switch_index; i < run.stress.size(); ++i) t.push_back(run.stress.t[i]);
  b.times = t;
  write_synthetic_run(dir + "/branch", *model, b);
  const DemRun br = read_dem_run(dir + "/branch", false);
  EXPECT_EQ(br.protocol.kind, "reversal");
  EXPECT_EQ(br.protocol.switch_index, 0u);
  EXPECT_EQ(br.protocol.shear_rate, 0.1);
  const auto mb = model_series(*model, protocol_of(br), 0.6, br.stress.t, 0);
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(mb[i][3], m[run.protocol.switch_index + i][3], 1e-5 * std::abs(ss[3])) << "t = " << t[i];
  // Without initial_state = steady the same file is a start-up from rest at the reversed rate.
  std::string text = read_text_file(dir + "/branch/summary.json");
  text.replace(text.find("\"initial_state\": \"steady\""), 25, "\"initial_state\": \"rest\"  ");
  std::ofstream(dir + "/branch/summary.json") << text;
  const DemRun lost = read_dem_run(dir + "/branch", false);
  EXPECT_EQ(lost.protocol.kind, "steady");
  EXPECT_EQ(lost.protocol.shear_rate, -0.1);
}

TEST(ImportRules, StrictSummariesNameTheFileAndTheKey) {
  const std::string dir = temp_dir("strict");
  SyntheticRun s;
  s.end_time = 2;
  write_synthetic_run(dir, *point_model(material(), 0.1), s);
  const std::string file = dir + "/summary.json";
  struct Case {
    const char* json;
    std::vector<std::string> words;
  };
  const std::string law = R"("contact_law": {"name": "parallel", "parameters": {"kn": 1}})";
  const std::string prot = R"("protocol": {"kind": "steady"})";
  const std::string v2 = R"({"run_format_version": 2, "shear_rate": 0.1, "volume_fraction": 0.6, )";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {v2 + prot + "}", {"missing key \"contact_law\"", "version 2"}},
      {v2 + law + "}", {"missing key \"protocol\""}},
      {v2 + law + R"(, "protocol": "steady"})", {"\"protocol\"", "not an object"}},
      {R"({"shear_rate": 0.1, "volume_fraction": 0.6, "protocol": "steady"})", {"\"protocol\"", "not an object"}},
      {v2 + law + ", " + prot + R"(, "temperature": 1})", {"unknown key \"temperature\""}},
      {v2 + R"("contact_law": {"parameters": {}}, )" + prot + "}", {"contact_law.name"}},
      {v2 + law + R"(, "protocol": {"switch_time": 1}})", {"protocol.kind"}},
      {v2 + law + ", " + prot + R"(, "initial_state": "sheared"})", {"initial_state", "sheared"}},
      {v2 + law + ", " + prot + R"(, "ensemble_size": 0})", {"ensemble_size"}},
      {v2 + law + ", " + prot + R"(, "preparation": {"Z0": 4}})", {"preparation.protocol"}},
  };
  for (const auto& [json, words] : cases) {
    std::ofstream(file) << json;
    const std::string m = error_of([&] { read_dem_run(dir, false); });
    EXPECT_NE(m.find(file), std::string::npos) << json << ": " << m;
    for (const auto& w : words) EXPECT_NE(m.find(w), std::string::npos) << json << ": " << m;
  }
  // Version 1 may omit the contact law and the protocol (the law is then "not stated").
  std::ofstream(file) << R"({"shear_rate": 0.1, "volume_fraction": 0.6})";
  EXPECT_EQ(read_dem_run(dir, false).summary.contact_law, "");
  // The complete version-2 summary reads, with the new keys.
  std::ofstream(file) << v2 + law + ", " + prot + R"(, "replica_of": "seed003", "ensemble_size": 4})";
  const DemRun r = read_dem_run(dir, false);
  EXPECT_EQ(r.summary.replica_of, "seed003");
  EXPECT_EQ(r.stress.ensemble_size, 4.0);
}

TEST(ImportRules, EverySampleWeighsItsIntervalAndItsEnsemble) {
  // Fine (0.1) then coarse (0.5) output: the weights are the trapezoidal rule's over the
  // coarse interval of the steady part.
  std::vector<double> t;
  for (int i = 0; i <= 10; ++i) t.push_back(0.1 * i);
  for (int i = 1; i <= 10; ++i) t.push_back(1 + 0.5 * i);
  const auto w = interval_weights(t, t.size());
  EXPECT_DOUBLE_EQ(w[0], 0.2);
  EXPECT_DOUBLE_EQ(w[5], 0.2);
  EXPECT_DOUBLE_EQ(w[10], 0.6);  // (1.5 - 0.9) / 2 / 0.5
  EXPECT_DOUBLE_EQ(w[15], 1.0);
  EXPECT_DOUBLE_EQ(w.back(), 1.0);
  // A uniform grid weighs every sample exactly 1 (the behaviour of counts).
  std::vector<double> u;
  for (int i = 0; i <= 100; ++i) u.push_back(0.1 * i);
  for (double x : interval_weights(u, u.size())) EXPECT_EQ(x, 1.0);

  // Ensemble size and standard errors through the reader.
  const std::string dir = temp_dir("weights");
  SyntheticRun s;
  s.end_time = 5;
  s.ensemble_size = 9;
  write_synthetic_run(dir, *point_model(material(), 0.1), s);
  DemRun r = read_dem_run(dir, false);
  EXPECT_DOUBLE_EQ(r.stress.residual_weight(3, 3, StressPart::contact, 1.0), 3.0);
  // With standard-error columns the weight is noise / se (the ensemble size is in the se).
  const CsvTable table = CsvTable::read(dir + "/stress.csv");
  std::vector<std::string> cols = table.columns();
  for (const char* p : {"s", "k"})
    for (const auto& c : run_format::voigt_suffixes()) cols.push_back(p + c + run_format::kStandardErrorSuffix);
  {
    CsvWriter csv(dir + "/stress.csv", cols, 15);
    for (std::size_t i = 0; i < table.rows(); ++i) {
      std::vector<double> row;
      for (const auto& c : table.columns()) row.push_back(table.column(c)[i]);
      for (int k = 0; k < 12; ++k) row.push_back(k < 6 ? 0.5 : 0.0);
      csv.row(row);
    }
    csv.close();
  }
  r = read_dem_run(dir, false);
  EXPECT_DOUBLE_EQ(r.stress.residual_weight(3, 3, StressPart::contact, 2.0), 4.0);
  EXPECT_DOUBLE_EQ(r.stress.residual_weight(3, 3, StressPart::total, 2.0), 4.0);
  // A file with some of the standard-error columns names the first one missing.
  std::string text = read_text_file(dir + "/stress.csv");
  text.replace(text.find(",kyz_se"), 7, ",other ");
  std::ofstream(dir + "/stress.csv") << text;
  EXPECT_NE(error_of([&] { read_dem_run(dir, false); }).find("kyz_se"), std::string::npos);
}

}  // namespace
}  // namespace grainflow::calibration
