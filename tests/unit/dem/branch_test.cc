// Branches (docs/dem.md, "Branches"): a run started from another run's checkpoint with a
// different protocol after the checkpoint's time is the run that protocol makes from t = 0,
// byte for byte; a parent that is not the same scene is refused with the subsection named.
#include <gtest/gtest.h>

#include <string>

#include "common/parameters.h"
#include "dem/api.h"
#include "dem/scene.h"
#include "helpers.h"

using namespace grainflow::dem;
using dem_test::small_scene;

namespace {
constexpr double kSwitch = 0.7;  // the parent's end and the branches' switch

SceneConfig parent_scene() {
  auto sc = small_scene(108, 0.6, 0.5, kSwitch);
  sc.run.checkpoint_interval = 0.35;  // and the final one at kSwitch, which the branches start from
  return sc;
}

SceneConfig branch_scene(const std::string& protocol, double angle = 180.0) {
  auto sc = parent_scene();
  sc.shear.protocol = protocol;
  sc.shear.switch_time = kSwitch;
  sc.shear.end_time = 1.4;
  sc.shear.rotation_angle = angle;
  return sc;
}

std::string error_of(const SceneConfig& sc, const std::string& parent, const std::string& name) {
  RunOptions o{false, false};
  o.branch_from = parent;
  try {
    run(sc, dem_test::temp_dir(name), o);
  } catch (const grainflow::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// Exact, not statistical: the branch repeats every operation of the straight run (same steps,
// same protocol values at every step time, same rows and age counts carried over), so
// stress.csv, ages.csv and summary.json must be identical to the last byte.
TEST(DemBranch, BranchFromASteadyParentEqualsTheStraightRun) {
  const std::string parent = dem_test::temp_dir("branch_parent");
  run(parent_scene(), parent, RunOptions{false, false});
  struct Case {
    std::string protocol;
    double angle;
  };
  for (const Case& c : {Case{"reversal", 180.0}, Case{"cessation", 180.0}, Case{"rotation", 135.0}}) {
    SCOPED_TRACE(c.protocol);
    const auto sc = branch_scene(c.protocol, c.angle);
    const std::string straight = dem_test::temp_dir("branch_straight_" + c.protocol);
    const std::string branch = dem_test::temp_dir("branch_child_" + c.protocol);
    run(sc, straight, RunOptions{false, false});
    RunOptions o{false, false};
    o.branch_from = parent;
    const auto r = run(sc, branch, o);
    EXPECT_TRUE(r.completed);
    EXPECT_LT(r.steps, long(0.71 / time_step(sc)));  // it really started at the parent's end
    const auto s = dem_test::read_text(straight + "/stress.csv");
    EXPECT_GT(s.size(), 5000u);
    EXPECT_EQ(s, dem_test::read_text(branch + "/stress.csv"));
    EXPECT_EQ(dem_test::read_text(straight + "/ages.csv"), dem_test::read_text(branch + "/ages.csv"));
    EXPECT_EQ(dem_test::read_text(straight + "/summary.json"), dem_test::read_text(branch + "/summary.json"));
  }
}

TEST(DemBranch, AParentOfAnotherSceneOrLaterThanTheSwitchIsRefused) {
  const std::string parent = dem_test::temp_dir("branch_parent_refused");
  run(parent_scene(), parent, RunOptions{false, false});

  auto seed = branch_scene("reversal");
  seed.run.seed = 2;
  EXPECT_NE(error_of(seed, parent, "branch_seed").find("subsection Run"), std::string::npos);

  auto friction = branch_scene("reversal");
  friction.contact.friction = 0.5;
  EXPECT_NE(error_of(friction, parent, "branch_friction").find("subsection Contact"), std::string::npos);

  // The branch would have switched before the parent's end: not the same history.
  auto early = branch_scene("reversal");
  early.shear.switch_time = 0.5;
  early.run.average_start = 0.35, early.run.average_end = 0.7;  // the parent's window, so only the protocol differs
  EXPECT_NE(error_of(early, parent, "branch_early").find("Switch time"), std::string::npos);

  auto rate = branch_scene("reversal");
  rate.shear.shear_rate = 0.4;
  EXPECT_NE(error_of(rate, parent, "branch_rate").find("different shear"), std::string::npos);

  EXPECT_NE(error_of(branch_scene("reversal"), parent + "/nothing", "branch_missing").find("cannot read"), std::string::npos);
}
