// grainflow dem: the DEM engine (dem/api.h). `grainflow dem SCENE.prm [-s ...] [-o DIR]`
// runs a sheared periodic box; `grainflow dem collide [-s ...]` runs a binary collision
// through the same contact code and prints JSON.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>

#include "app/command.h"
#include "app/run_budget.h"
#include "app/scene.h"
#include "common/json_output.h"
#include "common/output_set.h"
#include "dem/api.h"

namespace grainflow::app {

int run_dem_import(const std::vector<std::string>& args);  // cmd_dem_import.cc

namespace {

// Under `mpirun -n K` every rank runs this command. The LAMMPS engine writes the run folder on
// rank 0 only (dem/lammps/engine.cc), so only rank 0 replaces an earlier run's files and prints
// the summary line; two ranks replacing the same output list would race. The embedded engine
// parallelises with threads (Run/Threads), not ranks: K copies would write the same files.
int launcher_rank(int* size = nullptr) {
  int rank = 0, n = 1;
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char* e = std::getenv(v)) {
      rank = std::atoi(e);
      break;
    }
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* e = std::getenv(v)) {
      n = std::atoi(e);
      break;
    }
  if (size) *size = n;
  return rank;
}


std::vector<SectionSpec> collide_sections() {
  auto s = dem::declare_scene_sections();
  std::vector<SectionSpec> out;
  for (auto& sec : s)
    if (sec.path == "Particles" || sec.path == "Contact") out.push_back(sec);
  out.push_back({"Collision",
                 {{"Normal velocity", "1", PatternKind::Double, 1e-300, 1e300, "", "approach speed of the two spheres"},
                  {"Tangential velocity", "0", PatternKind::Double, -1e300, 1e300, "",
                   "relative tangential speed of the contact points before the collision"},
                  {"Steps per contact", "2000", PatternKind::Double, 10, 1e9, "", "time step = theoretical t_c / this"}}});
  return out;
}

int run_collide(const std::vector<std::string>& args) {
  const CommandLine cl = parse_command_line(args);
  Scene scene(collide_sections());
  const std::string usage = "grainflow dem collide [SCENE.prm] [-s Section/Key=value]...";
  if (cl.help || cl.print_parameters) {
    std::cout << (cl.help ? command_help(usage,
                                         "Head-on (or oblique) binary collision of two equal spheres through the DEM "
                                         "contact code; prints JSON with restitution, contact_time and tau_f.",
                                         scene)
                          : scene.reference());
    return 0;
  }
  scene.load(cl.scene_file, cl.overrides);
  dem::SceneConfig defaults;
  const auto pv = scene.section("Particles");
  const auto cv = scene.section("Contact");
  const auto col = scene.section("Collision");
  dem::ParticlesConfig p;
  p.radius = pv.real("Radius");
  p.mass = pv.real("Mass");
  dem::ContactConfig c;
  c.law = cv.text("Law");
  c.normal_stiffness = cv.real("Normal stiffness");
  c.restitution = cv.real("Restitution");
  c.tangential_ratio = cv.real("Tangential stiffness ratio");
  c.friction = cv.real("Friction");
  dem::CollisionSetup setup;
  setup.normal_velocity = col.real("Normal velocity");
  setup.tangential_velocity = col.real("Tangential velocity");
  setup.steps_per_contact = col.real("Steps per contact");
  const auto r = dem::collide(p, c, setup);
  nlohmann::json j;
  j["law"] = c.law;
  j["restitution"] = r.restitution;
  j["contact_time"] = r.contact_time;
  put_number(j, "tau_f", r.tau_f);  // +inf for a law without relaxation: null and a note
  put_number(j, "tau_f_over_contact_time", r.tau_f / r.contact_time);
  j["theory_contact_time"] = r.theory_contact_time;
  j["normal_impulse"] = r.normal_impulse;
  j["tangential_impulse"] = r.tangential_impulse;
  j["tangential_velocity_after"] = r.tangential_velocity_after;
  j["max_overlap"] = r.max_overlap;
  j["time_step"] = r.time_step;
  std::cout << j.dump(2) << "\n";
  return 0;
}

