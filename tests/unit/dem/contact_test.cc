// Binary collisions through the engine's contact code against closed forms and the seed
// figures (docs/dem.md, Physics and conventions; seed 000 for the serial law, seed 003 for the parallel law).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/api.h"
#include "dem/contact/theory.h"

using namespace grainflow::dem;

namespace {
ParticlesConfig unit_spheres() {
  ParticlesConfig p;
  p.radius = 1;
  p.mass = 1;
  return p;
}
ContactConfig law(const std::string& name, double e, double mu = 0.0) {
  ContactConfig c;
  c.law = name;
  c.normal_stiffness = 40000;
  c.restitution = e;
  c.friction = mu;
  c.tangential_ratio = 2.0 / 7.0;
  return c;
}
}  // namespace

// Closed form (contact/theory.h): the serial contact ends when the overlap returns to zero,
// after the force has turned attractive. Seed 000: "about 0.0121" and "about 2.45".
TEST(DemSerialContact, TheoryReproducesSeedFigures) {
  const double tau = theory::serial_tau_from_restitution(40000, 0.5, 0.8);
  const auto c = theory::serial_collision(40000, 0.5, tau);
  EXPECT_NEAR(c.restitution, 0.8, 1e-9);
  EXPECT_NEAR(c.contact_time, 0.0121, 0.00005);    // 0.01207: rounds to the seed's 0.0121
  EXPECT_NEAR(tau / c.contact_time, 2.45, 0.01);   // 2.457: rounds to the seed's 2.45
  // The force vanishes before the surfaces part (the dashpot keeps part of the overlap).
  EXPECT_LT(c.force_zero_time, c.contact_time);
  EXPECT_NEAR(c.force_zero_time, 0.011127, 2e-6);  // pi / w_d
}

TEST(DemSerialContact, BinaryCollisionMatchesSeedFigures) {
  CollisionSetup s;
  s.steps_per_contact = 2000;
  const auto r = collide(unit_spheres(), law("serial", 0.8), s);
  // The contact starts and ends within a step (the first Maxwell update takes the overlap
  // gained since touching, the half-step velocity drives the motion): O(w0 dt) = 1.6e-3
  // relative errors at most, ~2e-4 in practice.
  EXPECT_NEAR(r.restitution, 0.8, 5e-4);
  EXPECT_NEAR(r.contact_time / r.theory_contact_time, 1.0, 1e-4);
  EXPECT_NEAR(r.contact_time, 0.0121, 0.00005);
  EXPECT_NEAR(r.tau_f / r.contact_time, 2.45, 0.01);
}

TEST(DemSerialContact, RestitutionIndependentOfImpactSpeedAndElasticLimit) {
  CollisionSetup s;
  s.normal_velocity = 0.05;  // linear law: e and T do not depend on the impact speed
  const auto slow = collide(unit_spheres(), law("serial", 0.8), s);
  EXPECT_NEAR(slow.restitution, 0.8, 5e-4);
  const auto elastic = collide(unit_spheres(), law("serial", 1.0), s);
  EXPECT_NEAR(elastic.restitution, 1.0, 1e-5);
  EXPECT_NEAR(elastic.contact_time, M_PI / std::sqrt(80000.0), 1e-7);
}

TEST(DemParallelContact, BinaryCollisionMatchesTheoryAndSeed003) {
  CollisionSetup s;
  const auto r = collide(unit_spheres(), law("parallel", 0.8), s);
  // The dashpot sees the half-step velocity (as in LAMMPS): an O(zeta w0 dt) = 1e-4 error.
  EXPECT_NEAR(r.restitution, 0.8, 3e-4);
  EXPECT_NEAR(r.contact_time / theory::parallel_contact_time(40000, 0.5, 0.8), 1.0, 1e-4);
  EXPECT_NEAR(r.contact_time, 0.0111, 0.00005);  // 0.011135; seed 003 says 0.011
  EXPECT_TRUE(std::isinf(r.tau_f));
}

// Oblique collisions with e = 1 and K_t/K_n = 2/7 (small tangential speed v_t0 = 0.1 u0, so
// that the line of centres turns by only ~v_t0 t_c / (2a) = 5e-4 rad and the fixed-normal
// analysis holds to a few 1e-3: the tangential spring is turned with the normal, and the
// spins change the contact-point velocity as the line of centres rotates): the tangential oscillation of the
// contact point has the normal frequency (7 K_t / m = K_n / m_red), so |F_t|/F_n stays at
// alpha v_t0/u0 while sticking. Sticking (mu above that ratio): tangential impulse
// -(2/7) m v_t0 and the contact-point tangential velocity reverses. Sliding: -mu J_n with
// J_n = 2 m_red u0, and the tangential velocity drops by 7 |J_t| / m.
TEST(DemFrictionalCollision, StickingImpulseMatchesAnalyticValue) {
  CollisionSetup s;
  s.normal_velocity = 1.0;
  s.tangential_velocity = 0.1;  // |F_t|/F_n = 2/7 * 0.1 = 0.029 < mu = 0.05
  const auto r = collide(unit_spheres(), law("parallel", 1.0, 0.05), s);
  EXPECT_NEAR(r.normal_impulse, 1.0, 1e-4);
  EXPECT_NEAR(r.tangential_impulse / (-2.0 / 7.0 * 0.1), 1.0, 3e-3);
  EXPECT_NEAR(r.tangential_velocity_after / -0.1, 1.0, 3e-3);
}

TEST(DemFrictionalCollision, SlidingImpulseIsCoulombTimesNormalImpulse) {
  CollisionSetup s;
  s.normal_velocity = 1.0;
  s.tangential_velocity = 0.1;  // 0.029 > mu = 0.01: slides throughout
  const auto r = collide(unit_spheres(), law("parallel", 1.0, 0.01), s);
  EXPECT_NEAR(r.normal_impulse, 1.0, 1e-4);
  EXPECT_NEAR(r.tangential_impulse / -0.01, 1.0, 1e-3);
  EXPECT_NEAR(r.tangential_velocity_after / (0.1 - 0.07), 1.0, 3e-3);
}
