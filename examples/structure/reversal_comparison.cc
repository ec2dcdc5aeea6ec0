// Held-out shear reversal of the seed-003 dry case (phi = 0.6, mu = 0.3, e = 0.8,
// gamma_dot = 0.1): DEM against the ZR law and the structured_zr law.
//
//   reversal_comparison --run-dem OUT [--switch 100] [--after 40] [--particles 864]
//   reversal_comparison --dirs STEADY CESSATION REVERSAL --out OUT
//
// 1. DEM (dem::run, or existing run directories): start-up from the FCC initial state
//    (the engine's only preparation) to steady shear, a cessation and a reversal at the
//    same switch time; Statistics stress, pressure, fabric, ages.
// 2. ZR law: calibration/calibrate_runs in steady mode on the steady and cessation runs
//    (steady inversion, tau_p from the age tail, rest rule); the table law it gives.
// 3. structured_zr: the same coefficient law; beta, a_s, k_b, k_d, Z_ss fitted by
//    calibration/structure_fit to the steady (start-up) and cessation runs with Z and fabric
//    in the objective; zeta_0 = Z(0)/Z_ss of the start-up.
// 4. The reversal run, not used by either fit: NRMS of sigma_xy, p, Z after the switch,
//    strain to the zero crossing, depth and strain of the pressure minimum, strain to 90 %
//    rebuild of p and Z; OUT/comparison.csv with the three series, OUT/comparison.md.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "calibration/calibrate.h"
#include "calibration/structure_fit.h"
#include "calibration/validation.h"
#include "constitutive/coefficient_laws/table.h"
#include "constitutive/structure/structured_zr.h"
#include "constitutive/zhang_rauenzahn.h"
#include "dem/api.h"

using namespace grainflow;
using namespace grainflow::calibration;
using namespace grainflow::constitutive;

namespace {

std::string run_dem(const std::string& dir, const std::string& protocol, double g, double t_switch, double end,
                    long n) {
  dem::SceneConfig s;
  s.particles.number = n;
  s.particles.volume_fraction = 0.6;
  s.contact.law = "parallel";
  s.contact.restitution = 0.8;
  s.contact.friction = 0.3;
  s.shear.protocol = protocol;
  s.shear.shear_rate = g;
  s.shear.switch_time = t_switch;
  s.shear.end_time = end;
  s.run.sample_interval = 0.1;
  s.run.statistics = {"stress", "pressure", "fabric", "ages"};
  s.run.seed = 1;
  if (std::filesystem::exists(dir + "/summary.json")) {
    std::fprintf(stderr, "reusing %s\n", dir.c_str());
    return dir;
  }
  dem::RunOptions o;
  o.progress = false;
  const auto r = dem::run(s, dir, o);
  std::fprintf(stderr, "%s: %ld steps, %.1f s, %.3f us/particle-step\n", dir.c_str(), r.steps, r.wall_seconds,
               r.us_per_particle_step);
  return dir;
}

double pressure_of(const Vec6& s) { return -(s[0] + s[1] + s[2]) / 3; }
double fabric_magnitude(const Vec6& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + 2 * (a[3] * a[3] + a[4] * a[4] + a[5] * a[5]));
}
double fabric_angle(const Vec6& a) { return 0.5 * std::atan2(2 * a[3], a[0] - a[1]) * 180 / M_PI; }

/// RMS(model - dem) / RMS(dem) over [k0, end).
double nrms(const std::vector<double>& m, const std::vector<double>& d, std::size_t k0) {
  double e = 0, s = 0;
  for (std::size_t i = k0; i < d.size(); ++i) e += (m[i] - d[i]) * (m[i] - d[i]), s += d[i] * d[i];
  return std::sqrt(e / s);
}

