#include "app/demo_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

#include "app/calibrate/structure_study.h"
#include "app/demo_scene.h"
#include "calibration/mu_i_fit.h"
#include "calibration/validation.h"
#include "common/csv_table.h"
#include "common/io.h"
#include "common/parameters.h"
#include "common/plot.h"
#include "constitutive/coefficient_laws/table_file.h"

namespace grainflow::app {
namespace {

namespace fs = std::filesystem;

std::string num(double v, int prec = 4) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

std::string pm(const constitutive::Estimate& e) {
  if (e.kind == "lower_bound") return "> " + num(e.value);
  if (std::isnan(e.sigma) || e.sigma == 0) return num(e.value) + (e.kind == "exact" ? " (exact)" : "");
  return num(e.value) + " +- " + num(e.sigma, 2);
}

// validation.csv has text columns (protocol, mode, run): read it as strings.
std::vector<std::map<std::string, std::string>> read_text_csv(const std::string& path) {
  std::vector<std::map<std::string, std::string>> rows;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return rows;
  const auto header = split_list(line);
  while (std::getline(in, line)) {
    if (trim(line).empty()) continue;
    const auto cells = split_list(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

double cell(const std::map<std::string, std::string>& row, const std::string& key) {
  const auto it = row.find(key);
  if (it == row.end() || it->second == "nan" || it->second.empty()) return NAN;
  try {
    return parse_real(it->second, key);
  } catch (const InputError&) {
    return NAN;
  }
}

std::vector<std::string> pngs_under(const std::string& dir, const std::string& rel) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir + "/" + rel, ec))
    if (e.path().extension() == ".png") out.push_back(rel + "/" + e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Velocity profiles of a Couette run (one data block per profile time) for gnuplot.
bool write_profile_data(const std::string& profiles_csv, const std::string& out_dat, std::vector<double>& times,
                        const std::string& xname) {
  if (!fs::exists(profiles_csv)) return false;
  const auto t = CsvTable::read(profiles_csv);
  const auto& tt = t.column("t");
  const auto& x = t.column(xname);
  const auto& u = t.column("u");
  const auto& gd = t.column("gamma_dot");
  const auto& sxy = t.column("sxy");
  std::ostringstream out;
  out << std::setprecision(10);
  double last = NAN;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (tt[i] != last) {
      if (!std::isnan(last)) out << "\n\n";
      out << "# t = " << tt[i] << "\n";
      times.push_back(tt[i]);
      last = tt[i];
    }
    out << x[i] << ' ' << u[i] << ' ' << gd[i] << ' ' << sxy[i] << '\n';
  }
  write_file_atomic(out_dat, out.str());
  return true;
}

// Wall shear stress of the planar reversal with both laws, one PNG.
bool plot_wall_stress(const std::string& dir, const DemoInputs& in, std::string& reason) {
  const std::string a = dir + "/flow_planar_reversal/wall.csv", b = dir + "/flow_planar_reversal_structured/wall.csv";
  if (!fs::exists(a) || !fs::exists(b)) {
    reason = "no structured_zr Couette run";
    return false;
  }
  std::ostringstream gp;
  gp << "set title 'Planar Couette through the reversal: wall shear stress'\nset xlabel 'reversed strain'\n"
        "set ylabel 'sigma_xy at the lower wall'\nset grid\nset key bottom left\nset xrange [-0.5:*]\n"
        "plot '../flow_planar_reversal/wall.csv' skip 1 using ("
     << in.shear_rate << "*($1-" << in.switch_time
     << ")):3 with lines lw 2 lc rgb 'blue' title 'ZR law', '../flow_planar_reversal_structured/wall.csv' skip 1 using ("
     << in.shear_rate << "*($1-" << in.switch_time << ")):3 with lines lw 2 lc rgb 'red' title 'structured_zr'\n";
  PlotSet plots(dir + "/plots", "plots/");
  if (plots.plot("planar_wall_stress_two_laws", gp.str())) return true;
  reason = plots.note();
  return false;
}

// The structured_zr study of the calibration (calibration/structure.md), headings demoted
// and links made relative to the demo directory; its comparison rows on the terminal.
std::string structure_section_md(const std::string& dir, const DemoInputs& in, std::ostringstream& term) {
  std::ostringstream md;
  md << "## Two laws on the held-out reversal: ZR and structured_zr\n\n"
        "`grainflow calibrate` (subsection Structure) fitted the structured_zr law (docs/structure.md: network "
        "density and fabric as internal state, same coefficient law) on the runs the ZR law was calibrated on, with "
        "the DEM's Z and fabric in the objective, and ran both laws on the held-out reversal.\n\n"
        "Protocols the law saw: the demo's start-up and cessation (fabric amplitude, network creation, Z_ss) "
        "and, for the keys fixed in the scene's Structure section, the start-ups (unjammed and jammed), "
        "cessations and turns of the shear direction by 45, 60 and 90 degrees of the structure study at phi = 0.58, "
        "0.60 and 0.62 (192, 64 and 24 seeds) in examples/structure/README.md (\"The fitted protocols on 192 and 64 "
        "seeds too\"). No reversal and no turn by more "
        "than 90 degrees entered any fit, start value or fixed key.\n\n";
  const std::string path = dir + "/calibration/structure.md";
  if (!fs::exists(path)) return md.str() + "(calibration/structure.md is missing)\n\n";
  std::istringstream in_md(read_text_file(path));
  std::string line;
  std::getline(in_md, line);  // its own title
  term << "\nheld-out reversal        NRMS(sxy)  NRMS(p)  NRMS(Z)\n";
  while (std::getline(in_md, line)) {
    if (line.rfind("## ", 0) == 0) line = "#" + line;
    std::size_t at;
    while ((at = line.find("](plots/")) != std::string::npos) line.replace(at, 8, "](calibration/plots/");
    while ((at = line.find("[plots/")) != std::string::npos) line.replace(at, 7, "[calibration/plots/");
    md << line << "\n";
    for (const char* law : {"| ZR |", "| structured_zr |"})
      if (line.rfind(law, 0) == 0) {
        const auto cells = split_list(line.substr(1), '|');
        if (cells.size() > 3)
          term << "  " << std::left << std::setw(22) << trim(cells[0]) << std::setw(11) << trim(cells[1])
               << std::setw(9) << trim(cells[2]) << trim(cells[3]) << "\n";
      }
  }
  std::string reason;
  make_directories(dir + "/plots");
  if (plot_wall_stress(dir, in, reason))
    md << "\nThe planar Couette flow through the same reversal with both laws (`flow_planar_reversal/` and "
          "`flow_planar_reversal_structured/`):\n\n![plots/planar_wall_stress_two_laws.png]"
          "(plots/planar_wall_stress_two_laws.png)\n\n";
  else
    md << "\nPlanar Couette with both laws: " << reason << "\n\n";
  return md.str();
}

// The steady points with the fitted mu(I) and the law's p at their rates, and the first
// held-out reversal with mu(I) on it: one PNG.
std::string mu_i_plot_md(const std::string& dir, const calibration::MuIFit& fit, const constitutive::MuI& law,
                         const calibration::Validation* reversal) {
  make_directories(dir + "/plots");
  std::ostringstream pts, rev;
  pts << std::setprecision(10);
  for (const auto& q : fit.points)
    pts << q.I << ' ' << q.sigma_I << ' ' << q.mu << ' ' << q.sigma_mu << ' ' << std::abs(q.gamma_dot) << ' '
        << q.pressure << ' ' << q.sigma_pressure << ' '
        << -law.steady_shear_stress(std::abs(q.gamma_dot), q.phi).trace() / 3 << '\n';
  write_file_atomic(dir + "/plots/mu_i_points.dat", pts.str());
  const constitutive::MuIParameters& p = law.parameters();
  std::ostringstream gp;
  gp << std::setprecision(12) << "set datafile separator whitespace\nset multiplot layout " << (reversal ? "2,2" : "1,2")
     << " title 'mu(I) calibrated on the steady runs'\nset grid\nset key top left\n"
     << "mu(x) = " << p.mu_s << " + (" << p.mu_2 - p.mu_s << ")/(1 + " << p.I_0 << "/x)\n"
     << "set xlabel 'I'\nset ylabel 'mu_e = sigma_xy / p'\nset logscale x\n"
     << "plot 'mu_i_points.dat' using 1:3:2:4 with xyerrorbars pt 7 title 'DEM steady', mu(x) lw 2 title 'mu(I)'\n"
     << "set xlabel 'gamma_dot'\nset ylabel 'p'\nset logscale y\n"
     << "plot 'mu_i_points.dat' using 5:6:7 with yerrorbars pt 7 title 'DEM steady', '' using 5:8 with linespoints lw 2 "
        "title 'mu_i at phi (p ~ gamma_dot^2)'\n";
  if (reversal) {
    const auto& v = *reversal;
    rev << std::setprecision(10);
    for (std::size_t i = 0; i < v.t.size(); ++i)
      rev << v.t[i] << ' ' << v.dem_stress[i][3] << ' ' << v.model_stress[i][3] << '\n';
    write_file_atomic(dir + "/plots/mu_i_reversal.dat", rev.str());
    gp << "unset logscale\nset xlabel 't'\nset ylabel 'sigma_xy'\nset key bottom left\n"
          "plot 'mu_i_reversal.dat' using 1:2 with lines lc rgb 'gray' title 'DEM (held out)', '' using 1:3 with "
          "lines lw 2 title 'mu_i'\n";
  }
  gp << "unset multiplot\n";
  PlotSet plots(dir + "/plots", "plots/");
  plots.plot("mu_i_flow_curve", gp.str());
  return plots.markdown();
}

// mu(I) beside the two laws (docs/model.md, "mu(I) law"): calibrated on the demo's steady runs
// (calibration/mu_i_fit.h), run on the held-out reversals with both definitions of the report:
// calibration/validation.h (the rows of "Model against DEM") and the structure study's metrics
// (the table of the two laws, same window and noise floor). It adds a section and changes no
// other number of the report.
std::string mu_i_section_md(const std::string& dir, const DemoInputs& in, std::ostringstream& term) {
  using namespace calibration;
  std::ostringstream md;
  md << "## mu(I) beside them: a law without memory\n\n";
  std::vector<DemRun> runs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir + "/calibration/runs", ec))
    if (fs::exists(e.path() / "summary.json")) runs.push_back(read_dem_run(e.path().string(), false));
  std::sort(runs.begin(), runs.end(), [](const DemRun& a, const DemRun& b) { return a.dir < b.dir; });
  const StressPart part = stress_part(in.stress_part);
  std::vector<MuIPoint> points;
  for (const auto& r : runs)
    if (r.protocol.kind == "steady") points.push_back(mu_i_point(r, part, in.steady));
  if (points.empty()) return md.str() + "(no steady run under calibration/runs: no mu(I) calibration)\n\n";
  const MuIFit fit = fit_mu_i(points, constitutive::MuIParameters());
  const constitutive::MuIParameters mp = fit.parameters();
  const constitutive::MuI law(mp);
  make_directories(dir + "/mu_i");
  write_file_atomic(dir + "/mu_i/parameters.json", mu_i_json(fit).dump(2) + "\n");
  write_file_atomic(dir + "/mu_i/material.prm",
                    "# the calibrated mu_i law (mu_i/parameters.json): a Material section for grainflow point and flow\n" +
                        prm_block("Material", {{"Model", "mu_i"}, {"Volume fraction", num(in.phi, 12)}},
                                  prm_block("mu_i", {{"mu_s", num(mp.mu_s, 12)},
                                                     {"mu_2", num(mp.mu_2, 12)},
                                                     {"I0", num(mp.I_0, 12)},
                                                     {"phi_max", num(mp.phi_max, 12)},
                                                     {"phi_slope", num(mp.phi_slope, 12)},
                                                     {"grain_diameter", num(mp.grain_diameter, 12)},
                                                     {"grain_density", num(mp.grain_density, 12)}})));
  md << "`mu_i` (I = gamma_dot d sqrt(rho_s/p), mu(I) = mu_s + (mu_2 - mu_s)/(1 + I0/I), phi(I) = phi_max - b I) "
        "calibrated on the steady run(s) of the demo (`calibration/mu_i_fit.h`; `mu_i/parameters.json`, "
        "`mu_i/material.prm`). Held keys (kind assumed) are those these points cannot determine (notes below). At "
        "fixed phi the law has one I for every rate (phi(I) inverted), so its p grows as gamma_dot^2.\n\n"
        "| key | value | kind |\n|---|---|---|\n";
  const std::vector<std::pair<std::string, const Estimate*>> keys = {
      {"mu_s", &fit.friction.mu_s}, {"mu_2", &fit.friction.mu_2}, {"I0", &fit.friction.I_0},
      {"phi_max", &fit.dilatancy.phi_max}, {"phi_slope (b)", &fit.dilatancy.b}};
  for (const auto& [k, e] : keys) md << "| " << k << " | " << pm(*e) << " | " << e->kind << " |\n";
  for (const auto& q : points)
    md << "\nSteady point " << fs::path(q.source).filename().string() << ": I = " << num(q.I) << " +- "
       << num(q.sigma_I, 2) << ", mu_e = " << num(q.mu) << " +- " << num(q.sigma_mu, 2) << ", p = " << num(q.pressure)
       << " +- " << num(q.sigma_pressure, 2) << ".\n";
  md << "\nOn the held-out reversal mu(I) flips sigma_xy at the switch with |sigma_xy| and p unchanged.\n\n";
  md << "| definition | NRMS sxy | NRMS p | noise floor sxy | noise floor p | jump model |\n|---|---|---|---|---|---|\n";
  term << "\nmu_i on the held-out reversal (mu_s " << num(mp.mu_s) << ", I " << num(mp.inertial_number(in.phi))
       << ")\n";
  std::vector<Validation> reversals;
  for (const auto& r : runs) {
    if (r.protocol.kind != "reversal") continue;
    const Validation& v = reversals.emplace_back(validate(r, law, part, "mu_i", true));
    md << "| as \"Model against DEM\" (" << r.label() << ") | " << num(v.nrms_sxy, 3) << " | "
       << num(v.nrms_pressure, 3) << " | " << num(v.floor_sxy, 3) << " | " << num(v.floor_pressure, 3) << " | "
       << num(v.model.jump_fraction, 3) << " |\n";
    term << "  as Model against DEM:    NRMS(sxy) " << num(v.nrms_sxy, 3) << "  NRMS(p) " << num(v.nrms_pressure, 3)
         << "\n";
  }
  if (in.structured) {
    std::vector<StructureRun> sruns;
    for (const auto& r : runs) sruns.push_back(structure_run_of(r, part));
    StructureIntegration integ;
    integ.method = "exact";  // nothing to integrate but phi
    for (const auto& r : average_replicas(sruns)) {
      if (!held_out_protocol(r)) continue;
      ReversalComparison c;
      c.switch_time = r.protocol.switch_time;
      c.shear_rate = r.protocol.shear_rate;
      c.t = r.t;
      c.metric_strain = in.metric_strain;
      c.series.push_back(dem_series(r));
      // mu(I) has no network: no Z to compare (NAN).
      c.series.push_back(model_series("mu_i", law, r, NetworkScale{NAN, 0}, integ));
      compute_metrics(c, r.switch_index);
      const ReversalMetrics& m = c.series[1].metrics;
      md << "| as the two-law table (" << r.label << ", strain 0.." << num(in.metric_strain) << ") | "
         << num(m.nrms_sxy, 3) << " | " << num(m.nrms_p, 3) << " | " << num(c.floor_sxy, 3) << " | "
         << num(c.floor_p, 3) << " | |\n";
      term << "  as the two-law table:    NRMS(sxy) " << num(m.nrms_sxy, 3) << "  NRMS(p) " << num(m.nrms_p, 3) << "\n";
    }
  }
  for (const auto& n : fit.notes) md << "\nNote: " << n << "\n";
  md << "\n" << mu_i_plot_md(dir, fit, law, reversals.empty() ? nullptr : &reversals.front());
  return md.str() + "\n";
}

}  // namespace

