// Ensembles (Run/Seeds): seeds parsed with errors naming the key, runs x threads never above
// the cores, and the ensemble mean equal to the mean of the seeds' own outputs.
#include <gtest/gtest.h>

#include <fstream>

#include "dem/scene.h"
#include "helpers.h"

using namespace grainflow;
using namespace grainflow::dem;

TEST(DemEnsemble, SeedsRangeAndList) {
  EXPECT_EQ(parse_seeds("1..4"), (std::vector<unsigned long>{1, 2, 3, 4}));
  EXPECT_EQ(parse_seeds(" 3, 7 ,9"), (std::vector<unsigned long>{3, 7, 9}));
  EXPECT_TRUE(parse_seeds("").empty());
  for (const char* bad : {"4..1", "1, x", "1, 1", "-2", "1..", "1.5"}) {
    try {
      parse_seeds(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("Run/Seeds"), std::string::npos) << e.what();
    }
  }
}

TEST(DemEnsemble, RunsTimesThreadsFillTheCoresWithoutOversubscribing) {
  for (int cores : {1, 2, 8, 64})
    for (int runs : {1, 2, 3, 12, 100})
      for (int threads : {0, 1, 2, 4}) {
        const auto p = plan_threads(runs, threads, cores);
        EXPECT_GE(p.concurrent, 1);
        EXPECT_LE(p.concurrent, runs);
        if (threads == 0) {
          EXPECT_LE(p.concurrent * p.threads, cores) << cores << " " << runs;
          // Filled: at least as many threads busy as there are runs or cores.
          EXPECT_GE(p.concurrent * p.threads, std::min(runs, cores)) << cores << " " << runs;
        } else {
          EXPECT_EQ(p.threads, threads);
          if (threads <= cores) {
            EXPECT_LE(p.concurrent * p.threads, cores);
          }
        }
      }
  EXPECT_EQ(plan_threads(12, 0, 2).concurrent, 2);
  EXPECT_EQ(plan_threads(12, 0, 2).threads, 1);
  EXPECT_EQ(plan_threads(1, 0, 2).threads, 2);
  EXPECT_EQ(plan_threads(3, 0, 8).threads, 2);
}

TEST(DemEnsemble, MeanIsTheMeanOfTheSeeds) {
  auto sc = dem_test::small_scene(108, 0.6, 0.5, 0.4);
  sc.run.statistics = {"stress"};
  const std::string dir = dem_test::temp_dir("ensemble");
  RunOptions o;
  o.progress = false;
  const auto res = run_ensemble(sc, {1, 2, 5}, dir, o);
  ASSERT_EQ(res.dirs.size(), 3u);
  auto last_sxy = [](const std::string& path, std::size_t col) {
    std::ifstream in(path);
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    std::stringstream ls(last);
    std::string c;
    for (std::size_t k = 0; k <= col; ++k) std::getline(ls, c, ',');
    return std::stod(c);
  };
  double mean = 0;
  for (const auto& d : res.dirs) mean += last_sxy(d + "/stress.csv", 5) / 3;  // column sxy
  // ensemble.csv: t, then (value, se) per column: sxy is column 1 + 2 * 4.
  EXPECT_NEAR(last_sxy(dir + "/ensemble.csv", 9), mean, 1e-9 * std::abs(mean) + 1e-12);
  EXPECT_NE(last_sxy(res.dirs[0] + "/stress.csv", 5), last_sxy(res.dirs[1] + "/stress.csv", 5));
  EXPECT_GT(last_sxy(dir + "/ensemble.csv", 10), 0.0);  // a standard error between different seeds
}
