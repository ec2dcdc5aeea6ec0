// Conservation laws, Lees-Edwards kinematics, stress symmetry, determinism and restart of
// the sheared box.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "dem/initial_state.h"
#include "dem/scene.h"
#include "dem/simulation.h"
#include "helpers.h"

using namespace grainflow::dem;
using dem_test::small_scene;

namespace {
std::size_t column(const Simulation& s, const std::string& name) {
  const auto& c = s.columns();
  return std::size_t(std::find(c.begin(), c.end(), name) - c.begin());
}
}  // namespace

// Pair forces are equal and opposite: total momentum of a periodic box without shear is
// constant to rounding (relative to sum m |v|).
TEST(DemConservation, MomentumConservedToRounding) {
  auto sc = small_scene(108, 0.65, 0.0, 1.0);
  sc.run.initial_fluctuation = 0.5;
  Simulation sim(sc);
  sim.initialise();
  // Give the box a net drift: it must persist unchanged.
  for (auto& v : sim.particles().v) v += Vec3(0.1, -0.2, 0.3);
  const Vec3 p0 = sim.momentum();
  double scale = 0;
  for (const auto& v : sim.particles().v) scale += v.norm();
  long contacts = 0;
  for (int k = 0; k < 4000; ++k) {
    sim.step();
    contacts += long(sim.contacts().live());
  }
  ASSERT_GT(contacts, 1000);  // the check is not vacuous
  EXPECT_LT((sim.momentum() - p0).norm(), 1e-13 * scale);
}

// Under Lees-Edwards shear the momentum relative to the streaming profile is conserved when
// the y-momentum is zero (d/dt sum m c_x = -gamma_dot sum m v_y), exactly in the discrete step.
TEST(DemConservation, PeculiarMomentumConservedUnderShear) {
  auto sc = small_scene(108, 0.6, 1.0, 1.0);
  Simulation sim(sc);
  sim.initialise();
  const Vec3 p0 = sim.peculiar_momentum();
  double scale = 0;
  for (const auto& v : sim.particles().v) scale += v.norm();
  for (int k = 0; k < 4000; ++k) sim.step();
  EXPECT_GT(std::abs(sim.accumulated_strain()), 0.5);
  EXPECT_LT((sim.peculiar_momentum() - p0).norm(), 1e-12 * scale);
}

// e = 1, mu = 0, no shear: velocity Verlet conserves kinetic + elastic energy up to O(dt^2)
// oscillations with no drift. With dt = t_c/50 the energy of a contact oscillates by
// ~(omega dt)^2/8 ~ 5e-4 of the contact energy; the bound 2e-3 of the total is generous.
TEST(DemConservation, EnergyConservedElasticFrictionless) {
  auto sc = small_scene(108, 0.65, 0.0, 2.0);
  sc.contact.restitution = 1.0;
  sc.contact.friction = 0.0;
  sc.run.initial_fluctuation = 1.0;
  sc.run.sample_interval = 0.01;
  Simulation sim(sc);
  sim.initialise();
  const double e0 = sim.peculiar_kinetic_energy() + sim.rows()[0][column(sim, "E_el")];
  double worst = 0;
  while (sim.step_count() < sim.total_steps()) sim.step();
  for (const auto& r : sim.rows()) worst = std::max(worst, std::abs(r[column(sim, "E_kin")] + r[column(sim, "E_el")] - e0));
  const auto& last = sim.rows().back();
  EXPECT_GT(last[column(sim, "Z")] + sim.rows()[sim.rows().size() / 2][column(sim, "Z")], 0.1);
  EXPECT_LT(worst / e0, 2e-3);
  EXPECT_NEAR(last[column(sim, "D_diss")], 0.0, 1e-15);
}

// With shear, damping and friction: W_shear = Delta(E_kin + E_el) + D. The budget residual is
// an O(dt^2) quadrature error of the shear power; 1 % of the work done is the tolerance.
TEST(DemEnergyBudget, ClosesWithShearDampingAndFriction) {
  for (const std::string law : {"parallel", "serial"}) {
    auto sc = small_scene(108, 0.6, 1.0, 4.0);
    sc.contact.law = law;
    sc.run.threads = 2;
    Simulation sim(sc);
    sim.initialise();
    while (sim.step_count() < sim.total_steps()) sim.step();
    const auto& r = sim.rows().back();
    const double W = r[column(sim, "W_shear")], D = r[column(sim, "D_diss")];
    EXPECT_GT(W, 0) << law;
    EXPECT_GT(D, 0.5 * W) << law;  // most of the work is dissipated
    EXPECT_LT(std::abs(r[column(sim, "E_residual")]), 0.01 * W) << law;
  }
}