/// Strain after the switch at which x (5-sample running mean) first reaches
/// x_min + 0.9 (x_ss - x_min) after its minimum; x_ss the mean over the 5 % before the switch.
struct Rebuild {
  double ss = NAN, min = NAN, min_strain = NAN, strain90 = NAN;
};
Rebuild rebuild(const std::vector<double>& t, const std::vector<double>& x, std::size_t k0, double t_s, double g) {
  Rebuild r;
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < k0; ++i)
    if (t[i] >= t_s - 0.05 * t_s) sum += x[i], ++n;
  r.ss = sum / n;
  const auto m = running_mean(x, k0, 5);
  std::size_t imin = k0;
  for (std::size_t i = k0; i < x.size(); ++i)
    if (m[i] < m[imin]) imin = i;
  r.min = m[imin];
  r.min_strain = std::abs(g) * (t[imin] - t_s);
  for (std::size_t i = imin; i < x.size(); ++i)
    if (m[i] >= r.min + 0.9 * (r.ss - r.min)) {
      r.strain90 = std::abs(g) * (t[i] - t_s);
      break;
    }
  return r;
}

double zero_crossing(const std::vector<double>& t, const std::vector<double>& sxy, std::size_t k0, double t_s, double g) {
  for (std::size_t i = k0 + 1; i < t.size(); ++i)
    if (sxy[i] * sxy[k0 > 0 ? k0 - 1 : 0] <= 0) return std::abs(g) * (t[i] - t_s);
  return NAN;
}

