// What a scene does not need is not computed, and each skip is exact (docs/dem.md, "Skips"):
// with mu = 0 the pair loop runs without the tangential spring and the rotations are not
// integrated; statistics nobody asked for are not measured.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact/force_loop.h"
#include "dem/contact/theory.h"
#include "dem/simulation.h"
#include "helpers.h"

using namespace grainflow::dem;
using dem_test::small_scene;

// With mu = 0 the Coulomb limit is 0, so the tangential force is exactly zero: the loop with
// the tangential spring gives the same forces bit for bit as the loop without it, and zero
// torques (so spins stay zero and skipping their integration is exact too). Checked on a
// sheared dense state with many live contacts; every evaluation of a run being equal, the
// runs are.
TEST(DemSkips, FrictionlessSkipsTangentialSpringAndRotationsExactly) {
  auto sc = small_scene(256, 0.62, 1.0, 0.5);
  sc.contact.friction = 0.0;
  Simulation sim(sc);
  sim.initialise();
  while (sim.step_count() < sim.total_steps()) sim.step();
  ASSERT_GT(sim.contacts().live(), 200u);  // a dense network, not a vacuous check
  const double kn = sc.contact.normal_stiffness;
  contact::KelvinVoigt normal;
  normal.spring.k = kn;
  normal.dashpot.two_zeta_sqrt_k = 2 * theory::parallel_damping_ratio(sc.contact.restitution) * std::sqrt(kn);
  normal.cache(0.5 * sc.particles.mass);
  contact::CoulombSpring tangential;
  tangential.kt = sc.contact.tangential_ratio * kn;
  tangential.mu = 0.0;
  for (bool energy : {false, true}) {
    Particles with = sim.particles(), without = sim.particles();
    ContactStore store_with = sim.contacts(), store_without = sim.contacts();
    auto evaluate = [&](Particles& p, ContactStore& st, bool spring) {
      for (auto& f : p.f) f.setZero();
      for (auto& t : p.torque) t.setZero();
      contact::ForceContext c;
      c.particles = &p;
      c.box = &sim.box();
      c.pairs = &sim.neighbours();
      c.store = &st;
      c.dt = sim.dt();
      c.time = sim.time();
      c.uniform_reduced_mass = 0.5 * sc.particles.mass;
      c.measure = true;
      c.energy = energy;
      if (spring) contact::run_pair_loop(normal, tangential, c);
      else contact::run_pair_loop(normal, contact::NoTangential{}, c);
      return c.sums;
    };
    const auto s_with = evaluate(with, store_with, true), s_without = evaluate(without, store_without, false);
    EXPECT_EQ(with.f, without.f);
    for (const auto& t : with.torque) ASSERT_EQ(t, Vec3::Zero());
    for (int a = 0; a < 9; ++a) EXPECT_EQ(s_with.virial[a], s_without.virial[a]);
    EXPECT_EQ(s_with.contacts, s_without.contacts);
    EXPECT_EQ(s_with.stored_energy, s_without.stored_energy);
    EXPECT_EQ(s_with.dissipated_energy, s_without.dissipated_energy);
    EXPECT_EQ(store_with.active, store_without.active);
  }
}

// The measurements of stress.csv do not depend on which other statistics run with them.
TEST(DemSkips, StatisticsNotAskedForDoNotChangeTheStress) {
  auto all = small_scene(108, 0.6, 0.5, 1.0);
  auto stress_only = all;
  stress_only.run.statistics = {"stress"};
  Simulation a(all), b(stress_only);
  a.initialise();
  b.initialise();
  while (a.step_count() < a.total_steps()) a.step();
  while (b.step_count() < b.total_steps()) b.step();
  ASSERT_EQ(a.rows().size(), b.rows().size());
  ASSERT_EQ(b.columns().size(), 17u);
  for (std::size_t r = 0; r < a.rows().size(); ++r)
    for (std::size_t c = 0; c < 17; ++c) ASSERT_EQ(a.rows()[r][c], b.rows()[r][c]) << "row " << r << " " << b.columns()[c];
  EXPECT_GT(a.rows().back()[14], 0.5);  // contacts in the run
}
