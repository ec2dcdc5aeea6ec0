// grainflow map (docs/map.md): the grid keys and their errors, K* set exactly through the
// shear rate, resumed grids keeping finished points, and the rate index on synthetic data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "app/map/map_coefficients.h"
#include "app/map/map_interpolation.h"
#include "app/map/map_plan.h"
#include "app/map/map_table.h"
#include "app/scene.h"
#include "common/io.h"
#include "constitutive/coefficient_laws/table.h"
#include "constitutive/steady_shear.h"
#include "dem/measure/dimensionless.h"

namespace grainflow::map {
namespace {

ParameterValues map_values(const std::vector<std::string>& overrides) {
  app::Scene scene({map_section()});
  scene.load_text("", overrides);
  return scene.section("Map");
}

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    map_plan(map_values(overrides));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Map, GridParsesAndBadKeysAreNamed) {
  const MapPlan p = map_plan(map_values({"Map/Volume fractions=0.40, 0.44, 0.48", "Map/Stiffness numbers=1e2,1e3",
                                         "Map/Friction=0.1", "Map/Restitution=1", "Map/Particles=500"}));
  EXPECT_EQ(p.volume_fractions, (std::vector<double>{0.40, 0.44, 0.48}));
  EXPECT_EQ(p.stiffness_numbers, (std::vector<double>{1e2, 1e3}));
  EXPECT_EQ(p.friction, 0.1);
  EXPECT_EQ(p.restitution, 1.0);
  EXPECT_EQ(p.particles, 500);
  EXPECT_NE(error_of({"Map/Volume fractions=0.5, 0.45"}).find("Map/Volume fractions"), std::string::npos);
  EXPECT_NE(error_of({"Map/Volume fractions=0.5, 0.8"}).find("Map/Volume fractions"), std::string::npos);
  EXPECT_NE(error_of({"Map/Stiffness numbers="}).find("Map/Stiffness numbers"), std::string::npos);
  EXPECT_NE(error_of({"Map/Stiffness numbers=1e3, 1e3"}).find("Map/Stiffness numbers"), std::string::npos);
  EXPECT_NE(error_of({"Map/Strain=1", "Map/Sample strain=0.1"}).find("Map/Sample strain"), std::string::npos);
  // Keys the section does not have, and values outside a key's bounds, are the scene's errors.
  try {
    map_values({"Map/Stiffnes numbers=1e2"});
    ADD_FAILURE() << "misspelt key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Stiffnes numbers"), std::string::npos) << e.what();
  }
  try {
    map_values({"Map/Restitution=1.5"});
    ADD_FAILURE() << "restitution 1.5 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Restitution"), std::string::npos) << e.what();
  }
}

#ifdef GRAINFLOW_CALIBRATION_HAS_DEM
TEST(Map, ShearRateGivesTheStiffnessNumberTheDemReports) {
  dem::SceneConfig s;
  s.particles.radius = 0.7, s.particles.mass = 2.3, s.contact.normal_stiffness = 1234;
  for (double k : {1e2, 3e4, 1e7}) {
    const double g = shear_rate_for(s, k);
    const double a = s.particles.radius;
    const double rho = s.particles.mass / (4.0 / 3.0 * M_PI * a * a * a);
    const auto dim = dem::dimensionless_groups({g, s.contact.normal_stiffness, s.particles.mass, rho, 2 * a, 0, -1, 1, 0});
    // The DEM's own K* of that rate: equal up to a few roundings.
    EXPECT_NEAR(dim["K_star"].get<double>() / k, 1.0, 1e-13) << k;
  }
}