DemoReport write_demo_report(const DemoInputs& in) {
  DemoReport rep;
  const std::string dir = in.dir;
  const auto params = constitutive::read_parameters_file(dir + "/calibration/parameters.json");
  const constitutive::CalibrationPoint* point = nullptr;
  for (const auto& p : params.points)
    if (!point || std::abs(p.gamma_dot - in.shear_rate) < std::abs(point->gamma_dot - in.shear_rate)) point = &p;

  std::ostringstream md, term;
  md << "# grainflow demo: " << in.title << "\n\n";
  md << "Scene: " << in.scene_file << ". DEM shear rate " << num(in.shear_rate) << ", switch at t = "
     << num(in.switch_time) << ", end at t = " << num(in.end_time) << ", phi = " << num(in.phi)
     << ". Whole chain in " << num(in.run_seconds, 3) << " s.\n\n";
  if (!in.reductions.empty()) md << "**Reduced against the paper:** " << in.reductions << ".\n\n";
  md << "The chain: `grainflow calibrate` ran the DEM (steady, cessation and reversal runs from the same "
        "initial state and seed, so the branches share the steady history) and calibrated the Zhang-Rauenzahn "
        "model on the steady and cessation runs; the **reversal was held out**. `grainflow point` and "
        "`grainflow flow` then ran the calibrated model (coefficient law `table` reading "
        "`calibration/parameters.json`). Every step's scene is in `scenes/`.\n\n";

  // Parameters.
  md << "## Calibrated parameters (" << params.fit_mode << " fit, " << params.stress << " stress)\n\n";
  term << "\n== grainflow demo: " << in.title << " ==\n";
  if (point) {
    md << "| quantity | value |\n|---|---|\n";
    const std::vector<std::pair<std::string, const constitutive::Estimate*>> rows = {
        {"tau_p", &point->tau_p}, {"tau_f", &point->tau_f}, {"c1", &point->c[0]},
        {"c2", &point->c[1]},     {"c3", &point->c[2]},     {"c4", &point->c[3]}};
    term << "state phi = " << num(point->phi) << ", gamma_dot = " << num(point->gamma_dot) << "\n";
    for (const auto& [name, e] : rows) {
      md << "| " << name << " | " << pm(*e) << " |\n";
      term << "  " << std::left << std::setw(7) << name << pm(*e) << "\n";
    }
    md << "| tau_f used by the model | " << num(point->tau_f_model) << " |\n\n";
    if (!point->tau_f_model_note.empty()) md << point->tau_f_model_note << "\n\n";
  }

  // Held-out comparison.
  const auto val = read_text_csv(dir + "/calibration/validation.csv");
  md << "## Model against DEM\n\n"
        "NRMS = RMS(model - DEM) / RMS(DEM) over the branch after the switch. Jump: change of sigma_xy at the "
        "switch as a fraction of its steady value. Residual: sigma_xy at the end of the cessation branch over its "
        "steady value.\n\n";
  md << "| protocol | fit mode | held out | NRMS sxy | NRMS syy | NRMS p | jump DEM | jump model | zero-crossing "
        "strain DEM | model | residual DEM | model |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  term << "\nprotocol   mode       held-out  NRMS(sxy)  NRMS(p)   jump DEM/model    zero-cross DEM/model  "
          "residual DEM/model\n";
  for (const auto& r : val) {
    const std::string proto = r.count("protocol") ? r.at("protocol") : "?";
    const std::string mode = r.count("mode") ? r.at("mode") : "?";
    const bool held = r.count("held_out") && r.at("held_out") == "1";
    md << "| " << proto << " | " << mode << " | " << (held ? "yes" : "no") << " | " << num(cell(r, "nrms_sxy"), 3)
       << " | " << num(cell(r, "nrms_syy"), 3) << " | " << num(cell(r, "nrms_pressure"), 3) << " | "
       << num(cell(r, "dem_jump_fraction"), 3) << " | " << num(cell(r, "model_jump_fraction"), 3) << " | "
       << num(cell(r, "dem_zero_crossing_strain"), 3) << " | " << num(cell(r, "model_zero_crossing_strain"), 3)
       << " | " << num(cell(r, "dem_residual_fraction"), 3) << " | " << num(cell(r, "model_residual_fraction"), 3)
       << " |\n";
    term << std::left << std::setw(11) << proto << std::setw(11) << mode << std::setw(10) << (held ? "yes" : "no")
         << std::setw(11) << num(cell(r, "nrms_sxy"), 3) << std::setw(10) << num(cell(r, "nrms_pressure"), 3)
         << std::setw(18) << (num(cell(r, "dem_jump_fraction"), 3) + "/" + num(cell(r, "model_jump_fraction"), 3))
         << std::setw(22)
         << (num(cell(r, "dem_zero_crossing_strain"), 3) + "/" + num(cell(r, "model_zero_crossing_strain"), 3))
         << (num(cell(r, "dem_residual_fraction"), 3) + "/" + num(cell(r, "model_residual_fraction"), 3)) << "\n";
  }
  if (in.structured) md << structure_section_md(dir, in, term);
  try {
    md << mu_i_section_md(dir, in, term);
  } catch (const std::exception& e) {  // the rest of the report stands without it
    md << "## mu(I) beside them\n\nNot calibrated: " << e.what() << "\n\n";
  }
  md << "\nThe calibration's own report, with every number and its uncertainty: "
        "[calibration/report.md](calibration/report.md).\n\n";
  md << "## Plots\n\n";
  for (const auto& png : pngs_under(dir, "calibration/plots")) md << "![" << png << "](" << png << ")\n\n";

  // Continuum flows.
  make_directories(dir + "/plots");
  PlotSet plots(dir + "/plots", "plots/");
  std::vector<double> times;
  if (write_profile_data(dir + "/flow_planar_reversal/profiles.csv", dir + "/plots/planar_profiles.dat", times, "y")) {
    std::ostringstream gp;
    gp << "set datafile separator whitespace\n"
          "set multiplot layout 1,2 "
          "title 'Planar Couette through a reversal (calibrated model)'\n"
          "set xlabel 'u / U'\nset ylabel 'y / H'\nset key top left\n";
    double H = 1, U = 1;
    {
      const auto t = CsvTable::read(dir + "/flow_planar_reversal/profiles.csv");
      for (double y : t.column("y")) H = std::max(H, y);
      for (double u : t.column("u")) U = std::max(U, std::abs(u));
    }
    gp << "plot ";
    for (std::size_t i = 0; i < times.size(); ++i)
      gp << (i ? ", " : "") << "'planar_profiles.dat' index " << i << " using ($2/" << U << "):($1/" << H
         << ") with lines lw 2 title '"
         << (times[i] < in.switch_time ? std::string("steady, before the switch")
                                       : "reversed strain " + num(in.shear_rate * (times[i] - in.switch_time), 2))
         << "'";
    gp << "\nset xlabel 'sigma_xy'\nplot ";
    for (std::size_t i = 0; i < times.size(); ++i)
      gp << (i ? ", " : "") << "'planar_profiles.dat' index " << i << " using 4:($1/" << H
         << ") with lines lw 2 notitle";
    gp << "\nunset multiplot\n";
    plots.plot("planar_reversal_profiles", gp.str());
  }
  times.clear();
  if (write_profile_data(dir + "/flow_cylindrical_reversal/profiles.csv", dir + "/plots/cyl_profiles.dat", times,
                         "r")) {
    std::ostringstream gp;
    gp << "set format y '%g'\n"
          "set datafile separator whitespace\nset multiplot layout 1,2 title "
          "'Cylindrical Couette (inner wall moving): shear band'\nset xlabel 'r'\nset ylabel 'u_theta'\n"
          "plot 'cyl_profiles.dat' index 0 using 1:2 with lines lw 2 title 'steady, before the switch'\n"
          "set ylabel '|gamma_dot| (local shear rate)'\nset logscale y\n"
          "plot 'cyl_profiles.dat' index 0 using 1:(abs($3)) with lines lw 2 title 'steady, before the switch'\n"
          "unset multiplot\n";
    plots.plot("cylindrical_shear_band", gp.str());
  }
  md << plots.markdown();

  md << "## Files\n\n- `calibration/`: parameters.json, validation.csv, report.md, plots/, runs/ (the DEM runs)\n"
        "- `point_reversal/`, `point_cessation/`: the material point (point.csv, summary.json)\n"
        "- `calibration/structure.md`, `structure.prm`, `structure_comparison.csv`: the structured_zr fit and the "
        "two-law comparison (when Structure/Fit is on)\n"
        "- `mu_i/`: parameters.json and material.prm of the mu(I) law calibrated on the steady runs\n"
        "- `flow_*/`: Couette flows (wall.csv, profiles.csv, VTU/PVD for ParaView)\n- `scenes/`: every step's scene "
        "file; rerun one with e.g. `grainflow flow scenes/flow_planar_reversal.prm -o flow_planar_reversal`\n";
  write_file_atomic(dir + "/report.md", md.str());
  rep.terminal_table = term.str();
  return rep;
}

}  // namespace grainflow::app