// Mean x-velocity in 6 slabs of y, averaged over time, lies on gamma_dot (y - L_y/2), also in
// the slabs next to the Lees-Edwards boundary. Tolerances: the slab means carry the velocity
// fluctuations (~0.1-0.3 gamma_dot d) averaged over ~100 samples x 40 particles.
TEST(DemLeesEdwards, SteadyVelocityProfileLinearAcrossBoundary) {
  auto sc = small_scene(256, 0.6, 1.0, 12.0);
  sc.run.statistics = {"stress"};
  Simulation sim(sc);
  sim.initialise();
  const int nb = 6;
  std::vector<double> sum(nb, 0.0), cnt(nb, 0.0);
  const double Ly = sim.box().L.y(), g = 1.0;
  long k = 0;
  while (sim.step_count() < sim.total_steps()) {
    sim.step();
    if (sim.time() > 4.0 && ++k % 200 == 0)
      for (std::size_t i = 0; i < sim.particles().size(); ++i) {
        const int b = std::min(nb - 1, int(sim.particles().x[i].y() / Ly * nb));
        sum[b] += sim.particles().v[i].x();
        cnt[b] += 1;
      }
  }
  for (int b = 0; b < nb; ++b) {
    const double y = (b + 0.5) * Ly / nb;
    EXPECT_NEAR(sum[b] / cnt[b], g * (y - 0.5 * Ly), 0.04 * g * Ly) << "slab " << b;
  }
  // Slopes: across the interior and across the boundary (top slab to the image of the bottom one).
  const double interior = (sum[nb - 1] / cnt[nb - 1] - sum[0] / cnt[0]) / ((nb - 1) * Ly / nb);
  const double across = (sum[0] / cnt[0] + g * Ly - sum[nb - 1] / cnt[nb - 1]) / (Ly / nb);
  EXPECT_NEAR(interior, g, 0.05 * g);
  EXPECT_NEAR(across, g, 0.25 * g);
}

// The contact stress tensor -(1/V) sum r (x) f is symmetric up to the torques of tangential
// forces, which vanish on average in steady shear: the mean skew part is within 3 standard
// errors of zero and below 3 % of sigma_xy.
TEST(DemStress, ContactStressSymmetricWithinNoiseAndSignsFollowConventions) {
  auto sc = small_scene(256, 0.6, 1.0, 8.0);
  sc.run.sample_interval = 0.02;
  const std::string dir = dem_test::temp_dir("symmetry");
  const auto res = run(sc, dir, RunOptions{false, false});
  const auto j = nlohmann::json::parse(res.summary_json);
  const double sxy = j["steady"]["mean"]["sxy"], skew = j["steady"]["mean"]["sxy_skew"];
  const double se = j["steady"]["stderr"]["sxy_skew"];
  EXPECT_GT(sxy, 0);                               // tension positive, gamma_dot > 0
  EXPECT_LT(double(j["steady"]["mean"]["syy"]), 0);  // compressive normal stress
  EXPECT_GT(double(j["steady"]["mean"]["p"]), 0);
  EXPECT_LT(std::abs(skew), 3 * se + 1e-12);
  EXPECT_LT(std::abs(skew), 0.03 * sxy);
  // Contacts align with the compression axis (-45 degrees for u_x = gamma_dot y).
  const double angle = j["steady"]["mean"]["A_angle"];
  EXPECT_LT(angle, -20);
  EXPECT_GT(angle, -70);
  EXPECT_NEAR(double(j["steady"]["mean"]["Axx"]) + double(j["steady"]["mean"]["Ayy"]) + double(j["steady"]["mean"]["Azz"]), 1.0, 1e-9);
}

TEST(DemDeterminism, SameSeedGivesIdenticalOutput) {
  auto sc = small_scene(108, 0.6, 0.5, 1.0);
  sc.run.threads = 2;
  const std::string a = dem_test::temp_dir("seed_a"), b = dem_test::temp_dir("seed_b"), c = dem_test::temp_dir("seed_c");
  run(sc, a, RunOptions{false, false});
  run(sc, b, RunOptions{false, false});
  sc.run.seed = 2;
  run(sc, c, RunOptions{false, false});
  const auto sa = dem_test::read_text(a + "/stress.csv");
  EXPECT_GT(sa.size(), 1000u);
  EXPECT_EQ(sa, dem_test::read_text(b + "/stress.csv"));
  EXPECT_EQ(dem_test::read_text(a + "/ages.csv"), dem_test::read_text(b + "/ages.csv"));
  EXPECT_NE(sa, dem_test::read_text(c + "/stress.csv"));
}

