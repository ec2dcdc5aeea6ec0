// grainflow map: the seed-004 regime map, a C x K* grid of steady sheared DEM runs with their
// coordination number, mu_e, tau*, rate index, contact-time number m' and group size
// (docs/map.md).
#include <iostream>

#include "app/command.h"
#include "app/map/map_coefficients.h"
#include "app/map/map_interpolation.h"
#include "app/map/map_plan.h"
#include "app/map/map_plots.h"
#include "app/map/map_table.h"
#include "app/run_budget.h"
#include "app/scene.h"
#include "common/io.h"
#include "common/output_set.h"

namespace grainflow::app {
namespace {

int run_map_command(const std::vector<std::string>& args) {
  const CommandLine cl = parse_command_line(args, {"quiet"});
  Scene scene({map::map_section()});
  const std::string usage = "grainflow map [SCENE.prm] [-s Map/Key=value]... [-o DIR] [--quiet]";
  if (cl.help || cl.print_parameters) {
    std::cout << (cl.help ? command_help(usage,
                                         "Regime map of sheared soft spheres (seed 004, docs/map.md): steady simple "
                                         "shear of the embedded DEM on a grid of solid fraction C x dimensionless "
                                         "stiffness K* = K_n / (rho D^3 gamma_dot^2), K* set through the shear rate. "
                                         "Finished grid points in DIR/runs are kept. Writes DIR/map.csv (C, K*, "
                                         "gamma_dot, Z, mu_e, p*, tau*, rate index, m', largest group, tau_p "
                                         "gamma_dot, with standard errors) and contour plots in DIR/plots.",
                                         scene)
                          : scene.reference());
    return 0;
  }
  if (!cl.positional.empty()) throw InputError("unexpected argument '" + cl.positional[0] + "'");
  scene.load(cl.scene_file, cl.overrides);
  const ParameterValues section = scene.section("Map");
  const map::MapPlan plan = map::map_plan(section);
  const std::string dir = cl.output_dir.empty() ? "out/map" : cl.output_dir;
#ifdef GRAINFLOW_CALIBRATION_HAS_DEM
  Scene dem_prm(dem::declare_scene_sections());
  const std::string dem_scene = trim(section.text("DEM scene"));
  dem_prm.load(dem_scene.empty() ? "" : resolve_relative_to(cl.scene_file, dem_scene), {});
  const dem::SceneConfig base =
      map::map_scene(dem::parse_scene([&](const std::string& s) { return dem_prm.section(s); }), plan);
  RunEstimate estimate;
  for (double k : plan.stiffness_numbers) {
    const map::MapRow row = map::map_row(base, plan, k);
    const RunEstimate e = estimate_sweep(row.scene, row.sweep);
    estimate.steps += e.steps, estimate.memory_bytes = std::max(estimate.memory_bytes, e.memory_bytes);
    estimate.output_files += e.output_files, estimate.seconds += e.seconds;
    estimate.basis = std::to_string(plan.volume_fractions.size() * plan.stiffness_numbers.size()) +
                     " grid points; the largest K* row: " + e.basis;
  }
  if (!guard_run(estimate, scene, cl)) return 0;
  OutputSet outputs(dir, {"runs/"});  // finished grid points are reused
  write_file_atomic(dir + "/parameters.prm", scene.used_parameters());
  const std::vector<std::string> runs = map::run_map(base, plan, dir, !cl.flags.count("quiet"));
  // run_map lists the runs K* row by K* row, C within a row, seeds within a C.
  std::vector<map::MapPoint> points;
  for (std::size_t i = 0; i < runs.size(); i += plan.seeds) {
    std::vector<map::MapPoint> seeds;
    for (int s = 0; s < plan.seeds; ++s) seeds.push_back(map::read_map_point(runs[i + s]));
    points.push_back(map::combine_seeds(seeds));
  }
  map::rate_indices(points);
  map::write_map_table(points, dir + "/map.csv");
  const std::string table = trim(section.text("Table file"));
  const std::string held_out = trim(section.text("Held-out map"));
  if (table.empty() && !held_out.empty()) throw InputError("Map/Held-out map needs Map/Table file (the table it checks)");
  if (!table.empty()) {
    // From map.csv as written, so that the table is the one a user can rebuild from the file.
    const std::string path = table.front() == '/' ? table : dir + "/" + table;
    const std::vector<map::MapPoint> grid = map::read_map_table(dir + "/map.csv");
    constitutive::ParametersFile file = map::map_parameters(grid, dir + "/map.csv");
    // The table's own interpolation error at its interior points (docs/map.md).
    std::vector<map::TableComparison> checks = map::leave_one_out(grid);
    file.interpolation_checks = map::interpolation_checks(checks);
    constitutive::write_parameters_file(path, file);
    if (!held_out.empty())
      for (const map::MapPoint& p : map::read_map_table(resolve_relative_to(cl.scene_file, held_out)))
        checks.push_back(map::compare_with_table(grid, p, "held-out"));
    map::write_comparisons(checks, dir + "/table_check.csv");
    if (!cl.flags.count("quiet"))
      std::cout << "grainflow map: wrote the coefficient table " << path << " and its interpolation check " << dir
                << "/table_check.csv\n"
                << map::interpolation_summary(checks);
  }
  const std::string plots = map::write_map_plots(points, dir + "/plots");
  outputs.finish();
  if (!cl.flags.count("quiet"))
    std::cout << "grainflow map: " << points.size() << " grid points; wrote " << dir << "/map.csv and " << dir
              << "/plots\n"
              << (plots.find("Plots: ") != std::string::npos ? plots.substr(plots.find("Plots: ")) : "");
  return 0;
#else
  (void)dir;
  (void)plan;
  throw InputError("this build has no embedded DEM (dem/api.h): grainflow map needs it");
#endif
}

}  // namespace

GRAINFLOW_COMMAND("map", "regime map (seed 004): Z, mu_e, tau*, rate index and m' over solid fraction x K*",
                  run_map_command)

}  // namespace grainflow::app
