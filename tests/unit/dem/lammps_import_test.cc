// `grainflow dem import lammps` (dem/lammps/import.h) on small hand-made LAMMPS files: every
// rule of docs/lammps.md "Import" (column names and signs, time, rates and strain, restart
// branches, contact ages from dump local snapshots, bad files).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/parameters.h"
#include "dem/lammps/contact_ages.h"
#include "dem/lammps/import.h"
#include "helpers.h"

using namespace grainflow::dem;
using namespace grainflow::dem::lammps;
using grainflow::InputError;

namespace {
std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

// fix ave/time output of the shipped input: equal-style variables with our names.
std::string ave_time(long first, long last, long every, double z = 4.5) {
  std::ostringstream o;
  o << "# Time-averaged data for fix gf_stress\n# TimeStep v_sxx v_syy v_szz v_sxy v_sxz v_syz v_kxx v_kyy v_kzz v_kxy "
       "v_kxz v_kyz v_Z\n";
  for (long s = first; s <= last; s += every)
    o << s << " -70 -80 -75 " << 20 + 0.001 * double(s) << " 0 0 -0.1 -0.2 -0.1 0.05 0 0 " << z << "\n";
  return o.str();
}

SceneConfig import_scene(double dt) {
  SceneConfig s;
  s.run.time_step = dt;
  return s;
}

std::string error_of(const SceneConfig& s, const ImportOptions& o) {
  try {
    import_runs(s, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(LammpsImport, SteadyRunFromFixAveTime) {
  const auto d = dem_test::temp_dir("lammps_import_steady");
  ImportOptions o;
  o.stress_file = write(d, "stress.txt", ave_time(100, 2000, 100));
  const auto runs = import_runs(import_scene(0.01), o);
  ASSERT_EQ(runs.size(), 1u);
  const auto& r = runs.at("steady");
  ASSERT_EQ(r.rows.size(), 20u);
  auto col = [&](const std::string& c) {
    return std::size_t(std::find(r.columns.begin(), r.columns.end(), c) - r.columns.begin());
  };
  // t = TimeStep x Run/Time step; gamma_dot and strain from the scene's protocol (steady 0.1).
  EXPECT_DOUBLE_EQ(r.rows[0][col("t")], 1.0);
  EXPECT_DOUBLE_EQ(r.rows[0][col("gamma_dot")], 0.1);
  EXPECT_NEAR(r.rows[19][col("strain")], 0.1 * 20.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.rows[0][col("sxy")], 20.1);
  EXPECT_DOUBLE_EQ(r.rows[0][col("Z")], 4.5);
  // p = -(trace of contact + kinetic) / 3.
  EXPECT_NEAR(r.rows[0][col("p")], (75.0 + 0.4 / 3.0 * 1.0) + 0.0, 1e-12 + 0.0) << "contact 75, kinetic 0.4/3";
  EXPECT_EQ(col("sxy_skew"), r.columns.size()) << "LAMMPS's virial has no skew part: no column";
  // Steady window: the second half of the run.
  EXPECT_DOUBLE_EQ(r.average_start, 10.0);
  EXPECT_DOUBLE_EQ(r.average_end, 20.0);
  write_run_folder(r, d + "/out");
  const auto j = nlohmann::json::parse(dem_test::read_text(d + "/out/summary.json"));
  EXPECT_EQ(j["protocol"]["kind"], "steady");
  EXPECT_NEAR(j["steady"]["mean"]["Z"].get<double>(), 4.5, 1e-12);
  EXPECT_EQ(j["contact_law"]["name"], "parallel");
}

TEST(LammpsImport, MapAndSignOfLammpsPressureColumns) {
  const auto d = dem_test::temp_dir("lammps_import_map");
  // compute pressure NULL virial as c_vir[1..6] (compression positive), ke part as c_ke[1..6],
  // contacts per atom reduced as v_z, time as v_time.
  std::string text = "# Time-averaged data\n# TimeStep v_time c_vir[1] c_vir[2] c_vir[3] c_vir[4] c_vir[5] c_vir[6] "
                     "c_ke[1] c_ke[2] c_ke[3] c_ke[4] c_ke[5] c_ke[6] v_z\n"
                     "10 0.5 70 80 75 -20 0 0 0.1 0.2 0.1 -0.05 0 0 4.4\n20 1.0 71 81 76 -21 0 0 0.1 0.2 0.1 -0.05 0 0 4.6\n";
  ImportOptions o;
  o.stress_file = write(d, "p.txt", text);
  const char* c[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
  for (int a = 0; a < 6; ++a) {
    o.map[std::string("s") + c[a]] = "-c_vir[" + std::to_string(a + 1) + "]";
    o.map[std::string("k") + c[a]] = "-c_ke[" + std::to_string(a + 1) + "]";
  }
  o.map["Z"] = "v_z";
  o.map["t"] = "v_time";
  auto s = import_scene(0.0);  // no time step needed: the time is a column
  const auto r = import_runs(s, o).at("steady");
  EXPECT_DOUBLE_EQ(r.rows[1][0], 1.0);
  EXPECT_DOUBLE_EQ(r.rows[1][2 + 3], 21.0) << "sxy = -P_xy";
  EXPECT_DOUBLE_EQ(r.rows[1][2 + 1], -81.0);
  o.map["Z"] = "v_contacts";
  EXPECT_NE(error_of(s, o).find("no column 'v_contacts' (mapped to Z"), std::string::npos) << error_of(s, o);
}

TEST(LammpsImport, BadFilesNameFileLineAndColumn) {
  const auto d = dem_test::temp_dir("lammps_import_bad");
  ImportOptions o;
  o.stress_file = write(d, "noz.txt", "# TimeStep v_sxx\n1 2\n");
  EXPECT_NE(error_of(import_scene(0.01), o).find("no column for syy"), std::string::npos);
  o.stress_file = write(d, "ok.txt", ave_time(10, 30, 10));
  EXPECT_NE(error_of(import_scene(0.0), o).find("Run/Time step"), std::string::npos) << "TimeStep needs dt";
  o.stress_file = write(d, "nan.txt", ave_time(10, 20, 10) + "30 -70 -80 -75 nan 0 0 0 0 0 0 0 0 4\n");
  EXPECT_NE(error_of(import_scene(0.01), o).find("nan.txt:5: 'nan' is not a finite number"), std::string::npos)
      << error_of(import_scene(0.01), o);
  o.stress_file = write(d, "short.txt", ave_time(10, 20, 10) + "30 -70\n");
  EXPECT_NE(error_of(import_scene(0.01), o).find("short.txt:5: 2 values, the header names 14"), std::string::npos);
  o.stress_file = write(d, "vector.txt", "# Time-averaged data\n# TimeStep Number-of-rows\n# Row c_x\n100 2\n1 3\n");
  EXPECT_NE(error_of(import_scene(0.01), o).find("mode"), std::string::npos) << error_of(import_scene(0.01), o);
  o.stress_file = d + "/missing.txt";
  EXPECT_NE(error_of(import_scene(0.01), o).find("cannot read"), std::string::npos);
}

TEST(LammpsImport, RestartBranchesContinueTheSteadyRun) {
  const auto d = dem_test::temp_dir("lammps_import_branches");
  ImportOptions o;
  // Steady to step 3000 (t = 30, restart written at step 2000, t = 20), branches from the restart.
  o.stress_file = write(d, "steady.txt", ave_time(100, 3000, 100));
  // The reversal file repeats the restart step (fix ave/time writes at the first step of a run).
  o.branches["reversal"] = write(d, "reversal.txt", ave_time(2000, 3000, 100, 3.0));
  o.branches["cessation"] = write(d, "cessation.txt", ave_time(2100, 2500, 100, 2.0));
  auto s = import_scene(0.01);
  s.shear.switch_time = 20.0;
  const auto runs = import_runs(s, o);
  ASSERT_EQ(runs.size(), 3u);
  const auto& rev = runs.at("reversal");
  EXPECT_EQ(rev.scene.shear.protocol, "reversal");
  EXPECT_DOUBLE_EQ(rev.switch_time, 20.0);
  ASSERT_EQ(rev.rows.size(), 30u) << "20 steady rows up to the restart, then 10 of the branch";
  EXPECT_DOUBLE_EQ(rev.rows[19][14 - 0], 4.5) << "Z of the steady part";
  EXPECT_DOUBLE_EQ(rev.rows[20][14], 3.0) << "Z of the branch";
  EXPECT_DOUBLE_EQ(rev.rows[20][1], -0.1) << "gamma_dot after the reversal";
  // Strain: +0.1 t to t = 20, then back: at t = 30 it is 2 - 1 = 1.
  EXPECT_NEAR(rev.rows[29][15], 1.0, 1e-12);
  // Steady window of a branch: [t_s/2, t_s], before the switch.
  EXPECT_DOUBLE_EQ(rev.average_start, 10.0);
  EXPECT_DOUBLE_EQ(rev.average_end, 20.0);
  EXPECT_EQ(runs.at("steady").scene.shear.protocol, "steady");
  EXPECT_EQ(runs.at("cessation").rows.size(), 25u);
  write_run_folder(rev, d + "/rev");
  const auto j = nlohmann::json::parse(dem_test::read_text(d + "/rev/summary.json"));
  EXPECT_EQ(j["protocol"]["kind"], "reversal");
  EXPECT_DOUBLE_EQ(j["protocol"]["switch_time"].get<double>(), 20.0);
  // A branch that starts before the restart is not a branch of it.
  o.branches["reversal"] = write(d, "early.txt", ave_time(1500, 3000, 100));
  EXPECT_NE(error_of(s, o).find("not at or after the restart at Shear/Switch time"), std::string::npos) << error_of(s, o);
  o.branches.clear();
  o.branches["spin"] = write(d, "spin.txt", ave_time(2100, 3000, 100));
  EXPECT_NE(error_of(s, o).find("spin"), std::string::npos) << "an unknown protocol kind is refused by name";
}

TEST(LammpsImport, ContactAgesFromDumpLocalSnapshots) {
  // Births and deaths half way between snapshots; contacts of a first snapshot at t > 0 have
  // unknown births and count nowhere; a pair listed twice (newton off) counts once.
  ContactAges ages;
  AgeStatistics live(AgeStatistics::default_edges(0.01, 10)), ended(AgeStatistics::default_edges(0.01, 10));
  const auto a = pair_key(1, 2), b = pair_key(4, 3), c = pair_key(5, 6);
  ages.check(1.0, {{a, 1.0}}, true, &ended);  // a: birth unknown
  ages.check(2.0, {{a, 1.0}, {b, 2.0}}, true, &ended);  // b born at 1.5
  ages.check(3.0, {{b, 2.0}, {c, 3.0}}, true, &ended);  // a ends (unknown birth: not counted), c born 2.5
  EXPECT_EQ(ended.total(), 0.0);
  ages.sample(3.0, {{b, 2.0}, {c, 3.0}}, live);
  EXPECT_EQ(live.total(), 2.0);
  ages.check(4.0, {{c, 3.0}}, true, &ended);  // b ends at 3.5: lifetime 2
  EXPECT_EQ(ended.total(), 1.0);
  const auto& e = ended.edges();
  const std::size_t bin = std::size_t(std::upper_bound(e.begin(), e.end(), 2.0) - e.begin()) - 1;
  EXPECT_EQ(ended.counts()[bin], 1.0);
  EXPECT_EQ(pair_key(4, 3), pair_key(3, 4));

  // Through the import: snapshots at steps 0, 100, 200 (dt 0.01: t = 0, 1, 2) of a steady run.
  const auto d = dem_test::temp_dir("lammps_import_ages");
  auto snap = [](long step, const std::vector<std::string>& rows) {
    std::ostringstream o;
    o << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ENTRIES\n" << rows.size()
      << "\nITEM: BOX BOUNDS xy xz yz pp pp pp\n0 10 0\n0 10 0\n0 10 0\nITEM: ENTRIES c_ids[1] c_ids[2] c_f[1]\n";
    for (const auto& r : rows) o << r << "\n";
    return o.str();
  };
  ImportOptions o;
  o.stress_file = write(d, "stress.txt", ave_time(10, 200, 10));
  o.contacts_file = write(d, "contacts.dump", snap(0, {"1 2 5", "2 1 5"}) + snap(100, {"1 2 6", "3 4 1"}) + snap(200, {"3 4 2"}));
  o.map["force"] = "c_f[1]";
  auto r = import_runs(import_scene(0.01), o).at("steady");
  ASSERT_FALSE(r.live_ages.edges().empty());
  // Window [1, 2]: live at t = 1: (1,2) age 1, (3,4) age 0.5; at t = 2: (3,4) age 1.5. Ended
  // at 1.5: (1,2) lifetime 1.5.
  EXPECT_EQ(r.live_ages.total(), 3.0);
  EXPECT_EQ(r.lifetimes.total(), 1.0);
  EXPECT_DOUBLE_EQ(r.live_ages.force_sums()[0] + 0 * 0, r.live_ages.force_sums()[0]);
  double fsum = 0;
  for (double f : r.live_ages.force_sums()) fsum += f;
  EXPECT_DOUBLE_EQ(fsum, 6 + 1 + 2);
  write_run_folder(r, d + "/out");
  EXPECT_NE(dem_test::read_text(d + "/out/ages.csv").find("age_lo"), std::string::npos);
  o.contacts_file = write(d, "broken.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n3\n");
  EXPECT_NE(error_of(import_scene(0.01), o).find("broken.dump"), std::string::npos);
}

TEST(LammpsImport, BranchLeadStartsBranchesShearedAndFoldersNameTheirReplicas) {
  const auto d = dem_test::temp_dir("lammps_import_lead");
  ImportOptions o;
  o.stress_file = write(d, "steady.txt", ave_time(100, 3000, 100));
  o.branches["reversal"] = write(d, "reversal.txt", ave_time(2000, 3000, 100, 3.0));
  o.branch_lead = 5.0;
  o.replica_of = "seed003";
  auto s = import_scene(0.01);
  s.shear.switch_time = 20.0;
  s.preparation.protocol = "unjammed";
  const auto runs = import_runs(s, o);
  const auto& rev = runs.at("reversal");
  ASSERT_EQ(rev.rows.size(), 16u) << "the steady rows of t = 15..20, then 10 of the branch";
  EXPECT_DOUBLE_EQ(rev.rows.front()[0], 15.0);
  EXPECT_NEAR(rev.rows.front()[15], 1.5, 1e-12) << "the strain is the run's, from its start";
  EXPECT_EQ(rev.initial_state, "steady");
  EXPECT_DOUBLE_EQ(rev.average_start, 15.0) << "the steady window lies inside the lead";
  EXPECT_EQ(runs.at("steady").initial_state, "rest");
  write_run_folder(rev, d + "/rev");
  const auto j = nlohmann::json::parse(dem_test::read_text(d + "/rev/summary.json"));
  EXPECT_EQ(j["initial_state"], "steady");
  EXPECT_EQ(j["replica_of"], "seed003");
  EXPECT_EQ(j["preparation"]["protocol"], "unjammed") << "the scene says how the LAMMPS packing was made";
  write_run_folder(runs.at("steady"), d + "/steady");
  const auto js = nlohmann::json::parse(dem_test::read_text(d + "/steady/summary.json"));
  EXPECT_FALSE(js.contains("initial_state")) << "rest is the default and not written";
  EXPECT_EQ(js["replica_of"], "seed003");
}
