// The LAMMPS mapping as text (dem/lammps/script.h): what is refused and why, the contact law's
// numbers, the data file, and the stops of a run. None of this needs LAMMPS.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "common/parameters.h"
#include "dem/lammps/script.h"
#include "dem/protocols.h"
#include "dem/scene.h"

using namespace grainflow::dem;
using grainflow::InputError;

namespace {
std::string refusal(const SceneConfig& s) {
  try {
    lammps::check_supported(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

SceneConfig lammps_scene() {
  SceneConfig s;
  s.run.statistics = {"stress", "pressure", "fabric"};
  return s;
}

bool has_line(const std::vector<std::string>& cmds, const std::string& line) {
  for (const auto& c : cmds)
    if (c == line) return true;
  return false;
}
}  // namespace

TEST(LammpsScript, TheSeed003SceneIsSupported) { EXPECT_EQ(refusal(lammps_scene()), ""); }

TEST(LammpsScript, RefusalsNameTheKeyAndTheReason) {
  auto s = lammps_scene();
  s.contact.law = "serial";
  EXPECT_NE(refusal(s).find("Contact/Law = serial"), std::string::npos) << refusal(s);
  EXPECT_NE(refusal(s).find("Maxwell"), std::string::npos);
  s = lammps_scene();
  s.particles.polydispersity = 0.1;
  EXPECT_NE(refusal(s).find("Particles/Polydispersity"), std::string::npos);
  EXPECT_NE(refusal(s).find("m_eff"), std::string::npos);
  s = lammps_scene();
  s.shear.protocol = "oscillatory";
  EXPECT_NE(refusal(s).find("Shear/Protocol = oscillatory"), std::string::npos);
  s = lammps_scene();
  s.preparation.protocol = "jammed";
  EXPECT_NE(refusal(s).find("Preparation/Protocol = jammed"), std::string::npos);
  s.contact.friction = 0;  // frictionless jammed = unjammed packing: no springs to hand over
  EXPECT_EQ(refusal(s), "");
  s = lammps_scene();
  s.run.statistics = {"stress", "groups"};
  EXPECT_NE(refusal(s).find("Run/Statistics = groups"), std::string::npos);
  s.run.statistics = {"stress", "energy"};
  EXPECT_NE(refusal(s).find("Run/Statistics = energy"), std::string::npos);
  s.run.statistics = {"stress", "ages"};
  EXPECT_NE(refusal(s).find("Run/Statistics = ages"), std::string::npos);
  s = lammps_scene();
  s.run.checkpoint_interval = 10;
  EXPECT_NE(refusal(s).find("Run/Checkpoint interval"), std::string::npos);
  for (const char* ok : {"steady", "reversal", "cessation"}) {
    s = lammps_scene();
    s.shear.protocol = ok;
    EXPECT_EQ(refusal(s), "") << ok;
  }
}

TEST(LammpsScript, NormalDampingGivesTheSceneRestitution) {
  // gran/hooke/history: F = K_n delta - m_eff gamma_n delta'. The damped oscillator of a pair
  // (m_eff, K_n, c = m_eff gamma_n) rebounds with e = exp(-pi zeta / sqrt(1 - zeta^2)),
  // zeta = c / (2 sqrt(K_n m_eff)): it must give back the scene's Restitution.
  for (double e : {0.5, 0.8, 0.95}) {
    auto s = lammps_scene();
    s.contact.restitution = e;
    const double m_eff = 0.5 * s.particles.mass, gn = lammps::normal_damping(s);
    const double zeta = m_eff * gn / (2 * std::sqrt(s.contact.normal_stiffness * m_eff));
    EXPECT_NEAR(std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), e, 1e-13) << e;
  }
  // The benchmark input's number (benchmarks/dem_vs_lammps.in: 2 zeta sqrt(40000/0.5)).
  const double zeta = -std::log(0.8) / std::sqrt(M_PI * M_PI + std::log(0.8) * std::log(0.8));
  EXPECT_NEAR(lammps::normal_damping(lammps_scene()), 2 * zeta * std::sqrt(40000 / 0.5), 1e-12);
}

TEST(LammpsScript, SetupCommandsCarryTheSceneNumbers) {
  auto s = lammps_scene();
  s.run.skin = 0.25;
  const auto cmds = lammps::setup_commands(s, "start.data", 0.1);
  std::ostringstream pair;
  pair.precision(17);
  pair << "pair_style gran/hooke/history 40000 " << s.contact.tangential_ratio * 40000 << ' '
       << lammps::normal_damping(s) << " 0 0.29999999999999999 0";
  EXPECT_TRUE(has_line(cmds, pair.str())) << pair.str();
  EXPECT_TRUE(has_line(cmds, "neighbor 0.5 bin"));  // 0.25 mean diameters of 2
  EXPECT_TRUE(has_line(cmds, "read_data start.data"));
  EXPECT_TRUE(has_line(cmds, "fix gf_shear all deform 1 xy erate 0.10000000000000001 remap v flip yes"));
  std::ostringstream ts;
  ts.precision(17);
  ts << "timestep " << time_step(s);
  EXPECT_TRUE(has_line(cmds, ts.str()));
  EXPECT_TRUE(has_line(cmds, "comm_modify vel yes"));
  const auto sw = lammps::shear_rate_commands(-0.1);
  ASSERT_EQ(sw.size(), 2u);
  EXPECT_EQ(sw[0], "unfix gf_shear");
  EXPECT_EQ(sw[1], "fix gf_shear all deform 1 xy erate -0.10000000000000001 remap v flip yes");
  // The switch as a command adds dg (y - y_lo - L_y/2): -dg L/2 at y_lo, +dg L/2 at y_lo + L.
  EXPECT_EQ(lammps::velocity_shift_command(-0.2, 0, 10), "velocity all ramp vx 1 -1 y 0 10 sum yes units box");
}

TEST(LammpsScript, DataFileReadsBackExactly) {
  lammps::StartState st;
  st.box = {10.5, 10.5, 10.5};
  st.x = {{0.1, 1.0 / 3, 2.5}, {9.9, 5.0, 7.0 / 3}};
  st.v = {{1e-3, -2e-3, 1.0 / 7}, {0, 0, 0}};
  st.w = {{0.5, 0, -0.25}, {0, 1e-9, 0}};
  st.radius = {1.0, 1.0};
  st.mass = {1.0, 1.0};
  const std::string text = lammps::data_file(st);
  EXPECT_NE(text.find("2 atoms"), std::string::npos);
  EXPECT_NE(text.find("0 10.5 xlo xhi"), std::string::npos);
  EXPECT_NE(text.find("0 0 0 xy xz yz"), std::string::npos);
  std::istringstream in(text.substr(text.find("Atoms # sphere") + 14));
  for (std::size_t i = 0; i < 2; ++i) {
    long id, type;
    double d, rho, x, y, z;
    in >> id >> type >> d >> rho >> x >> y >> z;
    EXPECT_EQ(id, long(i) + 1);
    EXPECT_EQ(d, 2 * st.radius[i]);
    EXPECT_NEAR(rho * 4.0 / 3.0 * M_PI, st.mass[i], 1e-15);
    EXPECT_EQ(x, st.x[i][0]);
    EXPECT_EQ(y, st.x[i][1]);
    EXPECT_EQ(z, st.x[i][2]);
  }
  std::istringstream vin(text.substr(text.find("Velocities") + 10));
  for (std::size_t i = 0; i < 2; ++i) {
    long id;
    double v[3], w[3];
    vin >> id >> v[0] >> v[1] >> v[2] >> w[0] >> w[1] >> w[2];
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(v[a], st.v[i][std::size_t(a)]);
      EXPECT_EQ(w[a], st.w[i][std::size_t(a)]);
    }
  }
}

TEST(LammpsScript, ScheduleStopsAtSamplesChecksAndTheSwitch) {
  auto s = lammps_scene();
  s.shear.protocol = "reversal";
  s.shear.switch_time = 1.0;
  s.shear.end_time = 2.0;
  s.run.sample_interval = 0.1;
  const double dt = 0.003;  // the switch time is no multiple of dt
  const lammps::Schedule plan(s, dt, 7);
  EXPECT_EQ(plan.total_steps(), 667);
  EXPECT_EQ(plan.sample_every(), 33);
  ASSERT_EQ(plan.switches().size(), 1u);
  const long ks = plan.switches()[0];
  // The rate of step k is the protocol's at k dt, as in the embedded engine.
  const auto protocol = make_protocol(shear_values(s.shear));
  EXPECT_EQ(ks, 334);  // first k with k dt >= 1
  for (long k : {0L, ks - 1, ks, plan.total_steps() - 1})
    EXPECT_EQ(plan.rate(k), protocol->shear_rate(double(k) * dt)) << k;
  // Every stop is a sample, a check, the switch or the end, and none is skipped.
  long step = 0, samples = 0;
  bool saw_switch = false;
  while (step < plan.total_steps()) {
    const long next = plan.next_stop(step);
    ASSERT_GT(next, step);
    for (long k = step + 1; k < next; ++k) ASSERT_FALSE(plan.is_sample(k) || plan.is_check(k) || k == ks) << k;
    ASSERT_TRUE(plan.is_sample(next) || plan.is_check(next) || next == ks || next == plan.total_steps());
    saw_switch = saw_switch || next == ks;
    samples += plan.is_sample(next);
    step = next;
  }
  EXPECT_TRUE(saw_switch);
  EXPECT_EQ(samples, 667 / 33);
  s.shear.protocol = "steady";
  EXPECT_TRUE(lammps::Schedule(s, dt, 0).switches().empty());
}
