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

}  // namespace
}  // namespace grainflow
