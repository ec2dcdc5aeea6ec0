// Threads (dem/threads.h): a run repeats bit for bit for a given thread count, and thread
// counts differ only by the order of the force sums (round-off).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/simulation.h"
#include "helpers.h"

using namespace grainflow::dem;
using dem_test::small_scene;

namespace {

std::vector<std::vector<double>> rows_after(SceneConfig sc, int threads, long steps) {
  sc.run.threads = threads;
  Simulation sim(sc);
  sim.initialise();
  for (long k = 0; k < steps; ++k) sim.step();
  return sim.rows();
}

// Largest difference of the stress rows relative to the largest |sigma| of the run.
double stress_difference(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  double worst = 0, scale = 0;
  for (std::size_t r = 0; r < a.size(); ++r)
    for (std::size_t c = 2; c < 14; ++c) {
      worst = std::max(worst, std::abs(a[r][c] - b[r][c]));
      scale = std::max(scale, std::abs(a[r][c]));
    }
  return worst / scale;
}

}  // namespace

TEST(DemThreads, SameThreadCountGivesSameBytes) {
  auto sc = small_scene(256, 0.6, 1.0, 1.0);
  sc.run.sample_interval = 0.01;
  const auto a = rows_after(sc, 2, 600), b = rows_after(sc, 2, 600);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a, b);
}

// Thread counts change only the order in which pair forces are summed (per-thread partial
// forces, reduced in thread order), so the rows agree to round-off. A dense sheared packing
// amplifies such differences (chaos) over long runs, so the run is short: 300 steps, over
// which 2 and 3 threads differ from 1 by 5e-16 of the stress (measured, both laws). The
// bounds: 1e-13 at t = 0 (a few ulps of sums over the contacts), 1e-7 after 300 steps.
TEST(DemThreads, ThreadCountsAgreeToRoundOff) {
  for (const std::string law : {"parallel", "serial"}) {
    // A dense, agitated start so that the pair loop sums many contacts from the first steps.
    auto sc = small_scene(256, 0.64, 1.0, 1.0);
    sc.contact.law = law;
    sc.run.sample_interval = 0.01;
    sc.run.initial_fluctuation = 2.0;
    const auto one = rows_after(sc, 1, 300);
    for (int t : {2, 3}) {
      const auto many = rows_after(sc, t, 300);
      ASSERT_EQ(one.size(), many.size());
      EXPECT_LT(stress_difference({one[0]}, {many[0]}), 1e-13) << law << " " << t;
      const double d = stress_difference(one, many);
      EXPECT_LT(d, 1e-7) << law << " " << t;
      std::printf("%s, %d threads: stress difference %.3g (t = 0: %.3g)\n", law.c_str(), t, d,
                  stress_difference({one[0]}, {many[0]}));
      // The contact list at t = 0 is the same: same coordination; and there are contacts.
      EXPECT_EQ(one[0][14], many[0][14]);
      EXPECT_GT(one.back()[14], 0.3) << law;
    }
  }
}
