// Transient refinement (Discretization/Transient refinement, docs/flow.md): the transfer of
// Gauss-point data between meshes (fem/common/gauss_transfer.h), the zeros of gamma_dot and
// the refinement rule (fem/common/transient_refinement.h), and a run whose mesh follows them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "fem/common/gauss_transfer.h"
#include "fem/common/transient_refinement.h"
#include "fem_test_support.h"

namespace grainflow::fem::testing {
namespace {

// The 4-point Gauss rule on [0, 1] (Q3's quadrature).
GaussLayout gauss4() {
  const double a = std::sqrt(3.0 / 7 - 2.0 / 7 * std::sqrt(6.0 / 5)), b = std::sqrt(3.0 / 7 + 2.0 / 7 * std::sqrt(6.0 / 5));
  const double wa = (18 + std::sqrt(30.0)) / 36, wb = (18 - std::sqrt(30.0)) / 36;
  GaussLayout g;
  g.points = {0.5 - 0.5 * b, 0.5 - 0.5 * a, 0.5 + 0.5 * a, 0.5 + 0.5 * b};
  g.weights = {0.5 * wb, 0.5 * wa, 0.5 * wa, 0.5 * wb};
  return g;
}

// Cells [v_i, v_{i+1}] in the layout of transfer_gauss_values.
std::vector<double> cells(const std::vector<double>& v) {
  std::vector<double> c;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) c.insert(c.end(), {v[i], v[i + 1]});
  return c;
}

// f at the Gauss points of the cells, two components (f and 2 f + 1).
std::vector<double> sample(const std::vector<double>& c, const GaussLayout& g, const std::function<double(double)>& f) {
  std::vector<double> v;
  for (std::size_t i = 0; i < c.size() / 2; ++i)
    for (const double xi : g.points) {
      const double x = c[2 * i] + (c[2 * i + 1] - c[2 * i]) * xi;
      v.insert(v.end(), {f(x), 2 * f(x) + 1});
    }
  return v;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::abs(a[i] - b[i]));
  return e;
}

// Data that is a cubic (the polynomial of Q3's four Gauss points) moves exactly onto refined
// cells, onto coarsened ones (the least-squares fit through the children's eight values), and
// onto cells in another order; a quartic does not (the test can fail). 1e-13: round-off of
// values of order 1.
TEST(GaussTransfer, ExactForPolynomialsOfTheElementDegree) {
  const GaussLayout g = gauss4();
  auto cubic = [](double x) { return 1 - 2 * x + 3 * x * x - 4 * x * x * x; };
  const auto coarse = cells({0, 0.3, 1}), fine = cells({0, 0.15, 0.3, 0.65, 0.825, 1});
  std::vector<double> reversed = {0.825, 1, 0.65, 0.825, 0.3, 0.65, 0.15, 0.3, 0, 0.15};
  EXPECT_LT(max_difference(transfer_gauss_values(coarse, fine, g, 2, sample(coarse, g, cubic)), sample(fine, g, cubic)),
            1e-13);
  EXPECT_LT(max_difference(transfer_gauss_values(fine, coarse, g, 2, sample(fine, g, cubic)), sample(coarse, g, cubic)),
            1e-13);
  EXPECT_LT(max_difference(transfer_gauss_values(coarse, reversed, g, 2, sample(coarse, g, cubic)),
                           sample(reversed, g, cubic)),
            1e-13);
  auto quartic = [](double x) { return x * x * x * x; };
  EXPECT_GT(max_difference(transfer_gauss_values(coarse, fine, g, 2, sample(coarse, g, quartic)),
                           sample(fine, g, quartic)),
            1e-4);
}

// Refine then coarsen returns the data exactly (the children's values lie on the parent's
// cubic, whose least-squares fit is itself); coarsen then refine of smooth data loses
// O(h^(p+1)) = O(h^4): the error falls 16-fold per halving (measured orders 3.9-4.0; bound 3.7).
TEST(GaussTransfer, RoundTripsLoseOnlyTheOrderOfTheElement) {
  const GaussLayout g = gauss4();
  auto f = [](double x) { return std::sin(3 * x) + std::exp(x); };
  double previous = 0;
  for (const int n : {4, 8, 16, 32}) {
    std::vector<double> v_coarse, v_fine;
    for (int i = 0; i <= n; ++i) v_coarse.push_back(double(i) / n);
    for (int i = 0; i <= 2 * n; ++i) v_fine.push_back(0.5 * i / n);
    const auto coarse = cells(v_coarse), fine = cells(v_fine);
    const auto data = sample(coarse, g, f);
    const auto back = transfer_gauss_values(fine, coarse, g, 2, transfer_gauss_values(coarse, fine, g, 2, data));
    EXPECT_LT(max_difference(back, data), 1e-13);
    const auto fine_data = sample(fine, g, f);
    const double e =
        max_difference(transfer_gauss_values(coarse, fine, g, 2, transfer_gauss_values(fine, coarse, g, 2, fine_data)),
                       fine_data);
    if (previous > 0) {
      std::printf("coarsen + refine, %d -> %d cells: error %.2e, order %.2f\n", 2 * n, n, e, std::log2(previous / e));
      EXPECT_GT(std::log2(previous / e), 3.7);
    }
    previous = e;
  }
}

