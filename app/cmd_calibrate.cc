// grainflow calibrate: DEM runs -> parameters of the continuum model with uncertainties,
// judged on the held-out reversal (calibration/, docs/calibration.md).
#include <filesystem>
#include <iostream>

#include "app/command.h"
#include "app/run_budget.h"
#include "app/scene.h"
#include "app/calibrate/pipeline.h"
#include "app/calibrate/structure_study.h"
#include "app/calibrate/sweep.h"
#include "common/io.h"
#include "common/output_set.h"

namespace grainflow::app {
namespace {

using namespace calibration;

std::string resolve(const std::string& path, const std::string& scene_file) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || scene_file.empty()) return path;
  return (std::filesystem::path(scene_file).parent_path() / path).lexically_normal().string();
}

int run_calibrate_command(const std::vector<std::string>& args) {
  const CommandLine cl = parse_command_line(args, {"quiet"});
  Scene scene({sweep_section(), fit_section(), structure_section()});
  const std::string usage = "grainflow calibrate SCENE.prm [-s Section/Key=value]... [-o DIR] [--quiet]";
  if (cl.help || cl.print_parameters) {
    std::cout << (cl.help ? command_help(usage,
                                         "Calibrates the continuum model on DEM runs: either the runs of subsection "
                                         "Sweep (embedded DEM, from `DEM scene`) or existing run directories "
                                         "(`Runs = ...`). Writes DIR/parameters.json (read by the `table` coefficient "
                                         "law), DIR/validation.csv, DIR/report.md and PNG plots in DIR/plots. With Structure/Fit = true "
                                         "it also fits the structured_zr law (Z and fabric in the objective) and "
                                         "compares both laws with the held-out reversal: DIR/structure.md, "
                                         "DIR/structure.prm, DIR/structure_comparison.csv.",
                                         scene)
                          : scene.reference());
    return 0;
  }
  if (!cl.positional.empty()) throw InputError("unexpected argument '" + cl.positional[0] + "'");
  scene.load(cl.scene_file, cl.overrides);
  const ParameterValues sweep = scene.section("Sweep"), fit = scene.section("Fit");
  const FitSettings settings = fit_settings(fit, sweep);
  const StructureStudySettings structure = structure_settings(scene.section("Structure"));
  const std::string dir = cl.output_dir.empty() ? "out/calibrate" : cl.output_dir;
  const auto listed = sweep.texts("Runs");
  if (listed.empty() && trim(sweep.text("DEM scene")).empty())
    throw InputError("Sweep/DEM scene is empty and Sweep/Runs lists no run: give Sweep/DEM scene = FILE.prm to run the "
                     "sweep, or Sweep/Runs = dir1, dir2, ... to calibrate on existing runs");
#ifdef GRAINFLOW_CALIBRATION_HAS_DEM
  std::unique_ptr<dem::SceneConfig> base;
  if (listed.empty() && !sweep.text("DEM scene").empty()) {
    Scene dem_prm(dem::declare_scene_sections());
    dem_prm.load(resolve(sweep.text("DEM scene"), cl.scene_file), {});
    base = std::make_unique<dem::SceneConfig>(dem::parse_scene([&](const std::string& s) { return dem_prm.section(s); }));
  }
  RunEstimate estimate;
  if (base) estimate = estimate_sweep(*base, sweep_plan(sweep));
#else
  RunEstimate estimate;
#endif
  estimate.output_files += 40;  // report, plots, tables
  if (!guard_run(estimate, scene, cl)) return 0;
  OutputSet outputs(dir, {"runs/"});  // finished sweep runs are reused
  write_file_atomic(dir + "/parameters.prm", scene.used_parameters());

  std::vector<std::string> run_dirs;
  std::map<std::string, std::string> provenance = {{"command", "grainflow calibrate"},
                                                   {"scene", cl.scene_file}};
  // No date: a rerun of the same scene gives the same files (docs/reliability.md).
  if (!listed.empty()) {
    for (const auto& r : listed) run_dirs.push_back(resolve(r, cl.scene_file));
    provenance["runs"] = sweep.text("Runs");
  } else {
    const std::string dem_scene = resolve(sweep.text("DEM scene"), cl.scene_file);
#ifdef GRAINFLOW_CALIBRATION_HAS_DEM
    run_dirs = run_sweep(*base, sweep_plan(sweep), dir, !cl.flags.count("quiet"));
    provenance["DEM scene"] = dem_scene;
#else
    throw InputError("this build has no embedded DEM (dem/api.h): use Sweep/Runs = ...");
#endif
  }
  const std::vector<DemRun> runs = read_runs(run_dirs, settings);
  const CalibrationResult result = calibrate_runs(runs, settings);
  write_calibration(result, dir, provenance, fit.boolean("Plots"));
  if (structure.enabled) {
    const std::string pjson = std::filesystem::absolute(dir + "/parameters.json").string();
    const StructureStudy study = run_structure_study(result, runs, pjson, structure);
    write_structure_study(study, dir, fit.boolean("Plots"));
    if (!cl.flags.count("quiet")) {
      std::cout << "structured_zr fit on " << study.objective.size() << " run(s):";
      for (std::size_t j = 0; j < study.fit.names.size(); ++j)
        std::cout << " " << study.fit.names[j] << " " << study.fit.value[j] << " +- " << study.fit.sigma[j];
      std::cout << "\n";
      for (const auto& c : study.comparisons)
        for (std::size_t k = 1; k < c.series.size(); ++k)
          std::cout << "  " << c.label << (study.in_sample ? " (in the fit), " : " (held out), ") << c.series[k].name << ": NRMS sxy "
                    << c.series[k].metrics.nrms_sxy << ", p " << c.series[k].metrics.nrms_p << ", Z "
                    << c.series[k].metrics.nrms_Z << "\n";
    }
  }

  outputs.finish();
  if (!cl.flags.count("quiet")) {
    const ParametersFile& p = result.primary();
    std::cout << "calibrated " << p.points.size() << " state(s) from " << runs.size() << " run(s) (" << settings.mode
              << ", " << settings.stress_name << " stress):\n";
    for (const auto& q : p.points)
      std::cout << "  phi " << q.phi << ", gamma_dot " << q.gamma_dot << ": tau_p " << q.tau_p.value << " +- "
                << q.tau_p.sigma << ", tau_f " << (q.tau_f.kind == "lower_bound" ? "> " : "") << q.tau_f.value << ", c1 "
                << q.c[0].value << " +- " << q.c[0].sigma << ", c2 " << q.c[1].value << " +- " << q.c[1].sigma
                << ", c3 " << q.c[2].value << " +- " << q.c[2].sigma << ", c4 " << q.c[3].value << " +- "
                << q.c[3].sigma << "\n";
    for (const auto& v : result.validations)
      if (v.kind == "reversal")
        std::cout << "  reversal (held out), " << v.mode << " parameters: NRMS sxy " << v.nrms_sxy << ", syy "
                  << v.nrms_syy << ", pressure " << v.nrms_pressure << "\n";
    std::cout << "wrote " << dir << "/parameters.json, validation.csv, report.md\n";
  }
  return 0;
}

}  // namespace

GRAINFLOW_COMMAND("calibrate", "model parameters with uncertainties from DEM runs, validated on the reversal",
                  run_calibrate_command)

}  // namespace grainflow::app
