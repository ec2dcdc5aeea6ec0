// Errors on one line first (common/messages.h), naming file and line, the same from every
// command of the executable (scene-level cases: scene_test.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "cli_helpers.h"
#include "common/messages.h"

namespace grainflow::app {
namespace {

TEST(Messages, FirstLineThenIndentedDetailsAndElidedWords) {
  EXPECT_EQ(format_error("grainflow point", "a: b\ndetail one\n\n detail two"), "grainflow point: a: b\n  detail one\n  detail two");
  const std::string f = format_error("grainflow dem", "cannot read " + std::string(5000, 'y'));
  EXPECT_LT(f.size(), 150u) << f;
  EXPECT_EQ(elide("short"), "short");
  EXPECT_EQ(elide(std::string(81, 'z')), std::string(56, 'z') + "... (81 characters)");
}

// The executable: one line first, naming file and line, the same in every command.
TEST(CommandErrors, OneLineNamingFileLineAndKeyInEveryCommand) {
  const std::string dir = ::testing::TempDir() + "/errors_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  struct Case {
    const char* command;
    std::string scene, expected;
  };
  const Case cases[] = {
      {"point", "subsection Material\n  set tau_p = -3\nend\n", "grainflow point: " + dir + "/scene.prm:2: Material/tau_p = -3: must be >= 0"},
      {"flow", "subsection Discretization\n  set Cells = -1\nend\n", "grainflow flow: " + dir + "/scene.prm:2: Discretization/Cells = -1: must be in [0, 1e+06]"},
      // Cells = 0 asks for the cells of the tolerance: without one it is refused at its line.
      {"flow", "subsection Discretization\n  set Cells = 0\nend\n", "grainflow flow: " + dir + "/scene.prm:2: Discretization/Cells = 0 (cells chosen from the tolerance) needs Discretization/Tolerance > 0"},
      {"dem", "subsection Particles\n  set Radius = -1\nend\n", "grainflow dem: " + dir + "/scene.prm:2: Particles/Radius = -1: must be >= 1e-12"},
      {"calibrate", "subsection Fit\n  set Mode = bogus\n", "grainflow calibrate: " + dir + "/scene.prm:1: subsection Fit is not closed by 'end' (is the file complete?)"},
  };
  for (const auto& c : cases) {
    {
      std::ofstream(dir + "/scene.prm") << c.scene;
    }
    std::string err;
    EXPECT_EQ(test::run_grainflow(std::string(c.command) + " " + dir + "/scene.prm -o " + dir + "/out", nullptr, &err), 2) << err;
    EXPECT_EQ(err, c.expected + "\n");
  }
}

TEST(CommandErrors, ModuleChecksAreReportedAtTheLineThatSetTheKey) {
  const std::string dir = ::testing::TempDir() + "/errors_loc_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/scene.prm") << "subsection Loading\n  set Protocol = reversal\n  set Switch time = 5\n  set End time = 2\nend\n";
  std::string err;
  EXPECT_EQ(test::run_grainflow("point " + dir + "/scene.prm -o " + dir + "/out", nullptr, &err), 2);
  EXPECT_EQ(err.rfind("grainflow point: " + dir + "/scene.prm:", 0), 0u) << err;
  EXPECT_NE(err.find("Switch time"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace grainflow::app
