// Preparation protocols (Preparation/Protocol = unjammed | jammed): the packing the shear
// starts from is at the target volume fraction, at rest, and unjammed or jammed as asked.
// N = 256 (4 n^3 with n = 4): the whole file runs in a few seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <set>

#include <nlohmann/json.hpp>

#include "common/parameters.h"
#include "dem/api.h"
#include "dem/scene.h"
#include "dem/simulation.h"
#include "helpers.h"

using namespace grainflow;
using namespace grainflow::dem;

namespace {

SceneConfig prepared_scene(const std::string& protocol, long n = 256, double end = 0.5) {
  auto s = dem_test::small_scene(n, 0.6, 0.5, end);
  s.preparation.protocol = protocol;
  s.run.statistics = {"stress", "pressure", "fabric", "ages"};
  return s;
}

double column(const Simulation& sim, std::size_t row, const std::string& name) {
  const auto& c = sim.columns();
  const auto k = std::size_t(std::find(c.begin(), c.end(), name) - c.begin());
  EXPECT_LT(k, c.size()) << name;
  return sim.rows().at(row).at(k);
}

double solid_fraction(const Simulation& sim) {
  double v = 0.0;
  for (double a : sim.particles().radius) v += 4.0 / 3.0 * M_PI * a * a * a;
  return v / sim.box().volume();
}

std::string error_of(const SceneConfig& s) {
  try {
    validate(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Frictionless compression to phi = 0.6, below random close packing (~0.64): the packing
// unjams while it relaxes, so it has almost no contacts and no pressure, then the shear
// builds a frictional network with a pressure orders of magnitude above that.
TEST(DemPreparation, UnjammedPackingHasNoNetworkAndNoPressure) {
  auto sc = prepared_scene("unjammed", 256, 6.0);
  Simulation sim(sc);
  sim.initialise();
  // The box is set to the target edge at the end of the compression: exact up to rounding
  // of cbrt and the cube (a few ulp).
  EXPECT_NEAR(solid_fraction(sim), 0.6, 1e-12);
  EXPECT_TRUE(sim.preparation().at_rest);
  EXPECT_DOUBLE_EQ(sim.time(), 0.0);
  const double z0 = column(sim, 0, "Z"), p0 = column(sim, 0, "p");
  // Isostatic frictionless packings have Z = 6 and the jammed protocol gives ~5.5; the rest
  // criterion (1e-20 K_n d^2) leaves at most a few pairs touching with negligible overlap
  // (measured Z(0) = 0.02-0.11 for N = 108-864), so Z < 0.5 (1/12 of isostatic) means no network.
  EXPECT_LT(z0, 0.5);
  EXPECT_DOUBLE_EQ(z0, sim.preparation().z_at_rest);  // the fluctuation changes no contact
  EXPECT_LT(std::abs(sim.preparation().p_at_rest), 1e-4);
  // Steady shear of the same scene: mean pressure over the last third (strain 2 to 3 at
  // gamma_dot = 0.5, past the start-up transient).
  double p_sum = 0.0;
  long count = 0;
  while (sim.step_count() < sim.total_steps()) sim.step();
  for (std::size_t r = 0; r < sim.rows().size(); ++r)
    if (sim.rows()[r][0] >= 4.0) p_sum += column(sim, r, "p"), ++count;
  const double p_steady = p_sum / double(count);
  EXPECT_GT(p_steady, 10.0);
  // p(0) (contact part: dashpot forces of the initial fluctuation only) is at least three
  // orders of magnitude below: measured 5e-4 against ~1e3.
  EXPECT_LT(std::abs(p0), 1e-3 * p_steady) << p0 << " vs " << p_steady;
}

// Compression with the scene's friction (mu = 0.3) jams below random close packing: at
// phi = 0.6 the packing holds a contact network with a finite pressure, at rest.
TEST(DemPreparation, JammedPackingHoldsANetworkUnderPressure) {
  Simulation unjammed(prepared_scene("unjammed"));
  unjammed.initialise();
  Simulation jammed(prepared_scene("jammed"));
  jammed.initialise();
  EXPECT_NEAR(solid_fraction(jammed), 0.6, 1e-12);
  EXPECT_TRUE(jammed.preparation().at_rest);
  const double zj = column(jammed, 0, "Z"), zu = column(unjammed, 0, "Z");
  // Frictional isostaticity is Z = 4 (mu -> inf) to 6 (mu -> 0); measured 5.5-5.8 for
  // N = 108-864 including rattlers. Z > 4 and 3 above the unjammed packing leave room for
  // both the rattlers and the seed-to-seed spread (~0.2).
  EXPECT_GT(zj, 4.0);
  EXPECT_GT(zj, zu + 3.0);
  // Finite pressure in the elastic scale: p d / K_n ~ 1e-2 measured; > 1e-4 is unambiguous
  // (the unjammed packing is at < 1e-8).
  const double pj = jammed.preparation().p_at_rest;
  EXPECT_GT(pj * 2 / 40000.0, 1e-4);
  // The t = 0 row shows the prepared state; the fluctuation's dashpot forces move the
  // pressure by far less than 1 % (they are ~1e-3 in the unjammed packing).
  EXPECT_NEAR(column(jammed, 0, "p"), pj, 0.01 * pj);
  // The fabric of an isotropic compression is isotropic: A = I/3 up to the finite number of
  // contacts (~700 here: deviations ~ 1/sqrt(700) / 3 ~ 0.013; bound 0.1).
  EXPECT_LT(column(jammed, 0, "A_dev"), 0.1);
}

// Same seed: the same bytes; another seed: another packing.
TEST(DemPreparation, DeterministicForASeed) {
  auto sc = prepared_scene("jammed", 108, 0.3);
  const std::string a = dem_test::temp_dir("prep_a"), b = dem_test::temp_dir("prep_b"), c = dem_test::temp_dir("prep_c");
  run(sc, a, RunOptions{false, false, -1, true});
  run(sc, b, RunOptions{false, false, -1, true});
  EXPECT_EQ(dem_test::read_text(a + "/stress.csv"), dem_test::read_text(b + "/stress.csv"));
  EXPECT_EQ(dem_test::read_text(a + "/ages.csv"), dem_test::read_text(b + "/ages.csv"));
  sc.run.seed = 2;
  run(sc, c, RunOptions{false, false, -1, true});
  EXPECT_NE(dem_test::read_text(a + "/stress.csv"), dem_test::read_text(c + "/stress.csv"));
  const auto j = nlohmann::json::parse(dem_test::read_text(a + "/summary.json"));
  ASSERT_TRUE(j.contains("preparation"));
  EXPECT_EQ(j["preparation"]["protocol"], "jammed");
  EXPECT_NEAR(j["preparation"]["volume_fraction"].get<double>(), 0.6, 1e-12);
  EXPECT_GT(j["preparation"]["Z0"].get<double>(), 4.0);
  EXPECT_EQ(j["preparation"]["friction_during_compression"].get<double>(), 0.3);
}

// A run stopped between checkpoints and resumed writes the bytes of an uninterrupted run;
// a checkpoint of one protocol does not resume another; lattice scenes keep their old
// fingerprint (their checkpoints still resume).
TEST(DemPreparation, CheckpointResumeAndFingerprint) {
  auto sc = prepared_scene("unjammed", 108, 0.8);
  sc.run.checkpoint_interval = 0.3;
  const std::string a = dem_test::temp_dir("prep_ck_a"), b = dem_test::temp_dir("prep_ck_b");
  run(sc, a, RunOptions{false, false, -1, true});
  RunOptions kill{false, false, long(0.65 / time_step(sc)), true};  // past the checkpoint at 0.6
  EXPECT_FALSE(run(sc, b, kill).completed);
  const auto rest = run(sc, b, RunOptions{true, false, -1, true});
  EXPECT_TRUE(rest.completed);
  EXPECT_LT(rest.steps, long(0.21 / time_step(sc)));  // it resumed at t = 0.6
  EXPECT_EQ(dem_test::read_text(a + "/stress.csv"), dem_test::read_text(b + "/stress.csv"));
  const auto ja = nlohmann::json::parse(dem_test::read_text(a + "/summary.json"));
  const auto jb = nlohmann::json::parse(dem_test::read_text(b + "/summary.json"));
  EXPECT_EQ(ja["preparation"]["Z_at_rest"], jb["preparation"]["Z_at_rest"]);
  EXPECT_EQ(ja["preparation"]["steps"], jb["preparation"]["steps"]);

  auto other = sc;
  other.preparation.protocol = "jammed";
  EXPECT_THROW(run(other, b, RunOptions{true, false, -1, true}), InputError);
  auto slower = sc;
  slower.preparation.compression_time = 400;
  EXPECT_NE(Simulation(slower).fingerprint(), Simulation(sc).fingerprint());
  auto lattice = sc;
  lattice.preparation.protocol = "lattice";
  EXPECT_EQ(Simulation(lattice).fingerprint().find("lattice"), std::string::npos);
}

TEST(DemPreparation, RejectsBadKeys) {
  auto s = prepared_scene("unjammed");
  EXPECT_EQ(error_of(s), "");
  s.preparation.start_volume_fraction = 0.6;  // not below the target
  auto m = error_of(s);
  EXPECT_NE(m.find("Preparation/Start volume fraction"), std::string::npos) << m;
  s.preparation.start_volume_fraction = 0.3;
  s.preparation.compression_time = 0.5;
  m = error_of(s);
  EXPECT_NE(m.find("Preparation/Compression time"), std::string::npos) << m;
  s.preparation.compression_time = 200;
  s.preparation.relaxation_time = -1;
  m = error_of(s);
  EXPECT_NE(m.find("Preparation/Relaxation time"), std::string::npos) << m;
  s.preparation.relaxation_time = 100;
  s.preparation.kinetic_energy_threshold = -1;
  m = error_of(s);
  EXPECT_NE(m.find("Preparation/Kinetic energy threshold"), std::string::npos) << m;
  s.preparation.kinetic_energy_threshold = 1e-20;
  s.preparation.protocol = "poured";
  m = error_of(s);
  EXPECT_NE(m.find("Preparation/Protocol"), std::string::npos) << m;
  s.preparation.protocol = "jammed";
  s.particles.volume_fraction = 0.66;  // a random packing cannot be compressed past rcp
  m = error_of(s);
  EXPECT_NE(m.find("random close packing"), std::string::npos) << m;
  // The lattice start ignores the preparation keys.
  s.particles.volume_fraction = 0.6;
  s.preparation.protocol = "lattice";
  s.preparation.start_volume_fraction = 0.7;
  EXPECT_EQ(error_of(s), "");
}

// The section is declared with its keys, and parse_scene reads them (a text scene).
TEST(DemPreparation, SectionDeclaredAndParsed) {
  std::vector<SectionSpec> specs = declare_scene_sections();
  const auto it = std::find_if(specs.begin(), specs.end(), [](const SectionSpec& s) { return s.path == "Preparation"; });
  ASSERT_NE(it, specs.end());
  std::set<std::string> keys;
  for (const auto& e : it->entries) keys.insert(e.name);
  for (const char* k : {"Protocol", "Start volume fraction", "Mixing time", "Compression time", "Relaxation time",
                        "Kinetic energy threshold"})
    EXPECT_TRUE(keys.count(k)) << k;
  auto section = [&](const std::string& name) {
    ParameterValues v(name);
    for (const auto& sec : specs)
      if (sec.path == name)
        for (const auto& e : sec.entries) v.set(e.name, e.default_value);
    if (name == "Preparation") {
      v.set("Protocol", "jammed");
      v.set("Compression time", "150");
    }
    return v;
  };
  const SceneConfig c = parse_scene(section);
  EXPECT_EQ(c.preparation.protocol, "jammed");
  EXPECT_EQ(c.preparation.compression_time, 150);
  EXPECT_EQ(c.preparation.start_volume_fraction, 0.3);
}
