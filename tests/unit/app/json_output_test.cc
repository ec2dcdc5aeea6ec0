// Non-finite numbers in JSON outputs (common/json_output.h): null, with a note for +-inf,
// read back to the same value; the point command's summary carries no NaN or inf.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cli_helpers.h"
#include "common/json_output.h"

namespace grainflow {
namespace {

TEST(JsonOutput, NonFiniteNumbersAreNullWithANoteForInfinity) {
  nlohmann::json j;
  put_number(j, "tau_f", INFINITY);
  put_number(j, "K", NAN);
  put_number(j, "mu", 0.25);
  EXPECT_EQ(j.dump(), R"({"K":null,"mu":0.25,"tau_f":null,"tau_f_nonfinite":"+inf"})");
  EXPECT_TRUE(std::isinf(read_json_number(j, "tau_f")) && read_json_number(j, "tau_f") > 0);
  EXPECT_TRUE(std::isnan(read_json_number(j, "K")));
  EXPECT_EQ(read_json_number(j, "mu"), 0.25);
  EXPECT_TRUE(std::isnan(read_json_number(j, "missing")));
  // Files written before: "inf" strings.
  EXPECT_TRUE(std::isinf(read_json_number(nlohmann::json::parse(R"({"a":"-inf"})"), "a")));
  EXPECT_TRUE(json_all_finite(j));
  j["bad"] = std::nan("");
  EXPECT_FALSE(json_all_finite(j));
  EXPECT_FALSE(json_all_finite(nlohmann::json::array({1.0, INFINITY})));
}

TEST(JsonOutput, PointSummaryOfASteadyRunHasNoNonFiniteNumbers) {
  // Steady shear has no switch: the jump and the zero crossing are undefined (null).
  const std::string dir = ::testing::TempDir() + "/json_point_" + std::to_string(getpid());
  std::string out;
  ASSERT_EQ(test::run_grainflow("point -s Loading/Protocol=steady -s 'Material/tau_f=inf' -o " + dir, &out), 0) << out;
  const std::string text = test::read_file(dir + "/summary.json");
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_EQ(text.find("inf\""), std::string::npos) << text;
  const auto j = nlohmann::json::parse(text);
  EXPECT_TRUE(j["jump_sxy"].is_null());
  EXPECT_TRUE(j["final_sxy"].is_number());
}

// An error-controlled flow states in summary.json what the controller did and the largest
// estimated error (the max of wall.csv's estimate column); a fixed-step flow has none of it.
TEST(JsonOutput, ControlledFlowSummaryStatesTheToleranceRejectionsAndTheLargestEstimate) {
  const std::string dir = ::testing::TempDir() + "/json_flow_" + std::to_string(getpid());
  const std::string scene = std::string(GRAINFLOW_SOURCE_DIR) + "/examples/flow/planar_reversal.prm";
  std::string out;
  ASSERT_EQ(test::run_grainflow("flow " + scene + " -s 'Boundary/End time=1.5' -s Output/VTU=false -s " +
                                    "Discretization/Cells=0 -s Discretization/Degree=3 -s Discretization/Tolerance=1e-3 -o " + dir,
                                &out),
            0)
      << out;
  const auto j = nlohmann::json::parse(test::read_file(dir + "/summary.json"));
  EXPECT_EQ(j.at("tolerance").get<double>(), 1e-3);
  EXPECT_GE(j.at("rejected_steps").get<long>(), 0);
  const double estimate = j.at("wall_stress_error_estimate_max").get<double>();
  // Of the order of the tolerance times the steady wall stress 0.55 (docs/flow.md: the
  // estimate is within 0.6 ... 1.8 of the error, the error within 3 x the tolerance).
  EXPECT_GT(estimate, 1e-3 * 0.55 / 100);
  EXPECT_LT(estimate, 1e-3 * 0.55 * 10);
  ASSERT_EQ(test::run_grainflow("flow " + scene + " -s 'Boundary/End time=1.5' -s Output/VTU=false -o " + dir, &out), 0)
      << out;
  const auto fixed = nlohmann::json::parse(test::read_file(dir + "/summary.json"));
  EXPECT_FALSE(fixed.contains("rejected_steps"));
  EXPECT_FALSE(fixed.contains("wall_stress_error_estimate_max"));
}

}  // namespace
}  // namespace grainflow