int run_dem(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "collide") return run_collide(std::vector<std::string>(args.begin() + 1, args.end()));
  if (!args.empty() && args[0] == "import") return run_dem_import(std::vector<std::string>(args.begin() + 1, args.end()));
  const CommandLine cl = parse_command_line(args, {"resume", "no-progress", "branch-from="});
  Scene scene(dem::declare_scene_sections());
  const std::string usage = "grainflow dem SCENE.prm [-s Section/Key=value]... [-o DIR] [--resume] [--branch-from PARENT_DIR] [--no-progress]\n"
                            "       grainflow dem collide [-s Section/Key=value]...";
  if (cl.help || cl.print_parameters) {
    std::cout << (cl.help ? command_help(usage,
                                         "Sheared spheres in a Lees-Edwards periodic box (docs/dem.md). Writes "
                                         "DIR/stress.csv, DIR/ages.csv and DIR/summary.json; --resume continues from "
                                         "DIR/checkpoint.bin; --branch-from PARENT_DIR starts from PARENT_DIR/checkpoint.bin, written by "
                                         "the same scene but for the shear protocol after its time (a branch: a "
                                         "reversal, cessation or rotation of a pre-sheared state).",
                                         scene)
                          : scene.reference());
    return 0;
  }
  if (!cl.positional.empty()) throw InputError("unexpected argument '" + cl.positional[0] + "'");
  scene.load(cl.scene_file, cl.overrides);
  dem::SceneConfig config = dem::parse_scene([&](const std::string& s) { return scene.section(s); });
  // A relative history file is looked up next to the scene file if not found from here.
  auto& hf = config.shear.history_file;
  if (!hf.empty() && !std::filesystem::path(hf).is_absolute() && !std::filesystem::exists(hf) && !cl.scene_file.empty()) {
    const auto alt = std::filesystem::path(cl.scene_file).parent_path() / hf;
    if (std::filesystem::exists(alt)) hf = alt.string();
  }
  const std::string dir = cl.output_dir.empty() ? "out/dem" : cl.output_dir;
  if (!guard_run(estimate_dem(config), scene, cl)) return 0;  // docs/reliability.md, Budgets
  int ranks = 1;
  const bool root = launcher_rank(&ranks) == 0;
  if (ranks > 1 && config.run.engine != "lammps")
    throw InputError("Run/Engine = " + config.run.engine + " under mpirun with " + std::to_string(ranks) +
                     " ranks: the embedded engine uses threads (Run/Threads), not MPI ranks; run it without mpirun "
                     "or set Run/Engine = lammps");
  dem::RunOptions opt;
  opt.resume = cl.flags.count("resume") > 0;
  opt.progress = root && cl.flags.count("no-progress") == 0;
  if (cl.flags.count("branch-from")) {
    opt.branch_from = cl.flags.at("branch-from");
    if (opt.branch_from.empty()) throw InputError("--branch-from: give the parent run's folder");
    if (!config.run.seeds.empty())
      throw InputError("--branch-from with Run/Seeds: branch each seed's run from its own parent folder");
    if (config.run.engine == "lammps")
      throw InputError("--branch-from with Run/Engine = lammps: LAMMPS branches are imported (grainflow dem import "
                       "--branches, docs/lammps.md)");
  }
  std::optional<OutputSet> outputs;
  if (root) outputs.emplace(dir, opt.resume ? std::vector<std::string>{"*"} : std::vector<std::string>{});
  if (!config.run.seeds.empty()) {  // Run/Seeds: an ensemble, runs x threads filling the cores
    const auto ens = dem::run_ensemble(config, config.run.seeds, dir, opt);
    if (!root) return 0;
    outputs->finish();
    std::cout << "grainflow dem: " << ens.dirs.size() << " seeds, " << ens.plan.concurrent << " at a time with "
              << ens.plan.threads << " thread(s) each, " << ens.wall_seconds << " s, "
              << double(ens.particle_steps) / ens.wall_seconds << " particle-steps/s; wrote " << dir
              << "/{seed*/,ensemble.csv,ensemble_steady.csv}\n";
    return 0;
  }
  const auto res = dem::run(config, dir, opt);
  if (!root) return 0;
  outputs->finish();
  std::cout << "grainflow dem: " << res.steps << " steps of " << res.particles << " particles, dt = " << res.time_step
            << ", " << res.us_per_particle_step << " us per particle-step; wrote " << dir
            << "/{stress.csv,ages.csv,summary.json}\n";
  return 0;
}

}  // namespace

GRAINFLOW_COMMAND("dem", "DEM: sheared spheres under Lees-Edwards (and `dem collide`)", run_dem)

}  // namespace grainflow::app
