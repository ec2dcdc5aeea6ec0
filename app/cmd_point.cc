// grainflow point: the material-point driver (prescribed velocity-gradient histories).
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/command.h"
#include "app/run_budget.h"
#include "app/scene.h"
#include "common/io.h"
#include "common/json_output.h"
#include "common/output_set.h"
#include "constitutive/parameters.h"
#include "constitutive/zhang_rauenzahn.h"

namespace grainflow::app {
namespace {

using namespace constitutive;

std::vector<SectionSpec> point_sections() {
  return {material_section(), loading_section(), integration_section(),
          {"Output", {{"Interval", "0.01", PatternKind::Double, 1e-300, 1e300, "", "sampling interval [time]"}}}};
}

int run_point_command(const std::vector<std::string>& args) {
  const CommandLine cl = parse_command_line(args);
  Scene scene(point_sections());
  const std::string usage = "grainflow point [SCENE.prm] [-s Section/Key=value]... [-o DIR]";
  if (cl.help || cl.print_parameters) {
    std::cout << (cl.help ? command_help(usage,
                                         "Runs one material point of the constitutive model along a prescribed "
                                         "velocity-gradient history; writes DIR/point.csv and DIR/summary.json.",
                                         scene)
                          : scene.reference());
    return 0;
  }
  if (!cl.positional.empty()) throw InputError("unexpected argument '" + cl.positional[0] + "'");
  scene.load(cl.scene_file, cl.overrides);
  const ParameterValues material = scene.section("Material");
  const ParameterValues loading = scene.section("Loading");
  const auto model = create_model(material);
  const double phi0 = material.real("Volume fraction");

  const ShearProtocol protocol = shear_protocol(loading);
  std::unique_ptr<LoadingPath> path;
  if (protocol.kind == "file") {
    if (loading.text("History file").empty()) throw InputError("Loading/History file is required for Protocol = file");
    path = read_history_file(resolve_relative_to(cl.scene_file, loading.text("History file")));
  } else {
    path = make_shear_path(protocol);
  }
  IntegrationSettings settings = integration_settings(scene.section("Integration"));
  // Absolute tolerances of cvode scale with the steady stress where one exists.
  try {
    const Mat3 L = protocol.kind == "file" ? path->L(0.0) : simple_shear(protocol.shear_rate);
    settings.stress_scale = std::max(1e-300, model->stress(model->steady_state(L, phi0), L).norm());
  } catch (const std::exception&) {
  }
  const double interval = scene.section("Output").real("Interval");
  const double fixed_step = settings.method == "implicit" ? settings.time_step : 0.0;
  if (!guard_run(estimate_point(path->end_time(), interval, double(path->breakpoints().size()), fixed_step,
                                model->state_names().size()),
                 scene, cl))
    return 0;
  const PointRun run = run_point(*model, *path, initial_state(loading), phi0, settings, interval);

  const std::string dir = cl.output_dir.empty() ? "out/point" : cl.output_dir;
  OutputSet outputs(dir);
  {
    std::vector<std::string> cols = {"t", "gamma_dot", "sxx", "syy", "szz", "sxy", "sxz", "syz",
                                     "pressure", "N1", "N2", "gamma_eq"};
    for (const auto& n : model->state_names()) cols.push_back(n);
    CsvWriter csv(dir + "/point.csv", cols, 15);
    for (const auto& s : run.samples) {
      const Mat3& S = s.sigma;
      std::vector<double> row = {s.t, s.L(0, 1), S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(0, 2), S(1, 2),
                                 -S.trace() / 3, S(0, 0) - S(1, 1), S(1, 1) - S(2, 2), Kinematics(s.L).gamma_eq};
      for (int i = 0; i < s.y.size(); ++i) row.push_back(s.y[i]);
      csv.row(row);
    }
    csv.close();
  }
  const ProtocolSummary sum = summarize(run.samples, protocol);
  nlohmann::json j;
  j["protocol"] = protocol.kind;
  j["model"] = model->name();
  j["coefficient_law"] = material.text("Coefficient law");
  j["method"] = settings.method;
  put_number(j, "shear_rate", protocol.shear_rate);
  put_number(j, "switch_time", protocol.switch_time);
  if (protocol.kind == "rotation") j["rotation_angle"] = protocol.rotation_angle;  // degrees
  if (protocol.kind == "rate_step") j["rate_factor"] = protocol.rate_factor;
  j["steady"] = {{"sxy", json_number(sum.steady_sxy)}, {"syy", json_number(sum.steady_syy)},
                 {"pressure", json_number(sum.steady_pressure)}};
  j["jump_sxy"] = json_number(sum.jump_sxy);
  j["strain_to_zero_crossing"] = json_number(sum.strain_to_zero_crossing);
  j["residual_fraction"] = json_number(sum.residual_fraction);
  j["final_sxy"] = json_number(sum.final_sxy);
  j["steps"] = run.stats.steps;
  j["rate_evaluations"] = run.stats.rate_evaluations;
  j["run_seconds"] = run.run_seconds;
  j["samples"] = run.samples.size();
  write_file_atomic(dir + "/summary.json", j.dump(2) + "\n");
  write_file_atomic(dir + "/parameters.prm", scene.used_parameters());
  outputs.finish();
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

GRAINFLOW_COMMAND("point", "material-point driver: the constitutive model along a prescribed history",
                  run_point_command)

}  // namespace grainflow::app
