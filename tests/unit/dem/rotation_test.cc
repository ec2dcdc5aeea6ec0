// Rotation of the shear direction in the flow-vorticity plane (docs/dem.md): the engine
// honours Protocol::shear_angle. The protocol here is defined in the test (rate constant,
// direction 0 before the switch and theta after), so the engine is tested on its own.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "dem/simulation.h"
#include "helpers.h"

using namespace grainflow::dem;
using dem_test::small_scene;

namespace {

class TurnAtSwitch : public Protocol {
 public:
  TurnAtSwitch(double rate, double switch_time, double theta) : rate_(rate), ts_(switch_time), theta_(theta) {}
  std::string name() const override { return "turn_at_switch"; }
  double shear_rate(double) const override { return rate_; }
  double shear_angle(double t) const override { return t >= ts_ ? theta_ : 0.0; }
  double switch_time() const override { return ts_; }

 private:
  double rate_, ts_, theta_;
};

std::unique_ptr<Protocol> turn(const SceneConfig& sc, double theta) {
  return std::make_unique<TurnAtSwitch>(sc.shear.shear_rate, sc.shear.switch_time, theta);
}

void run_to_end(Simulation& sim) {
  while (sim.step_count() < sim.total_steps()) sim.step();
}

}  // namespace

// theta = 0: the vector offset, the z parts of the minimum image and of the wrap, and the
// direction terms reduce to the x-only operations bit for bit.
TEST(DemRotation, ZeroAngleGivesTheSteadyRunsBytes) {
  auto sc = small_scene(108, 0.6, 0.5, 1.0);
  sc.shear.switch_time = 0.3;
  Simulation steady(sc), turned(sc, turn(sc, 0.0));
  steady.initialise();
  turned.initialise();
  run_to_end(steady);
  run_to_end(turned);
  ASSERT_GT(steady.rows().size(), 10u);
  EXPECT_EQ(steady.rows(), turned.rows());
}

// theta = pi is the reversal: cos pi = -1 exactly, sin pi = 1.2e-16, so the runs differ by
// a z image velocity of 1e-16 gamma_dot L_y, which the sheared packing amplifies by about a
// decade per ~50 steps (as between thread counts, threads_test.cc): 1e-7 of the stress
// after 0.2 time units (~900 steps) past the switch bounds it. Against that, a run that
// missed the reversal differs at order 1.
TEST(DemRotation, HalfTurnIsTheReversal) {
  auto sc = small_scene(108, 0.6, 0.5, 0.5);
  sc.shear.protocol = "reversal";
  sc.shear.switch_time = 0.3;
  sc.run.sample_interval = 0.01;
  Simulation reversal(sc), turned(sc, turn(sc, M_PI));
  reversal.initialise();
  turned.initialise();
  run_to_end(reversal);
  run_to_end(turned);
  const auto &a = reversal.rows(), &b = turned.rows();
  ASSERT_EQ(a.size(), b.size());
  double worst = 0, scale = 0;
  for (std::size_t r = 0; r < a.size(); ++r)
    for (std::size_t c = 2; c < 14; ++c) {
      worst = std::max(worst, std::abs(a[r][c] - b[r][c]));
      scale = std::max(scale, std::abs(a[r][c]));
    }
  EXPECT_LT(worst, 1e-7 * scale);
  EXPECT_LT(a.back()[1], 0);  // the reversal happened: gamma_dot < 0 in the last row
  EXPECT_GT(b.back()[1], 0);  // the turned run keeps gamma_dot > 0 with theta = pi
}

// After a 90-degree turn the flow is along z: the momentum relative to the streaming
// profile is conserved through the homogeneous turn and the shear, and the mean velocity in
// slabs of y lies on gamma_dot (y - L_y/2) e_z (v_x on zero). Tolerances as the steady
// profile test in engine_test.cc (slab means carry fluctuations ~0.1-0.3 gamma_dot d).
TEST(DemRotation, QuarterTurnShearsAlongZ) {
  auto sc = small_scene(256, 0.6, 1.0, 7.0);
  sc.shear.switch_time = 1.0;
  sc.run.statistics = {"stress"};
  Simulation sim(sc, turn(sc, 0.5 * M_PI));
  sim.initialise();
  const Vec3 p0 = sim.peculiar_momentum();
  double scale = 0;
  for (const auto& v : sim.particles().v) scale += v.norm();
  const int nb = 6;
  std::vector<double> sx(nb, 0.0), sz(nb, 0.0), cnt(nb, 0.0);
  const double Ly = sim.box().L.y(), g = 1.0;
  long k = 0;
  while (sim.step_count() < sim.total_steps()) {
    sim.step();
    if (sim.time() > 3.0 && ++k % 100 == 0)
      for (std::size_t i = 0; i < sim.particles().size(); ++i) {
        const int b = std::min(nb - 1, int(sim.particles().x[i].y() / Ly * nb));
        sx[b] += sim.particles().v[i].x();
        sz[b] += sim.particles().v[i].z();
        cnt[b] += 1;
      }
  }
  EXPECT_NEAR(sim.box().angle, 0.5 * M_PI, 1e-15);
  EXPECT_GT(sim.box().offset_z, 0.0);
  EXPECT_LT((sim.peculiar_momentum() - p0).norm(), 1e-12 * scale);
  for (int b = 0; b < nb; ++b) {
    const double y = (b + 0.5) * Ly / nb;
    EXPECT_NEAR(sz[b] / cnt[b], g * (y - 0.5 * Ly), 0.05 * g * Ly) << "slab " << b;
    EXPECT_NEAR(sx[b] / cnt[b], 0.0, 0.05 * g * Ly) << "slab " << b;
  }
  const double slope = (sz[nb - 1] / cnt[nb - 1] - sz[0] / cnt[0]) / ((nb - 1) * Ly / nb);
  EXPECT_NEAR(slope, g, 0.06 * g);
  // The stress follows the direction: sigma_zy carries the shear, sigma_xy relaxes.
  const auto& last = sim.rows().back();
  EXPECT_GT(std::abs(last[7]), 3 * std::abs(last[5]));  // syz against sxy
}

// A checkpoint taken after the turn holds the direction and the vector offset: the resumed
// run repeats the uninterrupted one bit for bit.
TEST(DemRotation, CheckpointAfterTurnResumesToSameBytes) {
  auto sc = small_scene(108, 0.6, 0.5, 1.0);
  sc.shear.switch_time = 0.3;
  const double theta = 0.75 * M_PI;  // 135 degrees
  Simulation a(sc, turn(sc, theta));
  a.initialise();
  while (a.time() < 0.6) a.step();
  std::stringstream ck;
  a.save(ck);
  run_to_end(a);
  Simulation b(sc, turn(sc, theta));
  b.load(ck);
  EXPECT_NEAR(b.box().angle, theta, 1e-15);
  run_to_end(b);
  EXPECT_EQ(a.rows(), b.rows());
}
