#include "app/calibrate/report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "app/calibrate/pipeline.h"
#include "calibration/model_series.h"
#include "common/io.h"
#include "common/plot.h"

namespace grainflow::calibration {
namespace {

std::string f(double v, int p = 4) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::setprecision(p) << v;
  return s.str();
}

std::string pm(const Estimate& e, int p = 4) {
  if (e.kind == "lower_bound") return "> " + f(e.value, p);
  if (e.kind == "assumed") return f(e.value, p) + " (assumed)";
  if (e.kind == "exact" || e.kind == "fixed") return f(e.value, p) + " (" + e.kind + ")";
  return f(e.value, p) + " ± " + f(e.sigma, 2) + (e.kind == "at_bound" ? " (at bound)" : "");
}

std::string base(const std::string& dir) { return std::filesystem::path(dir).filename().string(); }

}  // namespace

void write_validation_csv(const CalibrationResult& r, const std::string& path) {
  std::ostringstream out;
  out << "phi,gamma_dot,protocol,mode,held_out,nrms_sxy,nrms_syy,nrms_pressure,floor_sxy,floor_syy,floor_pressure,dem_jump_fraction,model_jump_fraction,"
         "dem_zero_crossing_strain,model_zero_crossing_strain,dem_half_rebuild_strain,model_half_rebuild_strain,"
         "dem_residual_fraction,model_residual_fraction,"
         "dem_pressure_min_fraction,model_pressure_min_fraction,dem_Z_min_fraction,run\n";
  out << std::setprecision(8);
  auto n = [](double v) {
    std::ostringstream s;
    s << std::setprecision(8) << v;
    return std::isnan(v) ? std::string() : s.str();  // undefined (a reversal never half rebuilt): empty
  };
  for (const auto& v : r.validations)
    out << n(v.phi) << ',' << n(v.gamma_dot) << ',' << v.kind << ',' << v.mode << ',' << (v.held_out ? 1 : 0) << ','
        << n(v.nrms_sxy) << ',' << n(v.nrms_syy) << ',' << n(v.nrms_pressure) << ',' << n(v.floor_sxy) << ','
        << n(v.floor_syy) << ',' << n(v.floor_pressure) << ',' << n(v.dem.jump_fraction) << ','
        << n(v.model.jump_fraction) << ',' << n(v.dem.zero_crossing_strain) << ',' << n(v.model.zero_crossing_strain)
        << ',' << n(v.dem.half_rebuild_strain) << ',' << n(v.model.half_rebuild_strain) << ',' << n(v.dem.residual_fraction) << ',' << n(v.model.residual_fraction) << ','
        << n(v.dem.pressure_min_fraction) << ',' << n(v.model.pressure_min_fraction) << ',' << n(v.Z_min_fraction)
        << ',' << v.run << '\n';
  write_file_atomic(path, out.str());
}

