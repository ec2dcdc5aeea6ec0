// The `grainflow point` command end to end: files, header, summary, errors and exit codes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

namespace {

int run(const std::string& args, std::string* out = nullptr) {
  // One log per test process: ctest runs tests in parallel.
  const std::string log = ::testing::TempDir() + "/grainflow_cli_" + std::to_string(getpid()) + ".log";
  const int rc = std::system((std::string(GRAINFLOW_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  if (out) {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
  }
  return WEXITSTATUS(rc);
}

TEST(PointCommand, ReversalExampleWritesCsvAndSummary) {
  const std::string dir = ::testing::TempDir() + "/point_reversal_summary";
  ASSERT_EQ(run("point " GRAINFLOW_SOURCE_DIR "/examples/point/reversal.prm -o " + dir), 0);
  std::ifstream csv(dir + "/point.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,gamma_dot,sxx,syy,szz,sxy,sxz,syz", 0), 0u);
  std::ifstream js(dir + "/summary.json");
  const auto j = nlohmann::json::parse(js);
  // examples/point/reversal.prm: c4 = 0.05, gamma_dot = 1: the jump is -c4 g.
  EXPECT_NEAR(j["jump_sxy"].get<double>(), -0.05, 1e-12);
  EXPECT_GT(j["strain_to_zero_crossing"].get<double>(), 0.0);
}

TEST(PointCommand, EveryExampleRuns) {
  for (const char* ex :
       {"startup", "steady", "reversal", "cessation", "oscillatory", "rotation", "shear_rotation", "rate_step"}) {
    const std::string dir = ::testing::TempDir() + "/point_" + ex;
    std::string out;
    EXPECT_EQ(run(std::string("point " GRAINFLOW_SOURCE_DIR "/examples/point/") + ex + ".prm -o " + dir, &out), 0)
        << ex << ": " << out;
  }
}

TEST(PointCommand, BadInputIsAnErrorNamingTheKey) {
  std::string out;
  EXPECT_EQ(run("point -s Material/c9=1", &out), 2);
  EXPECT_NE(out.find("c9"), std::string::npos) << out;
  EXPECT_EQ(run("point -s Loading/Protocol=reversal -s 'Loading/Switch time=5' -s 'Loading/End time=2'", &out), 2);
  EXPECT_NE(out.find("Switch time"), std::string::npos) << out;
  EXPECT_EQ(run("point -s Loading/Protocol=file", &out), 2);
  EXPECT_NE(out.find("History file"), std::string::npos) << out;
  EXPECT_EQ(run("point /nonexistent/scene.prm", &out), 2);
  EXPECT_NE(out.find("cannot read"), std::string::npos) << out;
}

TEST(PointCommand, HelpListsParameters) {
  std::string out;
  EXPECT_EQ(run("point --help", &out), 0);
  EXPECT_NE(out.find("Coefficient law"), std::string::npos);
  EXPECT_EQ(run("--help", &out), 0);
  EXPECT_NE(out.find("point"), std::string::npos);
}

}  // namespace
