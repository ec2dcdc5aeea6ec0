// grainflow flow: continuum Couette flows (planar or cylindrical) with the constitutive model.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/command.h"
#include "app/run_budget.h"
#include "app/scene.h"
#include "common/io.h"
#include "common/output_set.h"
#include "fem/couette.h"

namespace grainflow::app {
namespace {

int run_flow_command(const std::vector<std::string>& args) {
  const CommandLine cl = parse_command_line(args, {"quiet"});
  Scene scene(fem::couette_sections());
  const std::string usage = "grainflow flow SCENE.prm [-s Section/Key=value]... [-o DIR] [--quiet]";
  if (cl.help || cl.print_parameters) {
    std::cout << (cl.help ? command_help(usage,
                                         "Solves planar or cylindrical Couette flow (start-up, reversal, cessation) "
                                         "with the constitutive model; writes DIR/wall.csv, DIR/profiles.csv and "
                                         "a VTU/PVD series (DIR/solution.pvd).",
                                         scene)
                          : scene.reference());
    return 0;
  }
  if (!cl.positional.empty()) throw InputError("unexpected argument '" + cl.positional[0] + "'");
  scene.load(cl.scene_file, cl.overrides);
  fem::CouetteSettings settings =
      fem::parse_couette_settings([&](const std::string& s) { return scene.section(s); });
  settings.output.directory = cl.output_dir.empty() ? "out/flow" : cl.output_dir;
  settings.output.progress = !cl.flags.count("quiet");
  if (!guard_run(estimate_flow(settings), scene, cl)) return 0;  // docs/reliability.md, Budgets
  const auto model = constitutive::create_model(settings.material.values);
  OutputSet outputs(settings.output.directory);  // replaces an earlier run's files as a set
  write_file_atomic(settings.output.directory + "/parameters.prm", scene.used_parameters());

  const fem::CouetteResult r = fem::run_couette(settings, *model);

  const auto& last = r.wall.back();
  nlohmann::json j;
  j["geometry"] = settings.geometry.type == fem::CouetteGeometry::planar ? "planar" : "cylindrical";
  j["protocol"] = settings.boundary.protocol;
  j["end_time"] = last.t;
  j["wall_stress_lower"] = last.s_lower;
  j["wall_stress_upper"] = last.s_upper;
  if (settings.geometry.type == fem::CouetteGeometry::cylindrical) j["torque_inner"] = last.torque_lower;
  j["cells"] = r.stats.cells;
  j["dofs"] = r.stats.dofs;
  j["steps"] = r.stats.steps;
  j["newton_iterations"] = r.stats.newton_iterations;
  j["stress_updates"] = r.stats.stress_updates;  // integration steps of quadrature points (the work)
  j["step_cuts"] = r.stats.step_cuts;
  if (settings.discretization.tolerance > 0) {
    // Error-controlled steps: what the controller did and the largest estimated error of the
    // wall stresses in wall.csv's rows (docs/flow.md). Not over every step: just after a jump
    // the companion is extrapolated over the jump's first substeps and its difference there
    // (up to 10^3 x the rows' on the dense-law start-up) is of no output time.
    j["tolerance"] = settings.discretization.tolerance;
    j["rejected_steps"] = r.stats.rejected_steps;
    double estimate = 0;
    for (const auto& w : r.wall)
      if (w.row) estimate = std::max(estimate, w.error_estimate);
    j["wall_stress_error_estimate_max"] = estimate;
  }
  write_file_atomic(settings.output.directory + "/summary.json", j.dump(2) + "\n");
  // The wall time in a file of its own: summary.json depends on the scene only (docs/reliability.md).
  write_file_atomic(settings.output.directory + "/performance.json",
                    nlohmann::json{{"run_seconds", r.stats.run_seconds}, {"estimate_seconds", r.stats.estimate_seconds}}.dump(2) + "\n");
  j["run_seconds"] = r.stats.run_seconds;
  outputs.finish();
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

GRAINFLOW_COMMAND("flow", "continuum Couette flow (planar or cylindrical): start-up, reversal, cessation",
                  run_flow_command)

}  // namespace grainflow::app
