// Non-finite numbers in JSON outputs (common/json_output.h): null, with a note for +-inf,
// read back to the same value; the point command's summary carries no NaN or inf.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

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
// estimated error of wall.csv's rows; a fixed-step flow has none of it. The scene is the dense
// law's start-up from rest (examples/flow/cylindrical_band.prm, planar): just after the jump
// the estimate of the steps between rows reaches 10 ... 10^3 x the rows' (docs/flow.md, Known
// limits), and the maximum over every step was dominated by them.
TEST(JsonOutput, ControlledFlowSummaryStatesTheToleranceRejectionsAndTheLargestEstimate) {
  const std::string dir = ::testing::TempDir() + "/json_flow_" + std::to_string(getpid());
  const std::string scene = std::string(GRAINFLOW_SOURCE_DIR) + "/examples/flow/cylindrical_band.prm";
  const std::string start_up = "flow " + scene + " -s Geometry/Type=planar -s Boundary/Protocol=startup -s 'Boundary/Initial state=rest' " +
                               "-s 'Boundary/End time=0.5' -s Output/VTU=false -s Output/Interval=0.125 " +
                               "-s 'Output/Profiles at=' -s 'Discretization/Time step=0.125' -o " + dir;
  std::string out;
  ASSERT_EQ(test::run_grainflow(start_up + " -s Discretization/Cells=0 -s Discretization/Degree=3 " +
                                    "-s Discretization/Tolerance=1e-3",
                                &out),
            0)
      << out;
  const auto j = nlohmann::json::parse(test::read_file(dir + "/summary.json"));
  EXPECT_EQ(j.at("tolerance").get<double>(), 1e-3);
  EXPECT_GE(j.at("rejected_steps").get<long>(), 0);
  const double estimate = j.at("wall_stress_error_estimate_max").get<double>();
  // The largest of wall.csv's last column (printed to 12 digits).
  std::istringstream csv(test::read_file(dir + "/wall.csv"));
  std::string line;
  std::getline(csv, line);
  ASSERT_NE(line.find(",wall_stress_error_estimate"), std::string::npos) << line;
  double rows = 0;
  while (std::getline(csv, line)) rows = std::max(rows, std::stod(line.substr(line.rfind(',') + 1)));
  EXPECT_NEAR(estimate, rows, 1e-9 * rows);
  // Of the order of the tolerance times the steady wall stress 1 (docs/flow.md: the estimate
  // within 1/3 ... 3 of the error, the error within 3 x the tolerance).
  EXPECT_GT(estimate, 1e-3 / 100);
  EXPECT_LT(estimate, 1e-3 * 10);
  ASSERT_EQ(test::run_grainflow(start_up + " -s Discretization/Cells=8", &out), 0) << out;
  const auto fixed = nlohmann::json::parse(test::read_file(dir + "/summary.json"));
  EXPECT_FALSE(fixed.contains("rejected_steps"));
  EXPECT_FALSE(fixed.contains("wall_stress_error_estimate_max"));
}

}  // namespace
}  // namespace grainflow
