// The `grainflow dem` command: output files and their headers, the collide JSON, errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "helpers.h"

namespace {
int run_command(const std::string& cmd, std::string* out) {
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  if (!f) return -1;
  char buf[4096];
  out->clear();
  while (std::size_t n = fread(buf, 1, sizeof buf, f)) out->append(buf, n);
  const int rc = pclose(f);
  return WEXITSTATUS(rc);
}
}  // namespace

TEST(DemCommand, CollidePrintsRestitutionContactTimeAndTauF) {
  std::string out;
  ASSERT_EQ(run_command(std::string(GRAINFLOW_BINARY) + " dem collide -s Contact/Law=serial", &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_NEAR(double(j["restitution"]), 0.8, 5e-4);  // O(w0 dt) start/end-of-contact error (contact_test.cc)
  EXPECT_NEAR(double(j["contact_time"]), 0.0121, 5e-5);
  EXPECT_NEAR(double(j["tau_f"]) / double(j["contact_time"]), 2.45, 0.01);
}

TEST(DemCommand, RunWritesStressAgesSummaryWithDocumentedHeaders) {
  const std::string dir = dem_test::temp_dir("cli");
  std::string out;
  const std::string cmd = std::string(GRAINFLOW_BINARY) +
                          " dem -s Particles/Number=108 -s Shear/End\\ time=0.5 -s Shear/Shear\\ rate=0.5"
                          " -s 'Run/Statistics=stress,pressure,fabric,groups,ages' --no-progress -o " + dir;
  ASSERT_EQ(run_command(cmd, &out), 0) << out;
  const std::string stress = dem_test::read_text(dir + "/stress.csv");
  EXPECT_EQ(stress.rfind("t,gamma_dot,sxx,syy,szz,sxy,sxz,syz,kxx,kyy,kzz,kxy,kxz,kyz,Z", 0), 0u);
  for (const char* c : {",p,", ",Axx,", ",Ayy,", ",Azz,", ",Axy,", ",group_mean,"})
    EXPECT_NE(stress.substr(0, stress.find('\n')).find(c), std::string::npos) << c;
  EXPECT_EQ(dem_test::read_text(dir + "/ages.csv").rfind("age_lo,age_hi,live,ended", 0), 0u);
  const auto j = nlohmann::json::parse(dem_test::read_text(dir + "/summary.json"));
  EXPECT_EQ(double(j["shear_rate"]), 0.5);
  EXPECT_EQ(double(j["volume_fraction"]), 0.6);
  EXPECT_EQ(j["contact_law"]["name"], "parallel");
  EXPECT_TRUE(j["steady"]["mean"].contains("sxy"));
  EXPECT_TRUE(j["steady"]["stderr"].contains("sxy"));
  EXPECT_TRUE(j["dimensionless"].contains("inertial_number"));
  EXPECT_EQ(j["run_format_version"], 2);
  EXPECT_FALSE(j.contains("tau_p_estimate"));  // the calibration's tail fit is the one estimate
}

TEST(DemCommand, BadSceneIsAnInputErrorNamingTheKey) {
  std::string out;
  EXPECT_EQ(run_command(std::string(GRAINFLOW_BINARY) + " dem -s 'Particles/Volume fraction=0.8' -o /tmp/grainflow_dem_bad", &out), 2);
  EXPECT_NE(out.find("Particles/Volume fraction"), std::string::npos) << out;
  EXPECT_EQ(run_command(std::string(GRAINFLOW_BINARY) + " dem -s 'Run/Time step=0.005' -o /tmp/grainflow_dem_bad", &out), 2);
  EXPECT_NE(out.find("Run/Time step"), std::string::npos) << out;
}
