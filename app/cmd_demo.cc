// grainflow demo: the main job on an embedded default. DEM (steady shear with a reversal and
// a cessation branch) -> calibration (reversal held out) -> material point and Couette flows
// with the calibrated parameters -> report comparing the continuum with the DEM.
// Each step is an ordinary command run on a scene file the demo writes to DIR/scenes/.
#include <filesystem>
#include <iostream>

#include "app/command.h"
#include "app/demo_report.h"
#include "app/demo_scene.h"
#include "common/io.h"

namespace grainflow::app {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

int run_step(const std::string& label, const std::string& command, const std::vector<std::string>& args) {
  std::cerr << "grainflow demo: " << label << "\n";
  const int rc = commands().at(command).run(args);
  if (rc != 0) throw std::runtime_error("step '" + label + "' (grainflow " + command + ") failed with exit code " + std::to_string(rc));
  return rc;
}

int run_demo(const std::vector<std::string>& args) {
  const CommandLine cl = parse_command_line(args, {"scene=", "keep-going"});
  Scene scene(demo_sections());
  const std::string usage = "grainflow demo [--scene FILE.prm] [-s Section/Key=value]... [-o DIR] [--dry-run] [--yes]";
  scene.load_text(embedded_dry_demo(), {});
  if (cl.help || cl.print_parameters) {
    std::cout << (cl.help ? command_help(usage,
                                         "Runs the whole chain on an embedded default (the seed-003 dry case, reduced "
                                         "to run in minutes): DEM steady shear with a reversal and a cessation branch, "
                                         "calibration with the reversal held out, the material point and the planar and "
                                         "cylindrical Couette flows with the calibrated parameters, and DIR/report.md "
                                         "comparing them with the DEM. --scene FILE replaces defaults with the "
                                         "values set in FILE (e.g. examples/demo/lubricated.prm). Defaults shown "
                                         "below are those of the embedded scene.",
                                         scene)
                          : scene.reference());
    return 0;
  }
  if (!cl.positional.empty()) throw InputError("unexpected argument '" + cl.positional[0] + "'");
  std::string scene_file = cl.flags.count("scene") ? cl.flags.at("scene") : cl.scene_file;
  scene.load(scene_file, cl.overrides);

  const std::string dir = std::filesystem::absolute(cl.output_dir.empty() ? "out/demo" : cl.output_dir).string();
  const std::string scenes = dir + "/scenes";
  make_directories(scenes);
  const double t0 = wall_seconds();
  const ParameterValues demo = scene.section("Demo"), cont = scene.section("Continuum");
  const std::vector<double> rates = demo.reals("Shear rates");
  if (rates.empty()) throw InputError("Demo/Shear rates: give at least one shear rate");
  const double g = rates.front(), ts = demo.real("Switch time"), te = demo.real("End time");
  if (!(ts < te)) throw InputError("Demo/Switch time must be before Demo/End time");
  const double phi = scene.section("Particles").real("Volume fraction");

  // 1. DEM sweep and calibration (the calibrate command runs the DEM in-process).
  std::string rate_list;
  for (double r : rates) rate_list += (rate_list.empty() ? "" : ", ") + fmt(r);
  write_file_atomic(scenes + "/dem.prm",
                    "# DEM base scene of the demo (the sweep sets protocol, rate and times)\n" +
                        sections_prm(scene, {"Particles", "Contact", "Preparation", "Run"}) +
                        prm_block("Shear", {{"Protocol", "steady"}, {"Shear rate", fmt(g)},
                                            {"Switch time", fmt(ts)}, {"End time", fmt(te)}}));
  write_file_atomic(scenes + "/calibrate.prm",
                    "# Calibration of the demo: steady, cessation and reversal runs; the reversal is held out\n" +
                        prm_block("Sweep", {{"DEM scene", "dem.prm"},
                                            {"Volume fractions", fmt(phi)},
                                            {"Shear rates", rate_list},
                                            {"Protocols", "steady, cessation, reversal"},
                                            {"Seeds", demo.text("Seeds")},
                                            {"Jobs", demo.text("Jobs")},
                                            {"Switch time", fmt(ts)},
                                            {"End time", fmt(te)}}) +
                        sections_prm(scene, {"Fit", "Structure", "Budget"}));
  // The DEM sweep is the demo's cost: Budget, --dry-run and --yes are that step's
  // (docs/reliability.md, Budgets). The steps after it need its parameters, so a dry run stops
  // there, with the step scenes written to DIR/scenes/ for inspection.
  std::vector<std::string> calibrate_args = {scenes + "/calibrate.prm", "-o", dir + "/calibration"};
  if (cl.dry_run) calibrate_args.push_back("--dry-run");
  if (cl.yes) calibrate_args.push_back("--yes");
  run_step("[1/4] DEM runs and calibration", "calibrate", calibrate_args);
  if (cl.dry_run) {
    std::cout << "(the estimate of step 1, the DEM runs and the calibration; the material point, the flows and the "
                 "report need its parameters and are not estimated: "
              << scenes << "/ holds the step scenes)\n";
    return 0;
  }
  const std::string params = dir + "/calibration/parameters.json";
  const bool structured = scene.section("Structure").boolean("Fit");

  // 2. Material point on the DEM protocols with the calibrated table law.
  // Rest (after the cessation) lies below the calibrated rates: the table law continues its
  // end segments down to the calibration's rest rate (Fit/Rest shear rate).
  // The table law's keys live in its own subsection, Material/table (docs/layout.md).
  const auto table_subsection = prm_block("table", {{"Calibration file", params}, {"Extrapolate", "true"}});
  const auto material = prm_block(
      "Material", {{"Model", "zhang_rauenzahn"}, {"Coefficient law", "table"}, {"Volume fraction", fmt(phi)}},
      table_subsection);
  for (const char* p : {"reversal", "cessation"}) {
    write_file_atomic(scenes + "/point_" + p + ".prm",
                      material + prm_block("Loading", {{"Protocol", p}, {"Shear rate", fmt(g)}, {"Switch time", fmt(ts)},
                                                       {"End time", fmt(te)}, {"Initial state", "steady"}}) +
                          prm_block("Output", {{"Interval", fmt((te - ts) / 400)}}));
    run_step(std::string("[2/4] material point, ") + p, "point",
             {scenes + "/point_" + p + ".prm", "-o", dir + "/point_" + p});
  }

  // 3. Couette flows: planar (wall speed gamma_dot H: nominal rate gamma_dot) and cylindrical.
  const double H = cont.real("Gap"), Ri = cont.real("Inner radius"), Ro = cont.real("Outer radius");
  const double dt = cont.real("Time step"), out_dt = cont.real("Output interval");
  // The gap sees every rate from 0 to above the DEM's: the table law continues its end
  // segments (with one calibrated rate, the rate-independent dense scaling about it).
  auto flow_material = prm_block("Material",
                                 {{"Model", "zhang_rauenzahn"},
                                  {"Coefficient law", "table"},
                                  {"Volume fraction", fmt(phi)},
                                  {"Density", cont.text("Density")}},
                                 table_subsection);
  struct Flow {
    std::string name, type, protocol;
    double speed;
  };
  const std::vector<Flow> flows = {{"planar_reversal", "planar", "reversal", g * H},
                                   {"planar_cessation", "planar", "cessation", g * H},
                                   {"cylindrical_reversal", "cylindrical", "reversal", g * (Ro - Ri)}};
  const double flow_switch = ts, flow_end = te;
  // Profiles: one in the steady state before the switch, then at reversed strains 0.05 .. 1.
  std::string profile_times = fmt(0.9 * ts);
  for (double strain : {0.05, 0.2, 0.5, 1.0})
    if (ts + strain / g <= te) profile_times += ", " + fmt(ts + strain / g);
  for (const auto& f : flows) {
    write_file_atomic(
        scenes + "/flow_" + f.name + ".prm",
        prm_block("Geometry", {{"Type", f.type}, {"Gap", fmt(H)}, {"Inner radius", fmt(Ri)}, {"Outer radius", fmt(Ro)}}) +
            prm_block("Boundary", {{"Protocol", f.protocol},
                                   {"Wall speed", fmt(f.speed)},
                                   {"Switch time", fmt(flow_switch)},
                                   {"End time", fmt(flow_end)},
                                   {"Initial state", "steady"}}) +
            flow_material +
            prm_block("Discretization", {{"Cells", cont.text("Cells")},
                                         {"Time step", fmt(dt)},
                                         {"Refinement", f.type == "cylindrical" ? "graded" : "uniform"}}) +
            prm_block("Output", {{"Interval", fmt(out_dt)}, {"Profiles at", profile_times}, {"VTU", "true"}}));
    run_step("[3/4] Couette flow, " + f.name, "flow", {scenes + "/flow_" + f.name + ".prm", "-o", dir + "/flow_" + f.name, "--quiet"});
  }
  if (structured) {
    // The same planar reversal with the fitted structured_zr law (calibration/structure.prm
    // holds its Material section; the flow needs the density too).
    std::string m = read_text_file(dir + "/calibration/structure.prm");
    const auto end = m.rfind("end\n");
    if (end == std::string::npos) throw std::runtime_error(dir + "/calibration/structure.prm has no Material section");
    m.insert(end, "  set Density = " + cont.text("Density") + "\n");
    write_file_atomic(
        scenes + "/flow_planar_reversal_structured.prm",
        prm_block("Geometry", {{"Type", "planar"}, {"Gap", fmt(H)}}) +
            prm_block("Boundary", {{"Protocol", "reversal"},
                                   {"Wall speed", fmt(g * H)},
                                   {"Switch time", fmt(flow_switch)},
                                   {"End time", fmt(flow_end)},
                                   {"Initial state", "steady"}}) +
            m +
            prm_block("Discretization", {{"Cells", cont.text("Cells")}, {"Time step", fmt(dt)}, {"Refinement", "uniform"}}) +
            prm_block("Output", {{"Interval", fmt(out_dt)}, {"Profiles at", profile_times}, {"VTU", "true"}}));
    run_step("[3/4] Couette flow, planar_reversal with structured_zr", "flow",
             {scenes + "/flow_planar_reversal_structured.prm", "-o", dir + "/flow_planar_reversal_structured", "--quiet"});
  }

  // 4. Report.
  std::cerr << "grainflow demo: [4/4] report\n";
  DemoInputs in;
  in.dir = dir;
  in.title = demo.text("Title");
  in.reductions = demo.text("Reductions");
  in.shear_rate = g;
  in.switch_time = ts;
  in.end_time = te;
  in.phi = phi;
  in.stress_part = scene.section("Fit").text("Stress");
  in.scene_file = scene_file.empty() ? "(embedded default)" : scene_file;
  in.structured = structured;
  in.metric_strain = scene.section("Structure").real("Metric strain");
  const ParameterValues fit = scene.section("Fit");
  in.steady = {fit.real("Steady start strain"), int(fit.integer("Blocks")), fit.real("Drift tolerance")};
  in.run_seconds = wall_seconds() - t0;
  const DemoReport report = write_demo_report(in);
  std::cout << report.terminal_table;
  std::cout << "report: " << dir << "/report.md (" << in.run_seconds << " s)\n";
  return 0;
}

}  // namespace

GRAINFLOW_COMMAND("demo", "the main job: DEM -> calibration -> continuum flows -> report, on an embedded default",
                  run_demo)

}  // namespace grainflow::app
