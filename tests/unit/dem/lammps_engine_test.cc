// Run/Engine = lammps through LAMMPS's library (dem/lammps/engine.h), serial, on small
// scenes: the run folder has the embedded engine's layout, the first rows follow the same
// trajectory as the embedded engine's from the same start, and a reversal shifts the
// velocities homogeneously. Skipped when this build has no LAMMPS.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/io.h"
#include "common/parameters.h"
#include "dem/api.h"
#include "dem/lammps/script.h"
#include "helpers.h"

using namespace grainflow::dem;

namespace {
#define SKIP_WITHOUT_LAMMPS() \
  if (!lammps::available()) GTEST_SKIP() << "built without LAMMPS (liblammps-dev not found at configure time)"

struct Table {
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  double at(std::size_t r, const std::string& c) const {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k] == c) return rows[r][k];
    ADD_FAILURE() << "no column " << c;
    return NAN;
  }
};

Table read_csv(const std::string& path) {
  Table t;
  std::istringstream in(dem_test::read_text(path));
  std::string line;
  std::getline(in, line);
  std::istringstream h(line);
  for (std::string c; std::getline(h, c, ',');) t.cols.push_back(c);
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::vector<double> r;
    for (std::string c; std::getline(l, c, ',');) r.push_back(std::stod(c));
    t.rows.push_back(r);
  }
  return t;
}

SceneConfig scene(double end) {
  auto s = dem_test::small_scene(108, 0.6, 0.5, end);
  s.run.statistics = {"stress", "pressure", "fabric"};
  return s;
}

RunOptions quiet() {
  RunOptions o;
  o.progress = false;
  o.quiet = true;
  return o;
}
}  // namespace

TEST(LammpsEngine, RefusesWhatLammpsCannotRunNamingTheKey) {
  auto s = scene(0.5);
  s.run.engine = "lammps";
  s.contact.law = "serial";
  try {
    run(s, dem_test::temp_dir("lammps_refuse"), quiet());
    FAIL() << "the serial law ran in LAMMPS";
  } catch (const grainflow::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(lammps::available() ? "Contact/Law = serial" : "Run/Engine = lammps"),
              std::string::npos)
        << e.what();
  }
}

TEST(LammpsEngine, SameStartSameFirstRowsAsTheEmbeddedEngine) {
  SKIP_WITHOUT_LAMMPS();
  const auto s = scene(0.16);
  auto l = s;
  l.run.engine = "lammps";
  const std::string dg = dem_test::temp_dir("lammps_vs_gf_embedded"), dl = dem_test::temp_dir("lammps_vs_gf_lammps");
  run(s, dg, quiet());
  run(l, dl, quiet());
  for (const char* f : {"stress.csv", "summary.json", "lammps/in.lammps", "lammps/start.data", "lammps/log.lammps"})
    EXPECT_TRUE(std::filesystem::exists(dl + "/" + f)) << f;
  const Table a = read_csv(dg + "/stress.csv"), b = read_csv(dl + "/stress.csv");
  EXPECT_EQ(a.cols, b.cols);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  // Row 0: the same start state measured by both codes (no contacts yet on the perturbed
  // lattice: the kinetic stress is the whole stress).
  for (const char* c : {"kxx", "kyy", "kxy", "p"}) EXPECT_NEAR(b.at(0, c), a.at(0, c), 1e-12 * std::abs(a.at(0, c))) << c;
  // The first collisions (t <= 0.15, Z ~ 0.07): the same dynamics from the same start. The two
  // codes differ in details of the law (LAMMPS projects the tangential history on the tangent
  // plane, the embedded engine rotates it keeping its length; the Coulomb limit uses |F_n|
  // against max(F_n, 0)) and in round-off; measured, they give the same pressure to 0.4 % at
  // t = 0.15, and collisions amplify such differences (20 % by t = 0.2, chaos), hence the
  // short run and the 2 % bound. A mapping error (stiffness, damping, skin, profile, sign)
  // shows as an O(1) difference.
  double max_rel = 0;
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    const double t = a.at(r, "t");
    EXPECT_DOUBLE_EQ(b.at(r, "t"), t);
    EXPECT_NEAR(b.at(r, "strain"), a.at(r, "strain"), 1e-12);
    const double scale = std::abs(a.at(r, "p"));
    max_rel = std::max(max_rel, std::abs(b.at(r, "p") - a.at(r, "p")) / scale);
    EXPECT_NEAR(b.at(r, "p"), a.at(r, "p"), 0.02 * scale) << "t = " << t;
    EXPECT_NEAR(b.at(r, "sxy"), a.at(r, "sxy"), 0.02 * scale) << "t = " << t;
    EXPECT_NEAR(b.at(r, "Axy"), a.at(r, "Axy"), 1e-6) << "t = " << t;
    EXPECT_EQ(b.at(r, "Z"), a.at(r, "Z")) << "t = " << t;
  }
  std::cout << "largest relative pressure difference over t <= 0.15: " << max_rel << "\n";
  EXPECT_GT(a.at(a.rows.size() - 1, "Z"), 0.03) << "no contacts formed: the comparison would be empty";
}

TEST(LammpsEngine, ReversalShiftsTheVelocitiesHomogeneously) {
  SKIP_WITHOUT_LAMMPS();
  auto s = scene(3.0);
  s.run.engine = "lammps";
  s.shear.protocol = "reversal";
  s.shear.switch_time = 1.5;
  const std::string d = dem_test::temp_dir("lammps_reversal");
  run(s, d, quiet());
  const Table t = read_csv(d + "/stress.csv");
  std::size_t before = 0, after = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (t.at(r, "gamma_dot") > 0) before = r;
    if (t.at(r, "gamma_dot") < 0 && after == 0) after = r;
  }
  ASSERT_GT(after, before);
  EXPECT_EQ(t.at(after, "gamma_dot"), -0.5);
  // Without the shift, the peculiar velocity after the switch would carry twice the old
  // profile: k_xx ~ -rho (2 gamma_dot)^2 L^2 / 12 ~ -phi 4 (0.5)^2 (10.2)^2 / 12 ~ -20, against
  // the fluctuations' ~ -0.01.
  EXPECT_LT(std::abs(t.at(after, "kxx")), 4 * std::abs(t.at(before, "kxx")) + 0.05);
  // Strain: +0.5 t up to the switch, then back (the switch falls on the first step at or after
  // t = 1.5, within one step dt = 2.2e-4 of it).
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double time = t.at(r, "t");
    EXPECT_NEAR(t.at(r, "strain"), time < 1.5 ? 0.5 * time : 0.5 * (3.0 - time), 2.5e-4) << "t = " << time;
  }
}