TEST(Map, ResumedGridKeepsFinishedPoints) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("grainflow_map_" + std::to_string(getpid()))).string();
  std::filesystem::remove_all(dir);
  MapPlan plan = map_plan(map_values({"Map/Volume fractions=0.5, 0.55", "Map/Stiffness numbers=1e2",
                                      "Map/Particles=108", "Map/Strain=0.4", "Map/Sample strain=0.02",
                                      // Two runs at once, one thread each: no thread barriers on a loaded machine.
                                      "Map/Jobs=2"}));
  const dem::SceneConfig base;
  const auto runs = run_map(base, plan, dir, false);
  ASSERT_EQ(runs.size(), 2u);
  const std::string kept = read_text_file(runs[0] + "/summary.json");
  const auto kept_time = std::filesystem::last_write_time(runs[0] + "/summary.json");
  std::filesystem::remove(runs[1] + "/summary.json");  // as if interrupted before the second point finished
  const auto again = run_map(base, plan, dir, false);
  EXPECT_EQ(again, runs);
  EXPECT_EQ(std::filesystem::last_write_time(runs[0] + "/summary.json"), kept_time) << "finished point was rerun";
  EXPECT_EQ(read_text_file(runs[0] + "/summary.json"), kept);
  ASSERT_TRUE(std::filesystem::exists(runs[1] + "/summary.json")) << "missing point was not run";
  const MapPoint p = read_map_point(runs[1]);
  EXPECT_EQ(p.C, 0.55);
  EXPECT_NEAR(p.K_star / 1e2, 1.0, 1e-12);
  EXPECT_TRUE(std::isfinite(p.Z.value) && std::isfinite(p.tau_star.value) && std::isfinite(p.m_prime.value));
  // A changed material is a different run: the point is redone, not reused.
  plan.friction = 0.3;
  run_map(base, plan, dir, false);
  EXPECT_NE(read_text_file(runs[0] + "/summary.json"), kept);
  std::filesystem::remove_all(dir);
}
#endif

MapPoint point(double c, double k, double tau, double se) {
  MapPoint p;
  p.C = c, p.K_star = k, p.tau_star = {tau, se};
  return p;
}

TEST(Map, RateIndexHasTheGasAndSolidLimits) {
  // Row C = 0.4: tau* independent of K* (Bagnold, gas-like): c = 1. Row C = 0.6: tau* ~ K*
  // (rate-independent stress, solid-like): c = 0. Row C = 0.5: tau* ~ K*^0.3: c = 0.7.
  // Shuffled and interleaved: rows are found by C and ordered by K*.
  std::vector<MapPoint> pts;
  for (double k : {1e6, 1e2, 1e4, 1e3, 1e5}) {
    pts.push_back(point(0.6, k, 0.02 * k, 0.0));
    pts.push_back(point(0.4, k, 7.0, 0.07));
    pts.push_back(point(0.5, k, 3 * std::pow(k, 0.3), 0.0));
  }
  pts.push_back(point(0.7, 1e3, 5.0, 0.1));  // a single K*: no slope
  rate_indices(pts);
  for (const auto& p : pts) {
    // Exact power laws: central and one-sided differences agree to rounding (1e-12 is a
    // thousand times the rounding of the logarithms).
    if (p.C == 0.4) { EXPECT_NEAR(p.rate_index.value, 1.0, 1e-12) << p.K_star; }
    if (p.C == 0.5) { EXPECT_NEAR(p.rate_index.value, 0.7, 1e-12) << p.K_star; }
    if (p.C == 0.6) { EXPECT_NEAR(p.rate_index.value, 0.0, 1e-12) << p.K_star; }
    if (p.C == 0.7) { EXPECT_TRUE(std::isnan(p.rate_index.value)); }
    // se: two independent 1 % errors over a span of ln 100 (central) or ln 10 (ends).
    if (p.C == 0.4) {
      const bool end = p.K_star == 1e2 || p.K_star == 1e6;
      EXPECT_NEAR(p.rate_index.se, std::sqrt(2.0) * 0.01 / std::log(end ? 10.0 : 100.0), 1e-12) << p.K_star;
    }
  }
}

TEST(Map, RateIndexFollowsALocalSlope) {
  // A crossover from gas-like (slope 0) to solid-like (slope 1) at K* = 1e4: the points
  // whose neighbours lie on one branch see that branch's index; the kink sees the mean.
  std::vector<MapPoint> pts;
  for (double k : {1e2, 1e3, 1e4, 1e5, 1e6}) pts.push_back(point(0.58, k, k <= 1e4 ? 10.0 : 10.0 * k / 1e4, 0.1));
  rate_indices(pts);
  EXPECT_NEAR(pts[0].rate_index.value, 1.0, 1e-12);
  EXPECT_NEAR(pts[1].rate_index.value, 1.0, 1e-12);
  EXPECT_NEAR(pts[2].rate_index.value, 0.5, 1e-12);
  EXPECT_NEAR(pts[3].rate_index.value, 0.0, 1e-12);
  EXPECT_NEAR(pts[4].rate_index.value, 0.0, 1e-12);
}

