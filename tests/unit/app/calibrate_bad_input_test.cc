// Bad input gives clear errors that name the culprit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/calibrate/pipeline.h"
#include "calibration/model_series.h"
#include "calibration/synthetic.h"
#include "common/io.h"

namespace grainflow::calibration {
namespace {

std::string temp_dir(const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / ("grainflow_bad_" + name)).string();
  std::filesystem::remove_all(d);
  make_directories(d);
  return d;
}

CalibrationPoint material(double tau_p) {
  CalibrationPoint p;
  p.phi = 0.6;
  p.gamma_dot = 0.1;
  p.tau_p = {tau_p, 0, "exact"};
  p.tau_f_model = INFINITY;
  const double c[4] = {-0.1, 0.9, 10, 5};
  for (int i = 0; i < 4; ++i) p.c[i] = {c[i], 0, "exact"};
  return p;
}

void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(CalibrationInput, MissingColumnNamesFileAndColumn) {
  const std::string dir = temp_dir("column");
  std::ofstream(dir + "/stress.csv") << "t,gamma_dot,sxx,syy,szz,sxy,sxz,syz,kxx,kyy,kzz,kxz,kyz,Z\n0,0.1,1,1,1,1,0,0,0,0,0,0,0,4\n"
                                        "1,0.1,1,1,1,1,0,0,0,0,0,0,0,4\n";
  std::ofstream(dir + "/summary.json") << R"({"shear_rate": 0.1, "volume_fraction": 0.6})";
  expect_error([&] { read_dem_run(dir, false); }, {dir + "/stress.csv", "'kxy'"});
  // With ages needed, a missing ages.csv is named too.
  std::ofstream(dir + "/stress.csv") << "t,gamma_dot,sxx,syy,szz,sxy,sxz,syz,kxx,kyy,kzz,kxy,kxz,kyz,Z\n"
                                        "0,0.1,1,1,1,1,0,0,0,0,0,0,0,0,4\n1,0.1,1,1,1,1,0,0,0,0,0,0,0,0,4\n";
  EXPECT_NO_THROW(read_dem_run(dir, false));
  expect_error([&] { read_dem_run(dir, true); }, {dir + "/ages.csv"});
  std::ofstream(dir + "/summary.json") << R"({"volume_fraction": 0.6})";
  expect_error([&] { read_dem_run(dir, false); }, {"summary.json", "shear_rate"});
}

TEST(CalibrationInput, RunThatNeverReachedSteadyState) {
  // tau_p = 400 with 100 time units of shear: the start-up is still rising at the end.
  const std::string dir = temp_dir("unsteady");
  SyntheticRun s;
  s.protocol = "steady";
  s.end_time = 100;
  s.noise = 0.01;
  s.tau_p = 400;
  write_synthetic_run(dir + "/run", *point_model(material(400), 0.1), s);
  FitSettings fs;
  fs.mode = "steady";
  expect_error([&] { calibrate_runs(read_runs({dir + "/run"}, fs), fs); }, {dir + "/run", "never reached steady state"});
}

TEST(CalibrationInput, OneShearRateAskedForAPowerLaw) {
  const std::string dir = temp_dir("onerate");
  SyntheticRun s;
  s.protocol = "steady";
  s.end_time = 200;
  s.noise = 0.01;
  write_synthetic_run(dir + "/run", *point_model(material(10), 0.1), s);
  FitSettings fs;
  fs.mode = "steady";
  fs.power_laws = "true";
  expect_error([&] { calibrate_runs(read_runs({dir + "/run"}, fs), fs); }, {"at least two shear rates", "gamma_dot = 0.1"});
  // `auto` calibrates the one state and says why there is no law.
  fs.power_laws = "auto";
  const auto r = calibrate_runs(read_runs({dir + "/run"}, fs), fs);
  EXPECT_TRUE(r.primary().laws.empty());
  ASSERT_FALSE(r.notes.empty());
  // Only a held-out reversal at a state: nothing to fit there.
  s.protocol = "reversal";
  s.switch_time = 100;
  write_synthetic_run(dir + "/rev", *point_model(material(10), 0.1), s);
  expect_error([&] { calibrate_runs(read_runs({dir + "/rev"}, fs), fs); }, {"only reversal runs"});
}

}  // namespace
}  // namespace grainflow::calibration