// A linear gamma_dot crossing zero is located exactly, with its slope and the stress there.
TEST(TransientRefinement, ZerosOfTheShearRateAndTheCellsAroundThem) {
  const auto zeros = shear_rate_zeros({0.1, 0.2, 0.3, 0.4}, {-0.2, -0.1, 0.0 + 1e-300, 0.1}, {1, 1, 1, 1});
  ASSERT_EQ(zeros.size(), 1u);
  EXPECT_NEAR(zeros[0].x, 0.3, 1e-12);
  EXPECT_NEAR(zeros[0].slope, 1.0, 1e-12);
  KinkRefinementRule rule;
  rule.tolerance = 1e-4;
  const ShearRateZero z{0.5, 1.0, 1.0};
  const double size = rule.kink_cell_size(z);
  EXPECT_NEAR(size, 1e-2, 1e-12);  // gap (tolerance / strength)^(1/2)
  EXPECT_TRUE(rule.refine(0.45, 0.5 + 1.5 * size, {z}));
  EXPECT_FALSE(rule.refine(0.5 + 2 * size, 0.5 + 3 * size, {z}));  // farther than its size
  EXPECT_FALSE(rule.refine(0.5, 0.5 + 0.9 * size, {z}));           // small enough
  // Hysteresis: the parent of a cell just refined (size 1.5 s -> 0.75 s) is not joined again.
  EXPECT_FALSE(rule.may_coarsen(0.5, 0.5 + 1.5 * size, {z}));
  EXPECT_TRUE(rule.may_coarsen(0.5 + 4 * size, 0.5 + 5 * size, {z}));
  // A zero where the structural stress is negligible needs nothing.
  EXPECT_FALSE(rule.refine(0.0, 1.0, {{0.5, 1e6, 1e-3}}));
}

// The dense law stopped from its steady planar shear: after the cessation the elastic recoil
// reverses the shear and zeros of gamma_dot run through the gap. With transient refinement the
// mesh follows them (remeshes, more cells than the scene's) while the run stays on the
// fixed-mesh solution to the tolerance's size (measured 2.4e-6 of the peak at Tolerance 1e-4;
// bound 3e-3) and the changes of the mesh add nothing to the momentum imbalance of the
// bookkeeping (trapezoid over steps up to 0.125: 5.6e-5 with and without; bound 1e-5 of the
// impulse for the difference).
TEST(TransientRefinement, MeshFollowsTheZerosAfterACessationAndKeepsTheBalances) {
  Overrides o = {{"Material/Coefficient law", "dense"}, {"Material/c1", "0"},       {"Material/c2", "2"},
                 {"Material/c3", "0"},                  {"Material/c4", "2"},       {"Material/kappa", "1"},
                 {"Material/tau_f", "inf"},             {"Material/gamma_min", "1e-6"},
                 {"Boundary/Protocol", "cessation"},     {"Boundary/Initial state", "steady"},
                 {"Boundary/Switch time", "0.5"},        {"Boundary/End time", "1.5"},
                 {"Output/Interval", "0.125"},           {"Discretization/Degree", "3"},
                 {"Discretization/Cells", "8"},          {"Discretization/Refinement", "graded"},
                 {"Discretization/Grading", "4"},        {"Discretization/Time step", "0.125"},
                 {"Discretization/Tolerance", "1e-4"}};
  auto fixed_scene = make_scene(o);
  const auto fixed = run_couette(fixed_scene.settings, *fixed_scene.model);
  o["Discretization/Transient refinement"] = "true";
  auto scene = make_scene(o);
  const auto r = run_couette(scene.settings, *scene.model);
  EXPECT_GT(r.stats.remeshes, 0);
  EXPECT_GT(r.stats.max_cells, 8);
  double peak = 0, difference = 0;
  for (const auto& a : fixed.wall)
    for (const auto& b : r.wall)
      if (std::abs(a.t / 0.125 - std::round(a.t / 0.125)) < 1e-9 && std::abs(a.t - b.t) < 1e-9) {
        peak = std::max(peak, std::abs(a.s_upper));
        difference = std::max(difference, std::abs(a.s_upper - b.s_upper));
      }
  // Momentum change minus wall impulse after the cessation's jump.
  auto imbalance = [](const CouetteResult& run, double& impulse) {
    const WallSample *a = nullptr, *b = &run.wall.back();
    for (const auto& w : run.wall)
      if (!a && std::abs(w.t - 0.625) < 1e-9) a = &w;
    impulse = b->wall_impulse - a->wall_impulse;
    return b->momentum - a->momentum - impulse;
  };
  double J = 0, J_fixed = 0;
  const double dP = imbalance(r, J) + J, fixed_imbalance = imbalance(fixed, J_fixed);
  std::printf("transient refinement: %ld remeshes, up to %d cells; against the fixed mesh %.2e of the peak; momentum "
              "%.4e vs impulse %.4e (fixed mesh: imbalance %.1e)\n",
              r.stats.remeshes, r.stats.max_cells, difference / peak, dP, J, fixed_imbalance);
  EXPECT_LT(difference / peak, 3e-3);
  EXPECT_NEAR(dP - J, fixed_imbalance, 1e-5 * std::abs(J));
}

}  // namespace
}  // namespace grainflow::fem::testing
