// Budgets (common/budget.h, app/run_budget.h): an over-budget run stops before it starts
// unless --yes or a raised limit; --dry-run prints the estimate; the estimates follow the
// settings (steps = end time / time step, rows = end time / interval).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "app/run_budget.h"
#include "cli_helpers.h"
#include "common/budget.h"
#include "fem/common/couette_settings.h"

namespace grainflow::app {
namespace {

TEST(Budget, OverALimitThrowsNamingTheLimitUnlessYes) {
  RunEstimate e;
  e.steps = 2e9;
  e.memory_bytes = 1e6;
  e.output_files = 3;
  e.seconds = 10;
  BudgetLimits l;
  std::ostringstream out;
  try {
    check_budget(e, l, false, false, out);
    ADD_FAILURE() << "no error";
  } catch (const InputError& x) {
    const std::string m = x.what();
    EXPECT_EQ(m.rfind("the run would exceed its budget: 2e+09 steps > Budget/Max steps = 1e+09\n", 0), 0u) << m;
    EXPECT_NE(m.find("--yes"), std::string::npos) << m;
  }
  EXPECT_TRUE(check_budget(e, l, true, false, out));
  e.steps = 10;
  EXPECT_TRUE(check_budget(e, l, false, false, out));
  EXPECT_FALSE(check_budget(e, l, false, true, out));  // dry run: estimate, stop
  EXPECT_NE(out.str().find("within the budget"), std::string::npos) << out.str();
  e.seconds = NAN;  // an estimate that means nothing counts as over
  EXPECT_FALSE(exceeded(e, l).empty());
}

TEST(Budget, PointEstimateFollowsTheSettings) {
  // End time 10, interval 0.01: 1000 rows; implicit step 1e-3: 1e4 steps.
  const RunEstimate e = estimate_point(10, 0.01, 1, 1e-3, 3);
  EXPECT_NEAR(e.steps, 1e4 + 1, 1e-9);
  EXPECT_GT(e.memory_bytes, 1000 * 200.0);
  EXPECT_LT(e.memory_bytes, 2e6);
  // Output/Interval = 1e-12 (issue 17: ~100 GB reserved): far over 4 GB.
  EXPECT_GT(estimate_point(10, 1e-12, 0, 0, 3).memory_bytes, 1e15);
}

// An error-controlled flow is estimated from its tolerance, not from Time step: the steps after
// a jump grow like Tolerance^(-1/2) (docs/flow.md, Work-precision: 1035 and 9884 on the dense
// planar reversal at 1e-4 and 1e-6) and Cells = 0 takes the mesh of the tolerance. Before, a
// run at Tolerance 1e-12 was estimated at 342 steps and 38 s.
TEST(Budget, ControlledFlowEstimateFollowsTheTolerance) {
  fem::CouetteSettings s;
  s.boundary.protocol = "reversal";
  s.boundary.switch_time = 1;
  s.boundary.end_time = 3;
  s.boundary.initial_steady = true;
  s.discretization.degree = 3;
  s.discretization.cells_from_tolerance = true;
  s.discretization.time_step = 0.125;
  auto at = [&](double tol) {
    s.discretization.tolerance = tol;
    return estimate_flow(s);
  };
  const RunEstimate loose = at(1e-4), tight = at(1e-6);
  EXPECT_GT(loose.steps, 1035);       // the run's own steps, the companion's on top
  EXPECT_LT(loose.steps, 3 * 1035);
  EXPECT_GT(tight.steps / loose.steps, 5.0);
  EXPECT_LT(tight.steps / loose.steps, 15.0);
  EXPECT_GT(tight.seconds / loose.seconds, tight.steps / loose.steps);  // and more cells
}

TEST(BudgetCommand, OverBudgetRunsStopBeforeTheyStartAndDryRunPrintsTheEstimate) {
  const std::string dir = ::testing::TempDir() + "/budget_" + std::to_string(getpid());
  std::string out, err;
  // point: Output/Interval = 1e-12 would hold ~1e13 samples.
  EXPECT_EQ(test::run_grainflow("point -s Output/Interval=1e-12 -o " + dir, &out, &err), 2) << out;
  EXPECT_EQ(err.rfind("grainflow point: the run would exceed its budget: ", 0), 0u) << err;
  EXPECT_NE(err.find("Budget/Max memory"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/point.csv"));
  // The same with --dry-run: the estimate on stdout, exit 0, nothing written.
  EXPECT_EQ(test::run_grainflow("point -s Output/Interval=1e-12 --dry-run -o " + dir, &out, &err), 0) << out;
  EXPECT_NE(out.find("estimate: "), std::string::npos) << out;
  EXPECT_NE(out.find("over the budget"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/point.csv"));
  // DEM: a stiffness of 1e20 makes Time step = auto tiny: ~1e12 steps.
  EXPECT_EQ(test::run_grainflow("dem -s 'Contact/Normal stiffness=1e20' -o " + dir, &out, &err), 2) << out;
  EXPECT_NE(err.find("Budget/Max steps"), std::string::npos) << err;
  // Flow: Interval = 2.5e-7 over End time 2 would write ~8e6 VTU frames.
  EXPECT_EQ(test::run_grainflow("flow -s Output/Interval=2.5e-7 -o " + dir, &out, &err), 2) << out;
  EXPECT_NE(err.find("Budget/Max output files"), std::string::npos) << err;
  // A raised limit lets a run through: the default point run within a tight time budget.
  EXPECT_EQ(test::run_grainflow("point -s 'Budget/Max time=1e-7' -o " + dir, &out, &err), 2) << err;
  EXPECT_EQ(test::run_grainflow("point -s 'Budget/Max time=1e-7' --yes -o " + dir, &out, &err), 0) << err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/point.csv"));
}

}  // namespace
}  // namespace grainflow::app
