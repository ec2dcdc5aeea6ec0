// The `grainflow flow` command and its files; a run that meets NaN stops with a message
// naming the time and keeps what it wrote.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string l;
  std::getline(in, l);
  return l;
}

int count_lines(const std::string& path) {
  std::ifstream in(path);
  std::string l;
  int n = 0;
  while (std::getline(in, l)) ++n;
  return n;
}

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("grainflow_fem_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

// The example scenes run (shortened) and write the files of the issue with its column names.
TEST(FlowCommand, ExampleScenesWriteWallProfilesAndVtu) {
  const std::string src = GRAINFLOW_SOURCE_DIR;
  struct Case {
    std::string scene, wall_header, profile_header;
  };
  for (const Case& c :
       {Case{"planar_reversal.prm", "t,wall_speed,sxy_bottom,sxy_top,momentum,kinetic_energy",
             "t,y,u,gamma_dot,sxx,syy,szz,sxy"},
        Case{"cylindrical_band.prm",
             "t,wall_speed,srt_inner,srt_outer,torque_inner,torque_outer,angular_momentum,kinetic_energy",
             "t,r,u,gamma_dot,sxx,syy,szz,sxy"}}) {
    const std::string dir = temp_dir(c.scene.substr(0, 6));
    const std::string cmd = std::string(GRAINFLOW_BINARY) + " flow " + src + "/examples/flow/" + c.scene +
                            " -s 'Boundary/End time=2.5' -s 'Output/Profiles at=1,2.5' -s Output/Interval=0.5 -o " +
                            dir + " --quiet > " + dir + ".log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir + ".log");
    EXPECT_EQ(first_line(dir + "/wall.csv"), c.wall_header);
    EXPECT_EQ(count_lines(dir + "/wall.csv"), 1 + 6);  // t = 0, 0.5, ..., 2.5
    EXPECT_EQ(first_line(dir + "/profiles.csv"), c.profile_header);
    EXPECT_GT(count_lines(dir + "/profiles.csv"), 2 * 16);
    EXPECT_TRUE(std::filesystem::exists(dir + "/solution-00005.vtu"));
    EXPECT_NE(read(dir + "/solution.pvd").find("solution-00005.vtu"), std::string::npos);
    EXPECT_NE(read(dir + "/summary.json").find("\"steps\""), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir + "/wall.csv.tmp"));
    std::filesystem::remove_all(dir);
  }
}

TEST(FlowCommand, BadInputIsAnInputError) {
  const std::string dir = temp_dir("bad");
  const std::string base = std::string(GRAINFLOW_BINARY) + " flow -o " + dir + " --quiet ";
  for (const std::string bad : {"-s 'Geometry/Type=spherical'", "-s 'Discretization/Cells=0'",
                                "-s 'Geometry/Type=cylindrical' -s 'Geometry/Outer radius=0.5'",
                                "-s 'Boundary/Protocol=reversal' -s 'Boundary/Switch time=5'"}) {
    const int rc = std::system((base + bad + " > /dev/null 2>&1").c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2) << bad;
  }
  std::filesystem::remove_all(dir);
}

// A body force that turns NaN at t = 0.5: the run stops with a NumericalError naming the time,
// and wall.csv holds the rows up to then (written through a temporary, renamed on close).
TEST(FlowErrors, NonFiniteValuesStopTheRunAndKeepTheFiles) {
  Overrides o = jeffreys_material(1.0, 0.0, 1.0);
  o["Boundary/End time"] = "1";
  o["Output/Interval"] = "0.1";
  o["Output/VTU"] = "false";
  o["Discretization/Time step"] = "0.01";
  auto scene = make_scene(o);
  scene.settings.output.directory = temp_dir("nan");
  ManufacturedTerms terms;
  terms.body_force = [](double, double t) { return t > 0.5 ? NAN : 0.0; };
  try {
    run_couette(scene.settings, *scene.model, terms);
    ADD_FAILURE() << "no error";
  } catch (const constitutive::NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t = 0.5"), std::string::npos) << m;
  }
  const std::string wall = scene.settings.output.directory + "/wall.csv";
  EXPECT_EQ(count_lines(wall), 1 + 6);  // header, t = 0 ... 0.5
  std::filesystem::remove_all(scene.settings.output.directory);
}

// With a Tolerance, wall.csv carries the step and the error estimate (finite, positive after
// t = 0); a tolerance outside [1e-8, 0.1] is an InputError naming the key.
TEST(FlowCommand, ToleranceAddsStepAndErrorEstimateColumns) {
  Overrides o = jeffreys_material(1.0, 0.0, 1.0);
  o["Boundary/End time"] = "0.5";
  o["Output/Interval"] = "0.1";
  o["Output/VTU"] = "false";
  o["Discretization/Tolerance"] = "1e-3";
  auto scene = make_scene(o);
  scene.settings.output.directory = temp_dir("tolerance");
  const auto r = run_couette(scene.settings, *scene.model);
  const std::string wall = scene.settings.output.directory + "/wall.csv";
  EXPECT_EQ(first_line(wall), "t,wall_speed,sxy_bottom,sxy_top,momentum,kinetic_energy,time_step,wall_stress_error_estimate");
  EXPECT_EQ(count_lines(wall), 1 + 6);
  for (const auto& w : r.wall)
    if (w.t > 0) {
      EXPECT_TRUE(std::isfinite(w.error_estimate) && w.error_estimate > 0) << w.t;
      EXPECT_GT(w.time_step, 0) << w.t;
    }
  std::filesystem::remove_all(scene.settings.output.directory);
  for (const char* bad : {"1e-9", "-1", "0.5"}) {
    o["Discretization/Tolerance"] = bad;
    const auto sections = scene_sections(o);
    try {
      parse_couette_settings_from(sections.at("Geometry"), sections.at("Boundary"), sections.at("Material"),
                                  sections.at("Discretization"), sections.at("Integration"), sections.at("Output"));
      ADD_FAILURE() << "no error for Tolerance = " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("Discretization/Tolerance"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace grainflow::fem::testing
