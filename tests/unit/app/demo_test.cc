// A tiny version of the demo chain (seconds): DEM -> calibration -> point -> flows -> report,
// and the numbers it writes agree with each other.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "calibration/parameters_file.h"
#include "common/parameters.h"

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(DemoCommand, TinyChainWritesConsistentReport) {
  const std::string dir = ::testing::TempDir() + "/demo_tiny_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  // 108 spheres, strain 4 of steady shear at a high rate (enough for the calibration's steady
  // window test) and 0.5 after the switch: seconds. The lattice start: 108 grains from the
  // embedded unjammed packing fluctuate too much for the steady-window test at strain 4.
  // One thread, no re-sorting: the trajectory (chaotic, so it depends on the order of the
  // force sums) this 108-grain chain was sized for; with re-sorting its cessation run's
  // start-up transient fills half of the steady window and the calibration refuses it.
  const std::string cmd = std::string(GRAINFLOW_BINARY) +
                          " demo -o " + dir +
                          " -s Particles/Number=108 -s Preparation/Protocol=lattice"
                          " -s Run/Threads=1 -s Run/Sort=false"
                          " -s 'Demo/Shear rates=0.5' -s 'Demo/Switch time=8'"
                          " -s 'Demo/End time=9' -s Demo/Jobs=2 -s 'Run/Sample interval=0.02'"
                          " -s 'Continuum/Time step=0.02' -s Continuum/Cells=16 > " + log + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(log);
  for (const char* f : {"report.md", "calibration/parameters.json", "calibration/validation.csv",
                        "point_reversal/point.csv", "point_cessation/summary.json", "flow_planar_reversal/wall.csv",
                        "flow_cylindrical_reversal/profiles.csv", "scenes/calibrate.prm", "scenes/dem.prm",
                        "calibration/structure.md", "calibration/structure.prm", "calibration/structure_comparison.csv",
                        "flow_planar_reversal_structured/wall.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;

  // parameters.json read back reproduces the continuum curves: the material point's jump at
  // the reversal is -c4 g with c4 of the calibrated state (the table law at a tabulated rate
  // returns the tabulated value), and at the cessation -c4 g / 2.
  const auto params = grainflow::calibration::read_parameters_file(dir + "/calibration/parameters.json");
  ASSERT_FALSE(params.points.empty());
  const auto& p = params.points.front();
  EXPECT_NEAR(p.gamma_dot, 0.5, 1e-12);
  const double c4 = p.c[3].value, g = 0.5;
  const auto rev = nlohmann::json::parse(slurp(dir + "/point_reversal/summary.json"));
  const auto ces = nlohmann::json::parse(slurp(dir + "/point_cessation/summary.json"));
  const double scale = std::abs(rev["steady"]["sxy"].get<double>());
  EXPECT_NEAR(rev["jump_sxy"].get<double>(), -c4 * g, 1e-9 * scale);
  EXPECT_NEAR(ces["jump_sxy"].get<double>(), -c4 * g / 2, 1e-9 * scale);
  // The report quotes the same c4.
  const std::string report = slurp(dir + "/report.md");
  EXPECT_NE(report.find("| c4 |"), std::string::npos);
  EXPECT_NE(report.find("reversal"), std::string::npos);
  // Both laws are in the report, and in steady shear they are the same law: the Couette flows
  // start from the steady state, and the structured_zr wall stress equals the ZR one to the
  // rounding of the two steady solves (6x6 LU, ~1e-14) and of the CSV (11 digits).
  EXPECT_NE(report.find("Two laws on the held-out reversal"), std::string::npos);
  EXPECT_NE(report.find("| structured_zr |"), std::string::npos);
  const auto first_wall_stress = [&](const std::string& run) {
    std::istringstream in(slurp(dir + "/" + run + "/wall.csv"));
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    return std::stod(grainflow::split_list(row)[2]);
  };
  const double zr = first_wall_stress("flow_planar_reversal"), szr = first_wall_stress("flow_planar_reversal_structured");
  EXPECT_NEAR(szr, zr, 1e-9 * std::abs(zr));
}

// The demo's cost is its DEM sweep (step 1): --dry-run prints that step's estimate and stops
// before any DEM step, and the demo's Budget section refuses it, naming the limit, unless
// --yes. Before, the demo took neither and ran the whole chain under --dry-run.
TEST(DemoCommand, DryRunAndBudgetReachTheDemSweep) {
  const std::string dir = ::testing::TempDir() + "/demo_budget_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  const std::string bin = std::string(GRAINFLOW_BINARY);
  const std::string dry = bin + " demo --dry-run -o " + dir + "/dry > " + dir + ".out 2>&1";
  ASSERT_EQ(std::system(dry.c_str()), 0) << slurp(dir + ".out");
  const std::string out = slurp(dir + ".out");
  EXPECT_NE(out.find("estimate: "), std::string::npos) << out;
  EXPECT_NE(out.find("DEM runs of 864 particles"), std::string::npos) << out;
  EXPECT_NE(out.find("within the budget"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/dry/scenes/calibrate.prm"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/dry/calibration")) << "a dry run ran the calibration";
  EXPECT_FALSE(std::filesystem::exists(dir + "/dry/report.md"));

  const std::string over = bin + " demo -s 'Budget/Max time=1' -o " + dir + "/over > " + dir + ".out 2>&1";
  const int rc = std::system(over.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2) << slurp(dir + ".out");
  const std::string err = slurp(dir + ".out");
  EXPECT_NE(err.find("would exceed its budget"), std::string::npos) << err;
  EXPECT_NE(err.find("Budget/Max time = 1 s"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/over/calibration/runs")) << "the DEM started over the budget";
}

}  // namespace