// A run stopped between checkpoints (no final write, as if killed) and resumed from the
// last checkpoint writes the same bytes as an uninterrupted run.
TEST(DemCheckpoint, RestartEqualsUninterrupted) {
  for (const std::string law : {"parallel", "serial"}) {
    auto sc = small_scene(108, 0.6, 0.5, 1.5);
    sc.contact.law = law;
    sc.shear.protocol = "reversal";
    sc.shear.switch_time = 0.7;
    sc.run.checkpoint_interval = 0.3;
    sc.run.threads = 2;
    const std::string a = dem_test::temp_dir("restart_a_" + law), b = dem_test::temp_dir("restart_b_" + law);
    run(sc, a, RunOptions{false, false});
    RunOptions kill{false, false};
    kill.stop_after_steps = long(0.95 / time_step(sc));  // beyond the checkpoints at 0.3, 0.6, 0.9
    const auto partial = run(sc, b, kill);
    EXPECT_FALSE(partial.completed);
    RunOptions resume{true, false};
    const auto rest = run(sc, b, resume);
    EXPECT_TRUE(rest.completed);
    EXPECT_LT(rest.steps, long(0.61 / time_step(sc)));  // it really resumed (from t = 0.9)
    EXPECT_EQ(dem_test::read_text(a + "/stress.csv"), dem_test::read_text(b + "/stress.csv")) << law;
    EXPECT_EQ(dem_test::read_text(a + "/ages.csv"), dem_test::read_text(b + "/ages.csv")) << law;
  }
}

// A homogeneous rate change: every particle's x-velocity jumps by (g_new - g_old)(y - L_y/2),
// so the peculiar velocities (and the kinetic stress) are unchanged across a reversal.
TEST(DemProtocols, ReversalChangesStreamingProfileHomogeneously) {
  auto sc = small_scene(108, 0.6, 0.5, 1.0);
  sc.shear.protocol = "reversal";
  sc.shear.switch_time = 0.5;
  Simulation sim(sc);
  sim.initialise();
  const auto& p = sim.particles();
  // Indexed by particle id (a rebuild during the step may re-sort the slots).
  std::vector<Vec3> c(p.size()), v_before(p.size());
  while (sim.box().gamma_dot > 0) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      c[p.id[i]] = p.v[i] - Vec3(sim.box().streaming(p.x[i].y()), 0, 0);
      v_before[p.id[i]] = p.v[i];
    }
    sim.step();  // the step that starts at the switch time applies it first
  }
  EXPECT_NEAR(sim.time(), 0.5, 2 * sim.dt());  // the step from the first t >= 0.5
  EXPECT_DOUBLE_EQ(sim.box().gamma_dot, -0.5);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Over one step the peculiar velocity changes only by the forces, O(F dt / m).
    const Vec3 ci = p.v[i] - Vec3(sim.box().streaming(p.x[i].y()), 0, 0);
    worst = std::max(worst, (ci - c[p.id[i]]).norm());
    scale = std::max(scale, c[p.id[i]].norm());
  }
  EXPECT_LT(worst, 0.1 * scale);
  // The profile itself flipped: particles near the walls changed x-velocity by ~ g L_y.
  double jump = 0;
  for (std::size_t i = 0; i < p.size(); ++i) jump = std::max(jump, std::abs(p.v[i].x() - v_before[p.id[i]].x()));
  EXPECT_GT(jump, 0.8 * 0.5 * sim.box().L.y());
}

TEST(DemInitialState, PolydisperseCompressionReachesTargetWithoutLargeOverlaps) {
  auto sc = small_scene(256, 0.6, 0.5, 0.1);
  sc.particles.polydispersity = 0.1;
  Simulation sim(sc);
  sim.initialise();
  const auto& p = sim.particles();
  double vol = 0, dmin = 10, dmax = 0;
  for (double a : p.radius) {
    vol += 4.0 / 3.0 * M_PI * a * a * a;
    dmin = std::min(dmin, 2 * a);
    dmax = std::max(dmax, 2 * a);
  }
  EXPECT_NEAR(vol / sim.box().volume(), 0.6, 1e-9);
  EXPECT_GT(dmax, 2.1);
  EXPECT_LT(dmin, 1.9);
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[i] - p.x[j];
      sim.box().minimum_image(d);
      worst = std::max(worst, (p.radius[i] + p.radius[j] - d.norm()) / (p.radius[i] + p.radius[j]));
    }
  EXPECT_LT(worst, 0.02);  // overlaps below 2 % of the pair diameter
}

// A non-finite state stops the run with a message naming the time step and the particle.
TEST(DemErrors, NonFiniteStateNamesStepAndParticle) {
  auto sc = small_scene(108, 0.6, 0.5, 1.0);
  Simulation sim(sc);
  sim.initialise();
  sim.step();
  sim.particles().v[17].y() = NAN;
  const std::string name = "particle " + std::to_string(sim.particles().id[17]);  // slots may be re-sorted
  try {
    sim.step();
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("time step 2"), std::string::npos) << m;
    EXPECT_NE(m.find(name), std::string::npos) << m;
  }
}
