// `grainflow calibrate` end to end: on synthetic runs (Runs = ...), and on a short real DEM
// sweep run in-process.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "app/calibrate/pipeline.h"
#include "calibration/model_series.h"
#include "calibration/synthetic.h"
#include "common/io.h"
#include "constitutive/steady_shear.h"

namespace grainflow::calibration {
namespace {

std::string temp_dir(const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / ("grainflow_cmd_" + name)).string();
  std::filesystem::remove_all(d);
  make_directories(d);
  return d;
}

int run(const std::string& command, std::string& output) {
  // One log per test process, outside the source tree: ctest runs tests in parallel.
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("grainflow_cmd_output_" + std::to_string(getpid()) + ".txt")).string();
  const std::string full = command + " > " + log + " 2>&1";
  const int rc = std::system(full.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  output = s.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CalibrateCommand, RunsModeWritesEveryOutputAndTheTableLawReadsIt) {
  const std::string dir = temp_dir("runs");
  const double g = 0.1, tau_p = 10;
  const auto k = constitutive::invert_steady_shear({-1.0, -1.2, -1.05, 0.35}, g, tau_p, INFINITY);
  CalibrationPoint p;
  p.phi = 0.6;
  p.gamma_dot = g;
  p.tau_p = {tau_p, 0, "exact"};
  p.tau_f_model = INFINITY;
  const double c[4] = {k.c1, k.c2, k.c3, k.c4};
  for (int i = 0; i < 4; ++i) p.c[i] = {c[i], 0, "exact"};
  const auto model = point_model(p, 1e-4);
  SyntheticRun s;
  s.noise = 0.02;
  s.end_time = 200;
  s.switch_time = 100;
  for (const std::string proto : {"steady", "cessation", "reversal"}) {
    s.protocol = proto;
    s.seed += 7;
    write_synthetic_run(dir + "/" + proto, *model, s);
  }
  std::ofstream(dir + "/calibrate.prm") << "subsection Sweep\n  set Runs = steady, cessation, reversal\nend\n"
                                           "subsection Fit\n  set Mode = both\n  set Rest shear rate = 1e-4\nend\n";
  std::string out;
  const int rc = run(std::string(GRAINFLOW_BINARY) + " calibrate " + dir + "/calibrate.prm -o " + dir + "/out", out);
  ASSERT_EQ(rc, 0) << out;
  for (const char* f : {"parameters.json", "parameters_transient.json", "validation.csv", "report.md", "parameters.prm"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  const ParametersFile back = read_parameters_file(dir + "/out/parameters.json");
  ASSERT_EQ(back.points.size(), 1u);
  EXPECT_LT(std::abs(back.points[0].c[1].value - k.c2), 3 * back.points[0].c[1].sigma);
  const std::string report = read(dir + "/out/report.md");
  EXPECT_NE(report.find("predict the reversal"), std::string::npos);
  // The point driver with the table law runs the calibrated file.
  std::ofstream(dir + "/point.prm") << "subsection Material\n  set Model = zhang_rauenzahn\n  set Coefficient law = table\n"
                                       "  set Calibration file = " + dir + "/out/parameters.json\n"
                                       "  set Extrapolate = true\n  set Volume fraction = 0.6\nend\n"
                                       "subsection Loading\n  set Protocol = reversal\n  set Shear rate = 0.1\n"
                                       "  set Switch time = 100\n  set End time = 150\nend\n";
  ASSERT_EQ(run(std::string(GRAINFLOW_BINARY) + " point " + dir + "/point.prm -o " + dir + "/point", out), 0) << out;
  // Without Extrapolate the rest rate 1e-4 below the table (0.1) is refused up front, with
  // the way out in the message (exit code 2).
  std::ofstream(dir + "/fast.prm") << "subsection Material\n  set Model = zhang_rauenzahn\n  set Coefficient law = table\n"
                                      "  set Calibration file = " + dir + "/out/parameters.json\n"
                                      "  set Volume fraction = 0.6\nend\n"
                                      "subsection Loading\n  set Protocol = steady\n  set Shear rate = 1\n"
                                      "  set End time = 1\nend\n";
  EXPECT_EQ(run(std::string(GRAINFLOW_BINARY) + " point " + dir + "/fast.prm -o " + dir + "/fast", out), 2) << out;
  EXPECT_NE(out.find("set Extrapolate = true"), std::string::npos) << out;
}

TEST(CalibrateCommand, MissingRunDirectoryIsAnInputError) {
  const std::string dir = temp_dir("missing");
  std::ofstream(dir + "/c.prm") << "subsection Sweep\n  set Runs = nowhere\nend\n";
  std::string out;
  EXPECT_EQ(run(std::string(GRAINFLOW_BINARY) + " calibrate " + dir + "/c.prm -o " + dir + "/out", out), 2) << out;
  EXPECT_NE(out.find("nowhere"), std::string::npos) << out;
}

TEST(CalibrateCommand, ShortRealDemSweepEndToEnd) {
  // 108 dry spheres at phi = 0.6, gamma_dot = 1: three DEM runs of 6 time units (about a
  // second each), calibrated in both modes and validated on the reversal. The window is
  // given (strain 1 on) and the drift test relaxed: 108 grains are noisy, and this test is
  // about the pipeline, not the physics (the examples are).
  const std::string dir = temp_dir("dem");
  std::ofstream(dir + "/dem.prm") << "subsection Particles\n  set Number = 108\n  set Volume fraction = 0.6\nend\n"
                                     "subsection Shear\n  set Shear rate = 1\n  set Switch time = 4\n  set End time = 6\nend\n"
                                     "subsection Run\n  set Sample interval = 0.02\nend\n";
  std::ofstream(dir + "/cal.prm") << "subsection Sweep\n  set DEM scene = dem.prm\n  set Shear rates = 1\n"
                                     "  set Protocols = steady, cessation, reversal\n  set Jobs = 2\nend\n"
                                     "subsection Fit\n  set Mode = both\n  set Plots = false\n"
                                     "  set Steady start strain = 1\n  set Drift tolerance = 100\nend\n";
  std::string out;
  const std::string cmd = std::string(GRAINFLOW_BINARY) + " calibrate " + dir + "/cal.prm -o " + dir + "/out";
  ASSERT_EQ(run(cmd, out), 0) << out;
  const ParametersFile p = read_parameters_file(dir + "/out/parameters.json");
  ASSERT_EQ(p.points.size(), 1u);
  const auto& q = p.points[0];
  EXPECT_DOUBLE_EQ(q.phi, 0.6);
  EXPECT_DOUBLE_EQ(q.gamma_dot, 1.0);
  // tau_p: a finite tail with a real uncertainty, at most a few strain units at this rate.
  EXPECT_GT(q.tau_p.value, 0.0);
  EXPECT_LT(q.tau_p.value, 5.0);
  EXPECT_GT(q.tau_p.sigma, 0.0);
  EXPECT_LT(q.tau_p.sigma, 0.5 * q.tau_p.value);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(std::isfinite(q.c[i].value) && std::isfinite(q.c[i].sigma)) << i;
  // The model with these c reproduces the DEM steady stress exactly (steady inversion).
  const std::string csv = read(dir + "/out/validation.csv");
  EXPECT_NE(csv.find(",reversal,steady,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",reversal,transient,1,"), std::string::npos) << csv;
  // A restart reuses the three finished runs and gives the same numbers.
  ASSERT_EQ(run(cmd, out), 0) << out;
  EXPECT_NE(out.find("reusing"), std::string::npos) << out;
  const ParametersFile again = read_parameters_file(dir + "/out/parameters.json");
  EXPECT_DOUBLE_EQ(again.points[0].c[1].value, q.c[1].value);
  EXPECT_DOUBLE_EQ(again.points[0].tau_p.value, q.tau_p.value);
}

}  // namespace
}  // namespace grainflow::calibration