std::vector<std::string> write_plots(const CalibrationResult& r, const std::string& dir, std::string& note) {
  const std::string pdir = dir + "/plots";
  make_directories(pdir);
  PlotSet plots(pdir, "plots/");
  const bool have_gnuplot = !png_terminal().empty();
  auto plot = [&](const std::string& name, const std::string& script) {
    if (have_gnuplot) plots.plot(name, script);
  };
  // Validation runs: DEM and model on the same axes (sxy, syy, pressure) and the DEM Z.
  // One plot per run with every mode's model.
  std::map<std::string, std::vector<const Validation*>> by_run;
  for (const auto& v : r.validations) by_run[v.run].push_back(&v);
  int k = 0;
  for (const auto& [run, vs] : by_run) {
    const std::string name = "validation_" + std::to_string(k++) + "_" + vs[0]->kind;
    {
      std::vector<std::string> cols = {"t", "dem_sxy", "dem_syy", "dem_p", "Z"};
      for (const auto* v : vs) {
        cols.push_back(v->mode + "_sxy");
        cols.push_back(v->mode + "_syy");
        cols.push_back(v->mode + "_p");
      }
      CsvWriter csv(pdir + "/" + name + ".csv", cols, 10);
      const auto& v0 = *vs[0];
      for (std::size_t i = 0; i < v0.t.size(); ++i) {
        const Vec6& d = v0.dem_stress[i];
        std::vector<double> row = {v0.t[i], d[3], d[1], -(d[0] + d[1] + d[2]) / 3, v0.Z[i]};
        for (const auto* v : vs) {
          const Vec6& m = v->model_stress[i];
          row.push_back(m[3]);
          row.push_back(m[1]);
          row.push_back(-(m[0] + m[1] + m[2]) / 3);
        }
        csv.row(row);
      }
      csv.close();
    }
    std::ostringstream gp;
    gp << "set multiplot layout 3,1 title '" << vs[0]->kind << " at phi = " << f(vs[0]->phi) << ", gamma_dot = "
       << f(vs[0]->gamma_dot) << " (" << base(run) << ")'\nset key outside right\nset xlabel 't'\n";
    const char* what[3] = {"sigma_xy", "sigma_yy", "pressure"};
    for (int c = 0; c < 3; ++c) {
      gp << "set ylabel '" << what[c] << "'\n";
      if (c == 0) gp << "set y2label 'Z (DEM)'\nset y2tics\n";
      else gp << "unset y2label\nunset y2tics\n";
      gp << "plot '" << name << ".csv' every ::1 using 1:" << 2 + c << " with lines lc rgb '#777777' title 'DEM'";
      for (std::size_t j = 0; j < vs.size(); ++j)
        gp << ", '' every ::1 using 1:" << 6 + 3 * j + c << " with lines lw 2 title 'model (" << vs[j]->mode << ")'";
      if (c == 0) gp << ", '' every ::1 using 1:5 axes x1y2 with lines lc rgb '#88bb88' title 'Z'";
      gp << "\n";
    }
    gp << "unset multiplot\n";
    plot(name, gp.str());
  }
  // Start-up fits and age tails per state.
  for (std::size_t s = 0; s < r.states.size(); ++s) {
    const StatePoint& st = r.states[s];
    const std::string sname = "state_" + std::to_string(s);
    if (st.tail) {
      const DemRun* src = !st.steady_runs.empty() ? st.steady_runs[0] : st.cessation_runs[0];
      if (src->ages) {
        const auto& h = *src->ages;
        // Densities (count / bin width): bins widen with age, and an exponential is a line.
        CsvWriter csv(pdir + "/" + sname + "_ages.csv", {"age_mid", "live_density", "fit_density"}, 10);
        csv.allow_undefined("fit_density");  // empty below the tail fit's first bin
        for (std::size_t i = 0; i < h.lo.size(); ++i) {
          if (!std::isfinite(h.hi[i])) continue;
          const double a = h.lo[i] - st.tail->tail_start, b = h.hi[i] - st.tail->tail_start;
          const double fit = i >= st.tail->first_bin
                                 ? st.tail->amplitude * (std::exp(-a / st.tail->tau) - std::exp(-b / st.tail->tau))
                                 : NAN;
          const double w = h.hi[i] - h.lo[i];
          csv.row({0.5 * (h.lo[i] + h.hi[i]), h.live[i] / w, fit / w});
        }
        csv.close();
        std::ostringstream gp;
        gp << "set size 1,1\nset logscale y\nset xlabel 'contact age'\nset ylabel 'live contacts per unit age (count / bin width)'\n"
           << "set title 'age tail at phi = " << f(st.phi) << ", gamma_dot = " << f(st.gamma_dot) << ": tau_p = "
           << f(st.tail->tau) << " +- " << f(st.tail->sigma, 2) << " (tail from " << f(st.tail->tail_start) << ")'\n"
           << "set arrow from " << st.tail->tail_start << ", graph 0 to " << st.tail->tail_start
           << ", graph 1 nohead dt 2\n"
           << "plot '" << sname << "_ages.csv' every ::1 using 1:($2>0?$2:1/0) with points pt 7 ps 0.6 title 'DEM "
           << "(" << base(src->dir) << ")', '' every ::1 using 1:3 with lines lw 2 title 'exponential tail fit'\n";
        plot(sname + "_ages", gp.str());
      }
    }
    if (!st.steady_runs.empty() || !st.cessation_runs.empty()) {
      const DemRun& run = !st.steady_runs.empty() ? *st.steady_runs[0] : *st.cessation_runs[0];
      std::vector<std::string> cols = {"t", "dem_sxy", "dem_syy"};
      std::vector<std::vector<Vec6>> models;
      std::vector<std::string> labels;
      if (r.have_steady) {
        models.push_back(model_series(*point_model(st.steady_point, r.steady_parameters.gamma_min), protocol_of(run),
                                      st.phi, run.stress.t, run.protocol.switch_index));
        labels.push_back("steady");
      }
      if (st.transient) {
        models.push_back(model_series(*point_model(st.transient->point, r.transient_parameters.gamma_min),
                                      protocol_of(run), st.phi, run.stress.t, run.protocol.switch_index));
        labels.push_back("transient");
      }
      for (const auto& l : labels) cols.push_back(l + "_sxy"), cols.push_back(l + "_syy");
      CsvWriter csv(pdir + "/" + sname + "_fit.csv", cols, 10);
      for (std::size_t i = 0; i < run.stress.size(); ++i) {
        const Vec6 d = run.stress.stress(i, r.settings.part);
        std::vector<double> row = {run.stress.t[i], d[3], d[1]};
        for (const auto& m : models) row.push_back(m[i][3]), row.push_back(m[i][1]);
        csv.row(row);
      }
      csv.close();
      std::ostringstream gp;
      gp << "set multiplot layout 2,1 title 'fitted run " << base(run.dir) << " (" << run.protocol.kind << ")'\n"
         << "set key outside right\nset xlabel 't'\n";
      for (int c = 0; c < 2; ++c) {
        gp << "set ylabel '" << (c == 0 ? "sigma_xy" : "sigma_yy") << "'\nplot '" << sname
           << "_fit.csv' every ::1 using 1:" << 2 + c << " with lines lc rgb '#777777' title 'DEM'";
        for (std::size_t j = 0; j < labels.size(); ++j)
          gp << ", '' every ::1 using 1:" << 4 + 2 * j + c << " with lines lw 2 title 'model (" << labels[j] << ")'";
        gp << "\n";
      }
      gp << "unset multiplot\n";
      plot(sname + "_fit", gp.str());
    }
  }
  // Sweep: tau_p gamma_dot and c_i against gamma_dot.
  if (r.states.size() > 1) {
    const ParametersFile& pf = r.primary();
    CsvWriter csv(pdir + "/sweep.csv", {"phi", "gamma_dot", "tau_p", "tau_p_sigma", "kappa", "kappa_sigma", "c1", "c1s",
                                        "c2", "c2s", "c3", "c3s", "c4", "c4s"},
                  10);
    for (const auto& q : pf.points)
      csv.row({q.phi, q.gamma_dot, q.tau_p.value, q.tau_p.sigma, q.tau_p.value * q.gamma_dot, q.tau_p.sigma * q.gamma_dot,
               q.c[0].value, q.c[0].sigma, q.c[1].value, q.c[1].sigma, q.c[2].value, q.c[2].sigma, q.c[3].value,
               q.c[3].sigma});
    csv.close();
    std::ostringstream gp;
    gp << "set multiplot layout 3,2 title 'calibrated coefficients over the sweep (" << pf.fit_mode << ")'\n"
       << "set logscale x\nset xlabel 'gamma_dot'\nunset key\n"
       << "set ylabel 'tau_p gamma_dot'\nplot 'sweep.csv' every ::1 using 2:5:6 with yerrorbars pt 7\n"
       << "set logscale y\nset ylabel 'tau_p'\nplot 'sweep.csv' every ::1 using 2:3:4 with yerrorbars pt 7\nunset logscale y\n";
    for (int c = 0; c < 4; ++c)
      gp << "set ylabel 'c" << c + 1 << "'\nplot 'sweep.csv' every ::1 using 2:" << 7 + 2 * c << ":" << 8 + 2 * c
         << " with yerrorbars pt 7\n";
    gp << "unset multiplot\n";
    plot("sweep", gp.str());
  }
  note = have_gnuplot ? plots.note()
                      : "gnuplot with a PNG terminal was not found: the plots were skipped (the data files are in plots/)";
  return plots.pngs();
}