/// Per-sample noise of one quantity: standard deviation over the steady window.
double window_std(const std::vector<double>& x, std::size_t a, std::size_t b) {
  double m = 0, v = 0;
  for (std::size_t i = a; i < b; ++i) m += x[i];
  m /= double(b - a);
  for (std::size_t i = a; i < b; ++i) v += (x[i] - m) * (x[i] - m);
  return std::sqrt(v / double(b - a - 1));
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "structure_out", dirs[3];
  bool dem_mode = false, fit_reversal = false;
  std::string free_list;
  double t_switch = 100, after = 40, g = 0.1;
  long n = 864;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--run-dem" && i + 1 < argc) dem_mode = true, out = argv[++i];
    else if (a == "--dirs" && i + 3 < argc) dirs[0] = argv[++i], dirs[1] = argv[++i], dirs[2] = argv[++i];
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--switch" && i + 1 < argc) t_switch = std::atof(argv[++i]);
    else if (a == "--after" && i + 1 < argc) after = std::atof(argv[++i]);
    else if (a == "--particles" && i + 1 < argc) n = std::atol(argv[++i]);
    else if (a == "--fit-reversal") fit_reversal = true;  // diagnostic: the reversal in the fit (not held out)
    else if (a == "--free" && i + 1 < argc) free_list = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s --run-dem OUT [--switch T] [--after T] [--particles N] | --dirs S C R --out OUT\n",
                   argv[0]);
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  if (dem_mode) {
    dirs[0] = run_dem(out + "/steady", "steady", g, t_switch, t_switch, n);
    dirs[1] = run_dem(out + "/cessation", "cessation", g, t_switch, t_switch + after, n);
    dirs[2] = run_dem(out + "/reversal", "reversal", g, t_switch, t_switch + after, n);
  }

  // 2. ZR calibration (steady inversion) on the steady and cessation runs.
  FitSettings fs;
  fs.mode = "steady";
  fs.power_laws = "false";
  std::vector<DemRun> fit_runs = read_runs({dirs[0], dirs[1]}, fs);
  const CalibrationResult cal = calibrate_runs(fit_runs, fs);
  const ParametersFile& pf = cal.primary();
  ZhangRauenzahn zr(std::make_unique<TableLaw>(pf, true, "ZR calibration"));
  const auto& st = cal.states.front();
  std::printf("ZR: tau_p = %.4g, steady sxy = %.4g, p = %.4g, Z = %.4g\n", st.steady_point.tau_p.value,
              st.steady.mean[3], st.steady.pressure(), st.steady.Z);

  // 3. structure fit on the same runs with Z and fabric.
  std::vector<StructureRun> sruns;
  for (const auto& r : fit_runs) sruns.push_back(structure_run_of(r, fs.part));
  const auto& w = st.windows.empty() ? st.steady : st.windows.front();
  const StressSeries& ss = fit_runs[0].stress;
  std::vector<double> sxy, Zs, axy;
  for (std::size_t i = 0; i < ss.size(); ++i) {
    sxy.push_back(sruns[0].stress[i][3]);
    Zs.push_back(sruns[0].Z[i]);
    axy.push_back(sruns[0].fabric.empty() ? 0.0 : sruns[0].fabric[i][3]);
  }
  StructureFitSettings set;
  // The coefficient law: the ZR calibration written out and read by the table law.
  const std::string pjson = out + "/parameters.json";
  write_calibration(cal, out + "/zr_calibration", {{"source", "reversal_comparison"}}, false);
  std::filesystem::copy_file(out + "/zr_calibration/parameters.json", pjson,
                             std::filesystem::copy_options::overwrite_existing);
  set.material.set("Coefficient law", "table");
  set.material.set("Calibration file", pjson);
  set.material.set("Extrapolate", "true");
  set.material.set("Volume fraction", "0.6");
  set.material.set("fabric_rate", "10");
  set.material.set("fabric_amplitude", "0.2");
  set.material.set("network_build", "1");
  set.material.set("network_break", "10");
  set.Z_ss = w.Z;
  set.material.set("network_rest", std::to_string(std::max(0.0, sruns[0].Z.front() / w.Z)));
  set.stress_noise = window_std(sxy, w.begin, w.end);
  set.Z_noise = window_std(Zs, w.begin, w.end);
  set.fabric_noise = std::max(1e-4, window_std(axy, w.begin, w.end));
  set.integration.time_step = 0.05;
  if (sruns[0].fabric.empty()) std::printf("note: no fabric columns in %s\n", dirs[0].c_str());
  if (!free_list.empty()) set.free = split_list(free_list);
  std::vector<StructureRun> objective = sruns;
  if (fit_reversal) {
    objective.push_back(structure_run_of(read_dem_run(dirs[2], false), fs.part));
    std::printf("DIAGNOSTIC: the reversal run is in the fit; its numbers below are not a prediction\n");
  }
  const StructureFitResult fit = fit_structure(objective, set);
  std::printf("structure fit (%s, %d iterations): noise sxy %.3g Z %.3g a %.3g\n",
              fit.least_squares.converged ? "converged" : "NOT converged", fit.least_squares.iterations,
              set.stress_noise, set.Z_noise, set.fabric_noise);
  for (std::size_t j = 0; j < fit.names.size(); ++j)
    std::printf("  %-17s %.4g +- %.2g\n", fit.names[j].c_str(), fit.value[j], fit.sigma[j]);
  for (std::size_t k = 0; k < objective.size(); ++k)
    std::printf("  %s: weighted RMS stress %.2f Z %.2f fabric %.2f\n", objective[k].label.c_str(), fit.stress_rms[k],
                fit.Z_rms[k], fit.fabric_rms[k]);
  const auto szr = structured_model(fit.material);

  // 4. the held-out reversal.
  const DemRun rev = read_dem_run(dirs[2], false);
  const StructureRun rr = structure_run_of(rev, fs.part);
  const std::size_t k0 = rev.protocol.switch_index;
  const double ts = rev.protocol.switch_time;
  // Both laws start from the streaming state as the DEM does (no c4-at-rest spike at t = 0).
  StructureIntegration integ;
  integ.time_step = 0.02;
  const auto zr_series = structure_series(zr, rr, integ).stress;
  const StructureSeries sz = structure_series(*szr, rr, integ);
  std::vector<double> d_sxy, d_p, d_Z, z_sxy, z_p, s_sxy, s_p, s_Z;
  for (std::size_t i = 0; i < rr.t.size(); ++i) {
    d_sxy.push_back(rr.stress[i][3]), d_p.push_back(pressure_of(rr.stress[i])), d_Z.push_back(rr.Z[i]);
    z_sxy.push_back(zr_series[i][3]), z_p.push_back(pressure_of(zr_series[i]));
    s_sxy.push_back(sz.stress[i][3]), s_p.push_back(pressure_of(sz.stress[i])), s_Z.push_back(fit.Z_ss * sz.zeta[i]);
  }
  std::vector<double> z_Z(rr.t.size(), st.steady.Z);  // the ZR law has no network: Z = Z_ss
  {
    std::ofstream csv(out + "/comparison.csv");
    csv << "t,strain,dem_sxy,dem_p,dem_Z,dem_a,dem_angle,zr_sxy,zr_p,szr_sxy,szr_p,szr_Z,szr_a,szr_angle\n";
    for (std::size_t i = 0; i < rr.t.size(); ++i) {
      const Vec6 da = rr.fabric.empty() ? Vec6::Zero() : rr.fabric[i];
      csv << rr.t[i] << "," << g * (rr.t[i] - ts) << "," << d_sxy[i] << "," << d_p[i] << "," << d_Z[i] << ","
          << fabric_magnitude(da) << "," << fabric_angle(da) << "," << z_sxy[i] << "," << z_p[i] << "," << s_sxy[i]
          << "," << s_p[i] << "," << s_Z[i] << "," << fabric_magnitude(sz.fabric[i]) << ","
          << fabric_angle(sz.fabric[i]) << "\n";
    }
  }
  std::ostringstream md;
  // Fabric: strain at which the principal angle first turns positive (the flip) and the
  // depth of the dip of |dev A| (5-sample running mean) relative to before the switch.
  auto fabric_numbers = [&](const std::vector<Vec6>& a, double& flip, double& dip) {
    flip = dip = NAN;
    if (a.empty()) return;
    std::vector<double> mag;
    for (const auto& x : a) mag.push_back(fabric_magnitude(x));
    for (std::size_t i = k0; i < a.size(); ++i)
      if (fabric_angle(a[i]) > 0) {
        flip = g * (rr.t[i] - ts);
        break;
      }
    const Rebuild r = rebuild(rr.t, mag, k0, ts, g);
    dip = r.min / r.ss;
  };
  std::vector<Vec6> no_fabric;
  auto row = [&](const char* name, const std::vector<double>& sxy_, const std::vector<double>& p_,
                 const std::vector<double>& Z_, bool model, const std::vector<Vec6>& a) {
    const Rebuild pr = rebuild(rr.t, p_, k0, ts, g), zr_ = rebuild(rr.t, Z_, k0, ts, g);
    double flip, dip;
    fabric_numbers(a, flip, dip);
    char buf[640];
    std::snprintf(buf, sizeof buf, "| %s | %s | %s | %s | %.3f | %.2f | %.3f | %.2f | %.3f | %.2f | %.2f | %.3f | %.2f |\n", name,
                  model ? (std::to_string(nrms(sxy_, d_sxy, k0) * 100).substr(0, 5) + " %").c_str() : "-",
                  model ? (std::to_string(nrms(p_, d_p, k0) * 100).substr(0, 5) + " %").c_str() : "-",
                  model ? (std::to_string(nrms(Z_, d_Z, k0) * 100).substr(0, 5) + " %").c_str() : "-",
                  zero_crossing(rr.t, sxy_, k0, ts, g), pr.min / pr.ss, pr.min_strain, zr_.min / zr_.ss,
                  zr_.min_strain, pr.strain90, zr_.strain90, flip, dip);
    md << buf;
  };
  md << "| series | NRMS sxy | NRMS p | NRMS Z | strain to sxy = 0 | p_min/p_ss | strain at p_min | Z_min/Z_ss | "
        "strain at Z_min | strain to 90 % p | strain to 90 % Z | fabric flip strain | |dev A| dip |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  row("DEM", d_sxy, d_p, d_Z, false, rr.fabric);
  row("ZR", z_sxy, z_p, z_Z, true, no_fabric);
  row("structured_zr", s_sxy, s_p, s_Z, true, sz.fabric);
  std::ofstream(out + "/comparison.md") << md.str();
  std::printf("\n%s", md.str().c_str());
  return 0;
}
