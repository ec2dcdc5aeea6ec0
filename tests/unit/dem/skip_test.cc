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
      c.visit = contact::whole_list(sim.neighbours(), st);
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

// The contact shell (Run/Contact shell, dem/contact_shell.h) leaves out only pairs that are
// neither touching nor active, which the loop over the whole list skips without touching a
// sum: a run with the shell is the run without it bit for bit, with one thread. A shear
// reversal halfway and a shell narrower than the default (refreshed more often) exercise the
// refresh criterion; the counts show the shell is not the whole list (not a vacuous check).
TEST(DemSkips, ContactShellGivesTheSameRunBitForBit) {
  auto base = small_scene(256, 0.62, 1.0, 0.5);
  base.shear.protocol = "reversal";
  base.shear.switch_time = 0.25;
  base.run.contact_shell = 0.0;
  Simulation whole(base);
  whole.initialise();
  while (whole.step_count() < whole.total_steps()) whole.step();
  for (double width : {0.05, 0.01}) {
    auto sc = base;
    sc.run.contact_shell = width;
    Simulation shell(sc);
    shell.initialise();
    while (shell.step_count() < shell.total_steps()) shell.step();
    ASSERT_TRUE(shell.shell().enabled());
    EXPECT_LT(shell.shell().pairs().size(), shell.neighbours().size() * 3 / 4) << "width " << width;
    EXPECT_GT(shell.shell().refreshes, shell.neighbours().builds) << "width " << width;
    ASSERT_EQ(whole.rows().size(), shell.rows().size());
    for (std::size_t r = 0; r < whole.rows().size(); ++r)
      for (std::size_t c = 0; c < whole.columns().size(); ++c)
        ASSERT_EQ(whole.rows()[r][c], shell.rows()[r][c]) << "width " << width << ", row " << r << " " << whole.columns()[c];
    EXPECT_EQ(whole.contacts().active, shell.contacts().active);
    EXPECT_GT(whole.contacts().live(), 50u);  // after the reversal's collapse: ~80 of 256 grains' contacts
  }
}