std::string report_markdown(const CalibrationResult& r, const std::vector<std::string>& plots,
                            const std::string& plot_note, const std::map<std::string, std::string>& provenance) {
  std::ostringstream m;
  const FitSettings& s = r.settings;
  m << "# Calibration report\n\n";
  for (const auto& [k, v] : provenance) m << "- " << k << ": `" << v << "`\n";
  m << "- fit mode: " << s.mode << "; stress fitted: " << s.stress_name
    << "; steady window: " << (s.steady.start_strain < 0 ? std::string("automatic (MSER-5)") : "from strain " + f(s.steady.start_strain))
    << ", " << s.steady.blocks << " blocks, drift tolerance " << f(s.steady.drift_z) << " standard errors\n"
    << "- table law rest rule: coefficients at gamma_eq < gamma_min = " << f(r.primary().gamma_min)
    << " are those at gamma_min\n\n";

  m << "## Steady state (block averages, ± one standard error)\n\n"
    << "| phi | gamma_dot | runs | window t | sigma_xy | sigma_yy | pressure | Z | drift z (xy, yy) | inefficiency |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& st : r.states) {
    const auto se = st.steady.se();
    m << "| " << f(st.phi) << " | " << f(st.gamma_dot) << " | " << st.windows.size() << " | " << f(st.windows[0].t_begin)
      << "–" << f(st.windows[0].t_end) << " | " << f(st.steady.mean[3]) << " ± " << f(se[3], 2) << " | "
      << f(st.steady.mean[1]) << " ± " << f(se[1], 2) << " | " << f(st.steady.pressure()) << " | " << f(st.steady.Z)
      << " ± " << f(st.steady.Z_se, 2) << " | " << f(st.windows[0].drift_z_sxy, 2) << ", "
      << f(st.windows[0].drift_z_syy, 2) << " | " << f(st.inefficiency, 3) << " |\n";
  }
  m << "\n## tau_p (exponential tail of the contact ages) and tau_f\n\n"
    << "| phi | gamma_dot | tau_p (live ages) | 95 % interval | tail from | tail counts | D/dof | tau_p (ended) | "
       "tau_p gamma_dot | tau_f | tau_f used by the model |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& st : r.states) {
    const auto& p = st.steady_point;
    m << "| " << f(st.phi) << " | " << f(st.gamma_dot) << " | " << pm(p.tau_p) << " | "
      << (st.tail ? "[" + f(st.tail->ci_lo) + ", " + f(st.tail->ci_hi) + "]" : "-") << " | "
      << (st.tail ? f(st.tail->tail_start) : "-") << " | " << (st.tail ? f(st.tail->counts, 6) : "-") << " | "
      << (st.tail ? f(st.tail->deviance / std::max(1, st.tail->dof), 3) : "-") << " | "
      << (st.tail_ended ? pm(p.tau_p_ended) : "-") << " | " << f(p.tau_p.value * st.gamma_dot) << " ± "
      << f(p.tau_p.sigma * st.gamma_dot, 2) << " | " << pm(p.tau_f) << " | " << f(p.tau_f_model) << " |\n";
  }
  m << "\n";
  for (const auto& st : r.states) m << "- phi = " << f(st.phi) << ", gamma_dot = " << f(st.gamma_dot) << ": " << st.tau_f.note << "\n";

  m << "\n## c1..c4 (± one sigma)\n\n| phi | gamma_dot | mode | c1 | c2 | c3 | c4 | tau_p | chi2/dof | notes |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& st : r.states) {
    if (r.have_steady) {
      const auto& p = st.steady_point;
      m << "| " << f(st.phi) << " | " << f(st.gamma_dot) << " | steady | " << pm(p.c[0]) << " | " << pm(p.c[1]) << " | "
        << pm(p.c[2]) << " | " << pm(p.c[3]) << " | " << pm(p.tau_p) << " | - | exact inversion |\n";
    }
    if (st.transient) {
      const auto& p = st.transient->point;
      m << "| " << f(st.phi) << " | " << f(st.gamma_dot) << " | transient | " << pm(p.c[0]) << " | " << pm(p.c[1])
        << " | " << pm(p.c[2]) << " | " << pm(p.c[3]) << " | " << pm(p.tau_p) << " | " << f(st.transient->chi2_per_dof, 3)
        << " | " << st.transient->lsq.message << ", " << st.transient->lsq.iterations << " iterations, inefficiency "
        << f(st.transient->inefficiency, 3) << ", " << st.transient->runs.size() << " runs |\n";
    }
  }
  const ParametersFile& pf = r.primary();
  if (!pf.laws.empty()) {
    m << "\n## Laws over gamma_eq (q = sign A gamma_eq^n, " << pf.fit_mode << " coefficients)\n\n"
      << "| quantity | phi | sign A | n ± sigma | gamma range | points | chi2/dof |\n|---|---|---|---|---|---|---|\n";
    for (const auto& l : pf.laws)
      m << "| " << l.quantity << " | " << f(l.phi) << " | " << f(l.sign * l.prefactor) << " (σ ln A " << f(l.sigma_ln_prefactor, 2)
        << ") | " << f(l.exponent) << " ± " << f(l.sigma_exponent, 2) << " | " << f(l.gamma_lo) << "–" << f(l.gamma_hi)
        << " | " << l.points << " | " << f(l.chi2_per_dof, 3) << " |\n";
    if (!r.rate_indices.empty()) {
      m << "\nSeed-004 rate index c (sigma ~ gamma_dot^(2c); 0 solid-like, 1 gas-like): ";
      for (const auto& ri : r.rate_indices)
        m << ri.component << " " << f(ri.c, 3) << " ± " << f(ri.sigma, 2) << " (phi " << f(ri.phi) << "); ";
      m << "\n";
    }
  }
  m << "\n## Validation: model with calibrated parameters against DEM\n\n"
    << "NRMS = RMS(model - DEM) after the switch / RMS(DEM) in the steady second half before it. Jump: sigma_xy at the first sample after the switch minus "
       "the steady value, as a fraction of the steady value. Reversal runs are held out of every fit; cessation runs "
       "are held out of the steady fit only.\n\n"
    << "Noise floor: the NRMS of the DEM about its own steady mean before the switch (what a perfect mean-field "
       "model would score against the DEM fluctuations).\n\n"
    << "| protocol | phi | gamma_dot | mode | held out | NRMS sxy (floor) | NRMS syy (floor) | NRMS p (floor) | jump DEM | "
       "jump model | zero-crossing strain DEM | zero-crossing model | residual DEM | residual model | p_min/p DEM | "
       "p_min/p model | Z_min/Z DEM |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& v : r.validations)
    m << "| " << v.kind << " | " << f(v.phi) << " | " << f(v.gamma_dot) << " | " << v.mode << " | "
      << (v.held_out ? "yes" : "no") << " | " << f(v.nrms_sxy, 3) << " (" << f(v.floor_sxy, 2) << ") | "
      << f(v.nrms_syy, 3) << " (" << f(v.floor_syy, 2) << ") | " << f(v.nrms_pressure, 3) << " ("
      << f(v.floor_pressure, 2) << ") | " << f(v.dem.jump_fraction, 3) << " | " << f(v.model.jump_fraction, 3) << " | "
      << f(v.dem.zero_crossing_strain, 3) << " | " << f(v.model.zero_crossing_strain, 3) << " | "
      << f(v.dem.residual_fraction, 3) << " | " << f(v.model.residual_fraction, 3) << " | "
      << f(v.dem.pressure_min_fraction, 3) << " | " << f(v.model.pressure_min_fraction, 3) << " | "
      << f(v.Z_min_fraction, 3) << " |\n";
  // Verdict on the reversal.
  double best = INFINITY;
  std::string best_mode;
  std::map<std::string, std::pair<double, int>> by_mode;
  for (const auto& v : r.validations)
    if (v.kind == "reversal") by_mode[v.mode].first += v.nrms_sxy, by_mode[v.mode].second++;
  m << "\n";
  if (by_mode.empty()) {
    m << "**No reversal run: the calibration has not been judged on a held-out protocol.**\n";
  } else {
    for (const auto& [mode, acc] : by_mode) {
      const double mean = acc.first / acc.second;
      m << "- mean NRMS of sigma_xy on the reversal, " << mode << " parameters: " << f(mean, 3) << "\n";
      if (mean < best) best = mean, best_mode = mode;
    }
    if (by_mode.size() > 1) {
      double worst = 0;
      for (const auto& [mode, acc] : by_mode) worst = std::max(worst, acc.first / acc.second);
      if (worst - best < 0.01 * best)
        m << "- the two modes predict the reversal equally well (NRMS within 1 %).\n";
      else
        m << "- the **" << best_mode << "** parameters predict the reversal better.\n";
    }
    for (const auto& v : r.validations) {
      if (v.kind != "reversal") continue;
      m << "- " << v.mode << ", gamma_dot = " << f(v.gamma_dot) << ": at the first sample after the reversal DEM sigma_xy has "
        << "dropped by " << f(-100 * v.dem.jump_fraction, 3) << " % of its steady value, the model by "
        << f(-100 * v.model.jump_fraction, 3) << " % (the c4 jump and what relaxes within one sample); zero crossing at strain "
        << f(v.dem.zero_crossing_strain, 3) << " (DEM) vs " << f(v.model.zero_crossing_strain, 3)
        << " (model); half of the reversed steady stress rebuilt at strain " << f(v.dem.half_rebuild_strain, 3)
        << " (DEM) vs " << f(v.model.half_rebuild_strain, 3) << " (model). Through the reversal the DEM coordination "
        << "number falls to " << f(v.Z_min_fraction, 3) << " of its steady value (at strain " << f(v.Z_min_strain, 3)
        << ") and the DEM pressure to " << f(v.dem.pressure_min_fraction, 3) << " of its steady value (model "
        << f(v.model.pressure_min_fraction, 3) << ").\n";
      // A single relaxation mode: the drop is c4 g (one number) and the rebuild runs on tau.
      const double drop_err = std::abs(v.model.jump_fraction - v.dem.jump_fraction) / std::max(1e-12, std::abs(v.dem.jump_fraction));
      const double rebuild_err = std::abs(v.model.half_rebuild_strain - v.dem.half_rebuild_strain) /
                                 std::max(1e-12, std::abs(v.dem.half_rebuild_strain));
      if (drop_err > 0.25 || rebuild_err > 0.25 || std::isnan(rebuild_err))
        m << "  **The single-mode model does not reproduce both the fast drop and the rebuild** here: drop off by "
          << f(100 * drop_err, 3) << " %, half-rebuild strain off by " << f(100 * rebuild_err, 3)
          << " %. A second, short relaxation mode (binary contacts, seed 003) is not part of this model.\n";
      else
        m << "  The single-mode model reproduces the drop (within " << f(100 * drop_err, 2) << " %) and the rebuild (within "
          << f(100 * rebuild_err, 2) << " %).\n";
    }
  }
  if (!r.notes.empty() || std::any_of(r.states.begin(), r.states.end(), [](const StatePoint& s) { return !s.notes.empty(); })) {
    m << "\n## Notes\n\n";
    for (const auto& n : r.notes) m << "- " << n << "\n";
    for (const auto& st : r.states)
      for (const auto& n : st.notes) m << "- phi = " << f(st.phi) << ", gamma_dot = " << f(st.gamma_dot) << ": " << n << "\n";
  }
  m << "\n## Plots\n\n";
  if (!plot_note.empty()) m << plot_note << "\n\n";
  for (const auto& p : plots) m << "![" << p << "](" << p << ")\n\n";
  return m.str();
}

void write_calibration(const CalibrationResult& result, const std::string& dir,
                       const std::map<std::string, std::string>& provenance, bool plots) {
  make_directories(dir);
  ParametersFile primary = result.primary();
  primary.provenance = provenance;
  write_parameters_file(dir + "/parameters.json", primary);
  if (result.have_steady && result.have_transient) {
    ParametersFile t = result.transient_parameters;
    t.provenance = provenance;
    write_parameters_file(dir + "/parameters_transient.json", t);
  }
  write_validation_csv(result, dir + "/validation.csv");
  std::string note;
  std::vector<std::string> pngs;
  if (plots) pngs = write_plots(result, dir, note);
  else note = "plots not requested (Fit/Plots = false)";
  write_file_atomic(dir + "/report.md", report_markdown(result, pngs, note, provenance));
}

}  // namespace grainflow::calibration