std::vector<MapPoint> stress_grid() {
  // A 2 x 3 grid of made-up steady stresses (tension positive, sigma_xy > 0 as the DEM gives
  // it) with at most 10 significant digits, so that map.csv (12 digits) holds them exactly.
  std::vector<MapPoint> pts;
  int k = 0;
  for (double g : {0.457646, 1.4472, 4.57646})
    for (double c : {0.58, 0.62}) {
      MapPoint p;
      p.C = c, p.gamma_dot = g, p.K_star = 1e4 * 1.4472 * 1.4472 / (g * g), p.seeds = 1;
      p.sigma_xx = {-300.0 - 17 * k, 5.0};
      p.sigma_yy = {-310.5 - 11 * k, 4.0};
      p.sigma_zz = {-250.25 - 13 * k, 3.0};
      p.sigma_xy = {120.125 + 7 * k, 2.0};
      p.tau_p_gamma_dot = {0.3 + 0.01 * k, 0.003};
      pts.push_back(p);
      ++k;
    }
  return pts;
}

TEST(Map, CoefficientTableGivesBackTheSteadyStressOfEveryGridPoint) {
  const std::string dir = (std::filesystem::temp_directory_path() / "grainflow_map_table").string();
  std::filesystem::create_directories(dir);
  const std::vector<MapPoint> input = stress_grid();
  write_map_table(input, dir + "/map.csv");
  const constitutive::TableLaw law(map_parameters(read_map_table(dir + "/map.csv"), "map.csv"), false, "map.csv");
  for (const MapPoint& p : input) {
    const auto s = constitutive::steady_shear_stress(law.evaluate(p.C, p.gamma_dot), p.gamma_dot);
    // The inversion is exact algebra: only rounding remains (1e-9 relative is 1e6 times it).
    EXPECT_NEAR(s.sxx, p.sigma_xx.value, 1e-9 * std::abs(p.sigma_xx.value)) << p.C << " " << p.gamma_dot;
    EXPECT_NEAR(s.syy, p.sigma_yy.value, 1e-9 * std::abs(p.sigma_yy.value)) << p.C << " " << p.gamma_dot;
    EXPECT_NEAR(s.szz, p.sigma_zz.value, 1e-9 * std::abs(p.sigma_zz.value)) << p.C << " " << p.gamma_dot;
    EXPECT_NEAR(s.sxy, p.sigma_xy.value, 1e-9 * std::abs(p.sigma_xy.value)) << p.C << " " << p.gamma_dot;
  }
  // Outside the grid the law refuses, naming the variable and the range.
  try {
    law.evaluate(0.64, 1.4472);
    ADD_FAILURE() << "no error outside the grid";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phi = 0.64 is outside the calibrated range [0.58, 0.62]"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Map, CoefficientTableNamesAGridPointWithoutTauP) {
  std::vector<MapPoint> pts = stress_grid();
  pts[3].tau_p_gamma_dot = {};
  try {
    map_parameters(pts, "map.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("C = 0.62, K* = 10000 has no tau_p"), std::string::npos) << e.what();
  }
}


std::vector<MapPoint> power_law_grid() {
  // Steady stresses that are a power law in gamma_dot and exponential in C (every component
  // the same factor, tau_p gamma_dot fixed): each coefficient is then a power law in gamma_dot
  // and exponential in C, which the table law follows exactly (table_interpolation.h). 2 %
  // standard errors, as 8 seeds give near the transition (examples/map/README.md).
  std::vector<MapPoint> pts;
  for (double g : {0.5, 1.0, 2.0, 4.0})
    for (double c : {0.57, 0.58, 0.59, 0.60}) {
      const double f = std::exp(50 * (c - 0.58)) * std::pow(g, 0.6);
      MapPoint p;
      p.C = c, p.gamma_dot = g, p.K_star = 1e4 / (g * g), p.seeds = 8;
      p.sigma_xx = {-300.0 * f, 6.0 * f};
      p.sigma_yy = {-310.0 * f, 6.2 * f};
      p.sigma_zz = {-250.0 * f, 5.0 * f};
      p.sigma_xy = {120.0 * f, 2.4 * f};
      p.p_star = {286.6 * f / (g * g), 5.7 * f / (g * g)};  // p / (rho D^2 g^2) with rho D^2 = 1
      p.tau_p_gamma_dot = {0.35, 0.003};
      pts.push_back(p);
    }
  return pts;
}

TEST(Map, LeaveOneOutIsExactOnTheTablesOwnFormAndFindsABump) {
  std::vector<MapPoint> grid = power_law_grid();
  const auto smooth = leave_one_out(grid);
  // 2 interior rates x 4 C ("rate") + 2 interior C x 4 rates ("phi").
  ASSERT_EQ(smooth.size(), 16u);
  for (const auto& r : smooth) {
    // Exact but for rounding through the inversion and the logarithms.
    EXPECT_NEAR(r.table_sxy.value / r.dem_sxy.value, 1, 1e-9) << r.kind << " " << r.C << " " << r.gamma_dot;
    EXPECT_NEAR(r.table_p.value / r.dem_p.value, 1, 1e-9) << r.kind << " " << r.C << " " << r.gamma_dot;
    // The table inherits about the nodes' 2 % (a cubic's weights: between 0.5 and 1.5 of it).
    EXPECT_GT(r.table_sxy.se / r.table_sxy.value, 0.01);
    EXPECT_LT(r.table_sxy.se / r.table_sxy.value, 0.03);
  }
  // One interior node 10 % high (all components): left out, the rest predicts the unbumped
  // value exactly, so its figure is 1/1.1 - 1 = -9.1 %, the largest |z| of the grid.
  const std::size_t bumped = 5;  // C = 0.58, gamma_dot = 1
  for (Measured MapPoint::*q : {&MapPoint::sigma_xx, &MapPoint::sigma_yy, &MapPoint::sigma_zz, &MapPoint::sigma_xy})
    (grid[bumped].*q).value *= 1.1;
  grid[bumped].p_star.value *= 1.1;
  const auto loo = leave_one_out(grid);
  double zmax = 0;
  const TableComparison* worst = nullptr;
  for (const auto& r : loo)
    if (std::abs(r.z_sxy()) > zmax) zmax = std::abs(r.z_sxy()), worst = &r;
  ASSERT_NE(worst, nullptr);
  EXPECT_EQ(worst->C, 0.58);
  EXPECT_EQ(worst->gamma_dot, 1.0);
  EXPECT_NEAR(worst->table_sxy.value / worst->dem_sxy.value - 1, 1 / 1.1 - 1, 1e-9);
  EXPECT_GT(zmax, 2);
  const auto checks = interpolation_checks(loo);
  ASSERT_EQ(checks.size(), loo.size());
  EXPECT_NE(interpolation_summary(loo).find("largest |z|"), std::string::npos);
}

TEST(Map, HeldOutStateOnTheFunctionHasZAboutZeroAndOutsideIsTheLawsError) {
  const std::vector<MapPoint> grid = power_law_grid();
  MapPoint h = grid[5];  // C = 0.58, gamma_dot = 1, moved to C = 0.585, gamma_dot = sqrt(2)
  const double f = std::exp(50 * 0.005) * std::pow(std::sqrt(2.0), 0.6);
  h.C = 0.585, h.gamma_dot = std::sqrt(2.0);
  for (Measured MapPoint::*q : {&MapPoint::sigma_xx, &MapPoint::sigma_yy, &MapPoint::sigma_zz, &MapPoint::sigma_xy})
    (h.*q).value *= f, (h.*q).se *= f;
  h.p_star.value *= f / 2, h.p_star.se *= f / 2;
  const TableComparison c = compare_with_table(grid, h, "held-out");
  EXPECT_NEAR(c.z_sxy(), 0, 1e-6);
  EXPECT_NEAR(c.z_p(), 0, 1e-6);
  h.C = 0.61;
  EXPECT_THROW(compare_with_table(grid, h, "held-out"), InputError);
}

}  // namespace
}  // namespace grainflow::map
