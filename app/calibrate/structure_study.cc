#include "app/calibrate/structure_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <sstream>

#include "calibration/identifiability.h"
#include "calibration/model_series.h"
#include "calibration/prediction_band.h"
#include "calibration/validation.h"
#include "common/io.h"
#include "common/shear_history.h"
#include "common/plot.h"
#include "constitutive/structure/structured_zr.h"

namespace grainflow::calibration {

using namespace constitutive;

namespace {


// The structured_zr keys the study starts from (declared defaults of the law otherwise).
const std::vector<std::pair<std::string, std::string>> kStartKeys = {
    {"fabric_rate", "10"},    {"fabric_amplitude", "0.2"}, {"network_build", "1"},
    {"network_break", "10"},  {"network_exponent", "1"},   {"network_viscous", "0"},
    {"network_alignment", "0"}, {"network_cooperative", "0"}, {"network_fabric_rate", "0"},
    {"network_creation_alignment", "0"}, {"network_break_exponent", "1"}, {"network_viscous_floor", "0"},
    {"fabric_renewal", "0"}, {"network_break_contact", "0"}, {"network_load_alignment", "0"},
    {"network_unloading", "1"}, {"network_rigidity", "0"}, {"network_collapse", "0"}, {"network_break_phi_slope", "0"},
    {"network_break_pressure_exponent", "0"}, {"network_rigidity_jamming", "0"},
    {"network_rigidity_jamming_width", "0.005"}, {"network_extension_stiffness", "0"},
    {"network_extension_opening", "0"}, {"network_load_opening", "0"}, {"network_load_exponent", "0.1"},
    {"fabric_amplitude_phi_slope", "0"}};

std::string real_text(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// A reported value to the digits a reader uses: 4 significant for an estimate, 2 for its
// uncertainty (structure.prm keeps every digit).
std::string sig_text(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

// Settings that polish from `fit`: its values of the free keys as start values, one local
// start; the keys in `fixed` leave the free list and keep their start values.
StructureFitSettings polish_from(const StructureFitSettings& fs, const StructureFitResult& fit,
                                 const std::vector<std::string>& fixed = {}) {
  StructureFitSettings again = fs;
  again.free.clear();
  for (std::size_t j = 0; j < fs.free.size(); ++j) {
    const std::string& n = fs.free[j];
    if (std::find(fixed.begin(), fixed.end(), n) != fixed.end()) continue;
    again.free.push_back(n);
    const double v = fit.value[long(j)];
    if (n == "Z_ss") again.network.Z_ss = v;
    else if (n == "Z_offset") again.network.Z_offset = v;
    else again.material.set(n, real_text(v));
  }
  again.search = "local";
  again.starts = 1;
  return again;
}

// A polish of `first`: its result, with the record of the search that found the minimum.
StructureFitResult polished(const StructureFitResult& first, StructureFitResult polish, const std::string& what) {
  polish.search_method = first.search_method + what;
  polish.global_evaluations = first.global_evaluations;
  polish.local_rss = first.local_rss;
  return polish;
}

double pressure_of(const Vec6& s) { return -(s[0] + s[1] + s[2]) / 3; }
double magnitude_of(const Vec6& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + 2 * (a[3] * a[3] + a[4] * a[4] + a[5] * a[5]));
}
// Principal direction of the shear-plane fabric, degrees from x (-45 in steady u_x = g y, g > 0).
double angle_of(const Vec6& a) { return 0.5 * std::atan2(2 * a[3], a[0] - a[1]) * 180 / M_PI; }

// Over samples [k0, k1).
double nrms(const std::vector<double>& m, const std::vector<double>& d, std::size_t k0, std::size_t k1) {
  if (m.size() != d.size() || m.empty()) return NAN;
  double e = 0, s = 0;
  for (std::size_t i = k0; i < std::min(k1, d.size()); ++i) e += (m[i] - d[i]) * (m[i] - d[i]), s += d[i] * d[i];
  return s > 0 ? std::sqrt(e / s) : NAN;
}

double excess(double nrms_value, double floor) {
  if (std::isnan(nrms_value)) return NAN;
  const double f = std::isnan(floor) ? 0.0 : floor;
  return std::sqrt(std::max(0.0, nrms_value * nrms_value - f * f));
}

// Depth and timing of the minimum of x after the switch and the strain to 90 % rebuild, on
// 5-sample running means; x_ss is the mean over the 5 % of the time before the switch.
void minimum_and_rebuild(const std::vector<double>& t, const std::vector<double>& x, std::size_t k0, double ts,
                         double g, double& ratio, double& strain_min, double& strain90) {
  ratio = strain_min = strain90 = NAN;
  if (x.empty() || k0 == 0 || k0 >= x.size()) return;
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < k0; ++i)
    if (t[i] >= 0.95 * ts) sum += x[i], ++n;
  if (n == 0) return;
  const double ss = sum / n;
  const auto m = running_mean(x, k0, 5);
  std::size_t imin = k0;
  for (std::size_t i = k0; i < x.size(); ++i)
    if (m[i] < m[imin]) imin = i;
  ratio = m[imin] / ss;
  strain_min = g * (t[imin] - ts);
  for (std::size_t i = imin; i < x.size(); ++i)
    if (m[i] >= m[imin] + 0.9 * (ss - m[imin])) {
      strain90 = g * (t[i] - ts);
      break;
    }
}

double window_std(const std::vector<double>& x, double t0, double t1, const std::vector<double>& t) {
  double m = 0, v = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) m += x[i], ++n;
  if (n < 3) return NAN;
  m /= n;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) v += (x[i] - m) * (x[i] - m);
  return std::sqrt(v / (n - 1));
}

bool same_grid(const StructureRun& a, const StructureRun& b) {
  if (a.t.size() != b.t.size() || a.switch_index != b.switch_index || a.protocol.kind != b.protocol.kind ||
      a.preparation != b.preparation || std::abs(a.phi - b.phi) > 1e-9 ||
      a.protocol.rotation_angle != b.protocol.rotation_angle)
    return false;
  for (std::size_t i = 0; i < a.t.size(); ++i)
    if (std::abs(a.t[i] - b.t[i]) > 1e-9 * std::max(1.0, std::abs(a.t[i]))) return false;
  return a.steady_start == b.steady_start;
}

// The state of the calibration a run belongs to: the nearest volume fraction (then rate).
const StatePoint& state_of(const CalibrationResult& cal, const StructureRun& r) {
  const StatePoint* best = &cal.states.front();
  auto d = [&](const StatePoint& s) {
    return std::abs(s.phi - r.phi) + 1e-3 * std::abs(std::log(std::abs(s.gamma_dot) / std::abs(r.protocol.shear_rate)));
  };
  for (const auto& s : cal.states)
    if (d(s) < d(*best)) best = &s;
  return *best;
}

struct StateNoise {
  double stress = NAN, Z = NAN, fabric = NAN;
  const StructureRun* ref = nullptr;  // the run they were measured on
};

// Per-sample standard deviations over the steady window of the state, on the run (of those
// given) with most samples in the window before its switch.
StateNoise measure_noise(const std::vector<const StructureRun*>& runs, const StatePoint& st) {
  const double t0 = st.steady.t_begin, t1 = st.steady.t_end;
  auto in_window = [&](const StructureRun& r) {
    long n = 0;
    for (std::size_t i = 0; i < r.t.size() && i < r.switch_index; ++i) n += r.t[i] >= t0 && r.t[i] <= t1;
    return n;
  };
  const StructureRun* best = runs.front();
  for (const auto* r : runs)
    if (in_window(*r) > in_window(*best)) best = r;
  const StructureRun& ref = *best;
  std::vector<double> sxy, Z, axy;
  for (std::size_t i = 0; i < ref.t.size() && i < ref.switch_index; ++i) {
    sxy.push_back(ref.stress[i][3]);
    Z.push_back(ref.Z[i]);
    axy.push_back(ref.fabric.empty() ? 0.0 : ref.fabric[i][3]);
  }
  std::vector<double> tt(ref.t.begin(), ref.t.begin() + long(sxy.size()));
  StateNoise n;
  n.ref = best;
  n.stress = window_std(sxy, t0, t1, tt);
  n.Z = window_std(Z, t0, t1, tt);
  n.fabric = ref.fabric.empty() ? 1.0 : std::max(1e-4, window_std(axy, t0, t1, tt));
  // Fabric optional per run: its noise from the run with most window samples that has it.
  const StructureRun* with_fabric = nullptr;
  for (const auto* r : runs)
    if (!r->fabric.empty() && (!with_fabric || in_window(*r) > in_window(*with_fabric))) with_fabric = r;
  if (ref.fabric.empty() && with_fabric) {
    std::vector<double> a, ta;
    for (std::size_t i = 0; i < with_fabric->t.size() && i < with_fabric->switch_index; ++i)
      a.push_back(with_fabric->fabric[i][3]), ta.push_back(with_fabric->t[i]);
    n.fabric = std::max(1e-4, window_std(a, t0, t1, ta));
  }
  if (!(n.stress > 0 && n.Z > 0))
    throw InputError("Structure/Fit: the steady window [" + real_text(t0) + ", " + real_text(t1) + "] of '" + ref.label +
                     "' has too few samples to measure the noise");
  return n;
}

// The law's 95 % band on sxy and p of the held-out run (calibration/prediction_band.h) and
// the fractions of the DEM samples inside it.
void add_band(ReversalComparison& c, const StructureRun& run, const StructureFitResult& fit,
              const StructureIntegration& integ);


// The shear stress along the current shear direction: sigma_xy, and after the switch of a
// rotation by theta, cos theta sigma_xy + sin theta sigma_zy.
double shear_along(const StructureRun& run, std::size_t i, const Vec6& s) {
  if (run.protocol.kind != "rotation" || i < run.switch_index) return s[3];
  double c, sn;
  direction_of(run.protocol.rotation_angle, c, sn);
  return c * s[3] + sn * s[5];
}

}  // namespace

SectionSpec structure_section() {
  using K = PatternKind;
  std::vector<ParameterSpec> e = {
      {"Fit", "false", K::Bool, 0, 0, "",
       "fit the structured_zr law (docs/structure.md) on the start-up, steady and cessation runs with Z and the fabric in "
       "the objective, and compare it and the ZR law with the held-out reversal runs"},
      {"Free parameters", "fabric_rate, fabric_amplitude, network_build, network_break, Z_ss", K::TextList, 0, 0, "",
       "parameters the fit frees: structured_zr keys and Z_ss, Z_offset (docs/structure.md)"},
      {"Z offset", "0", K::Double, 0, 1e300, "",
       "Z of a packing that carries no stress (Z = Z_offset + zeta (Z_ss - Z_offset)); the start value if freed"},
      {"Fit reversal", "false", K::Bool, 0, 0, "",
       "diagnostic: put the reversal runs into the objective too (the comparison is then in sample, not a prediction)"},
      {"Starts", "3", K::Integer, 1, 3, "",
       "least-squares starts: the start values, then the free ones halved, then doubled; the best fit wins"},
      {"Integrator", "cvode", K::Selection, 0, 0, "cvode|implicit",
       "integrator of the law inside the fit: cvode (adaptive, tolerance 1e-9) or implicit (SDIRK2, fixed Time step)"},
      {"Time step", "0.05", K::Double, 1e-6, 1e300, "",
       "step of the implicit integrator inside the fit; the first step of cvode [time]"},
      {"Search", "global", K::Selection, 0, 0, "global|local|none",
       "global: a search over the bounds of every free key (NLopt MLSL when built with NLopt, else quasi-random "
       "Halton starts), then the least-squares polish; local: the least-squares search from the Starts only; none: no "
       "fit, the structured_zr keys of this section are the law (one calibrated before), scored on the fitted "
       "protocols and compared with the held-out runs (with Free parameters: their covariance there gives the band; "
       "without: no band)"},
      {"Global method", "auto", K::Selection, 0, 0, "auto|nlopt|halton",
       "the global phase: nlopt (MLSL on a Sobol sequence with BOBYQA), halton (quasi-random starts), auto (nlopt if "
       "available)"},
      {"Seed", "1", K::Integer, 0, 1e9, "", "seed of the global phase (random shift of the sequence, NLopt's seed)"},
      {"Global samples", "64", K::Integer, 1, 1e6, "", "halton: points of the sequence evaluated over the box"},
      {"Polished starts", "16", K::Integer, 1, 1e4, "", "halton: the best points polished by least squares"},
      {"Global evaluations", "600", K::Integer, 10, 1e7, "", "nlopt: objective evaluations of the global phase"},
      {"Determined", "0.5", K::Double, 0, 1e300, "",
       "a free key whose one-sigma interval from the whole objective exceeds this fraction of its size is not "
       "determined by the data"},
      {"Fix undetermined", "true", K::Bool, 0, 0, "",
       "fix the keys the data do not determine at their start values and fit again (the report lists them)"},
      {"Iterations", "100", K::Integer, 1, 1e6, "",
       "Levenberg-Marquardt iterations of the final polish, per restart (up to 3 restarts while the residual sum falls)"},
      {"Metric strain", "3", K::Double, 0, 1e300, "",
       "NRMS, noise floor and excess of the held-out runs over reversed strain 0..this"},
      {"Gap closing strain", "0", K::Double, 0, 1e300, "",
       "start-ups from a packing below jamming (lattice, unjammed) are fitted and compared from the first sample at "
       "this strain on, the law starting in the measured state there: the gaps the preparation left close first "
       "(Z to 2/3 of steady within a strain of 0.01 at phi 0.6), faster than a sheared network is built "
       "(docs/structure.md, Gap closing); 0: from t0"},
      {"Reweightings", "0", K::Integer, 0, 20, "",
       "after the fit, set each fitted run's levels of stress, Z and fabric to the RMS of its own residuals at the "
       "fit (never below the DEM's noise) and polish again, this many times: the maximum likelihood with a variance "
       "of its own per run and quantity, for where the misfit, not the DEM's noise, sets the residuals "
       "(docs/structure.md, Reweighting); 0: the DEM's noise levels"}};
  // Non-negative, except where the fit's box allows negative values (the phi slopes); the law
  // checks its own bounds when it is made.
  for (const auto& [k, v] : kStartKeys)
    e.push_back({k, v, K::Double, std::min(0.0, structure_fit_bounds(k).lower), 1e300, "",
                 "start value of the structured_zr key " + k + " (Search = none: its value)"});
  return {"Structure", e};
}

StructureStudySettings structure_settings(const ParameterValues& v) {
  StructureStudySettings s;
  s.enabled = v.boolean("Fit");
  s.free = v.texts("Free parameters");
  const auto& known = structure_fit_parameter_names();
  for (const auto& f : s.free)
    if (std::find(known.begin(), known.end(), f) == known.end()) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      throw InputError("Structure/Free parameters: unknown parameter '" + f + "'; known: " + list);
    }
  if (s.enabled && s.free.empty() && v.text("Search") != "none")
    throw InputError("Structure/Free parameters: give at least one parameter (or Structure/Search = none: no fit)");
  s.Z_offset = v.real("Z offset");
  s.time_step = v.real("Time step");
  s.method = v.text("Integrator");
  s.fit_reversal = v.boolean("Fit reversal");
  s.starts = int(v.integer("Starts"));
  s.search = v.text("Search");
  s.global.method = v.text("Global method");
  s.global.seed = unsigned(v.integer("Seed"));
  s.global.samples = int(v.integer("Global samples"));
  s.global.polished = int(v.integer("Polished starts"));
  s.global.evaluations = int(v.integer("Global evaluations"));
  s.determined = v.real("Determined");
  s.fix_undetermined = v.boolean("Fix undetermined");
  s.metric_strain = v.real("Metric strain");
  s.iterations = int(v.integer("Iterations"));
  s.gap_strain = v.real("Gap closing strain");
  s.reweightings = int(v.integer("Reweightings"));
  for (const auto& kv : kStartKeys) s.start.set(kv.first, v.text(kv.first));
  return s;
}

StructureRun ensemble_mean(const std::vector<StructureRun>& runs) {
  if (runs.empty()) throw InputError("ensemble mean of no runs");
  StructureRun m = runs.front();
  // Each quantity over the runs that measured it (a 12-run stress series with a 2-run fabric
  // series): the mean of what there is; the noise measured on the mean follows the count.
  double nZ = m.Z.empty() ? 0 : 1, nA = m.fabric.empty() ? 0 : 1;
  for (std::size_t k = 1; k < runs.size(); ++k) {
    if (!same_grid(m, runs[k]))
      throw InputError("ensemble mean: run '" + runs[k].label + "' has other sample times than '" + m.label + "'");
    const StructureRun& r = runs[k];
    if (m.Z.empty() && !r.Z.empty()) m.Z.assign(m.t.size(), 0.0);
    if (m.fabric.empty() && !r.fabric.empty()) m.fabric.assign(m.t.size(), Vec6::Zero());
    nZ += r.Z.empty() ? 0 : 1, nA += r.fabric.empty() ? 0 : 1;
    for (std::size_t i = 0; i < m.t.size(); ++i) {
      m.stress[i] += r.stress[i];
      if (!r.Z.empty()) m.Z[i] += r.Z[i];
      if (!r.fabric.empty()) m.fabric[i] += r.fabric[i];
    }
  }
  const double n = double(runs.size());
  for (std::size_t i = 0; i < m.t.size(); ++i) {
    m.stress[i] /= n;
    if (!m.Z.empty()) m.Z[i] /= nZ;
    if (!m.fabric.empty()) m.fabric[i] /= nA;
  }
  const std::string kind = runs.front().protocol.kind == "rotation"
                               ? "rotation " + real_text(runs.front().protocol.rotation_angle) + " deg"
                               : runs.front().protocol.kind;
  // The state is in the label, one run or many: a study over several states names each row.
  const std::string count = runs.size() == 1 ? "run " + runs.front().label
                                             : "mean of " + std::to_string(runs.size()) + " runs" +
                                                   (nA > 0 && nA < n ? ", fabric of " + std::to_string(int(nA)) : "") +
                                                   (nZ > 0 && nZ < n ? ", Z of " + std::to_string(int(nZ)) : "");
  m.label = kind + (m.preparation == "lattice" ? "" : ", " + m.preparation + " start") + ", phi " + real_text(m.phi) + " (" +
            count + ")";
  return m;
}

// Jammed and unjammed start-ups never merge: their replica keys differ (preparation).
std::vector<StructureRun> average_replicas(const std::vector<StructureRun>& runs) {
  std::vector<std::vector<StructureRun>> groups;
  for (const auto& r : runs) {
    bool placed = false;
    for (auto& g : groups)
      if (!placed && !r.replica.empty() && g.front().replica == r.replica && same_grid(g.front(), r))
        g.push_back(r), placed = true;
    if (!placed) groups.push_back({r});
  }
  std::vector<StructureRun> out;
  for (const auto& g : groups) out.push_back(ensemble_mean(g));
  return out;
}

ComparisonSeries dem_series(const StructureRun& run) {
  ComparisonSeries s;
  s.name = "DEM";
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    s.sxy.push_back(shear_along(run, i, run.stress[i]));
    s.p.push_back(pressure_of(run.stress[i]));
    if (!run.Z.empty()) s.Z.push_back(run.Z[i]);
    if (!run.fabric.empty()) {
      s.fabric_magnitude.push_back(magnitude_of(run.fabric[i]));
      s.fabric_angle.push_back(angle_of(run.fabric[i]));
    }
  }
  return s;
}

ComparisonSeries model_series(const std::string& name, const Model& model, const StructureRun& run,
                              const NetworkScale& scale, const StructureIntegration& integration) {
  const StructureSeries m = structure_series(model, run, integration, scale);
  const bool structured = model.state_size() >= StructuredZR::kFabric + 6;
  ComparisonSeries s;
  s.name = name;
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    s.sxy.push_back(shear_along(run, i, m.stress[i]));
    s.p.push_back(pressure_of(m.stress[i]));
    // The ZR law has no network: its Z is the steady one throughout.
    s.Z.push_back(structured ? scale.Z(m.zeta[i]) : scale.Z_ss);
    if (structured) {
      s.fabric_magnitude.push_back(magnitude_of(m.fabric[i]));
      s.fabric_angle.push_back(angle_of(m.fabric[i]));
    }
  }
  return s;
}

void compute_metrics(ReversalComparison& c, std::size_t k0) {
  const ComparisonSeries& dem = c.series.front();
  const double g = std::abs(c.shear_rate), ts = c.switch_time;
  // The metric window: reversed strain 0..metric_strain.
  std::size_t k1 = k0;
  while (k1 < c.t.size() && g * (c.t[k1] - ts) <= c.metric_strain * (1 + 1e-12)) ++k1;
  auto floor_of = [&](const std::vector<double>& x) -> double {
    if (x.size() != c.t.size() || k0 == 0 || k0 >= k1) return NAN;
    const std::vector<double> before(x.begin(), x.begin() + long(k0));
    const std::vector<double> tb(c.t.begin(), c.t.begin() + long(k0));
    double s2 = 0;
    for (std::size_t i = k0; i < k1; ++i) s2 += x[i] * x[i];
    return window_std(before, 0.8 * ts, ts, tb) / std::sqrt(s2 / double(k1 - k0));
  };
  c.floor_sxy = floor_of(dem.sxy), c.floor_p = floor_of(dem.p), c.floor_Z = floor_of(dem.Z);
  for (auto& s : c.series) {
    ReversalMetrics& m = s.metrics;
    if (&s != &dem) {
      m.nrms_sxy = nrms(s.sxy, dem.sxy, k0, k1);
      m.nrms_p = nrms(s.p, dem.p, k0, k1);
      m.nrms_Z = nrms(s.Z, dem.Z, k0, k1);
      m.excess_sxy = excess(m.nrms_sxy, c.floor_sxy);
      m.excess_p = excess(m.nrms_p, c.floor_p);
    }
    for (std::size_t i = k0; i < s.sxy.size() && k0 > 0; ++i)
      if (s.sxy[i] * s.sxy[k0 - 1] <= 0) {
        m.zero_crossing_strain = g * (c.t[i] - ts);
        break;
      }
    minimum_and_rebuild(c.t, s.p, k0, ts, g, m.p_min_ratio, m.p_min_strain, m.p_rebuild90_strain);
    minimum_and_rebuild(c.t, s.Z, k0, ts, g, m.Z_min_ratio, m.Z_min_strain, m.Z_rebuild90_strain);
    if (!s.fabric_angle.empty() && k0 > 0) {
      const double before = s.fabric_angle[k0 - 1];
      for (std::size_t i = k0; i < s.fabric_angle.size(); ++i)
        if (s.fabric_angle[i] * before < 0) {
          m.fabric_flip_strain = g * (c.t[i] - ts);
          break;
        }
      double r, sm, s90;
      minimum_and_rebuild(c.t, s.fabric_magnitude, k0, ts, g, r, sm, s90);
      m.fabric_dip = r;
    }
    // A series that does not dip (the ZR pressure and Z) has no minimum to time.
    if (m.p_min_ratio > 0.99) m.p_min_strain = m.p_rebuild90_strain = NAN;
    if (m.Z_min_ratio > 0.99) m.Z_min_strain = m.Z_rebuild90_strain = NAN;
  }
}

std::string comparison_table(const ReversalComparison& c) {
  auto f = [](double v, int prec) {
    if (std::isnan(v)) return std::string("-");
    std::ostringstream s;
    s << std::fixed << std::setprecision(prec) << v;
    return s.str();
  };
  auto pc = [&](double v) { return std::isnan(v) ? std::string("-") : f(100 * v, 1) + " %"; };
  std::ostringstream md;
  md << "| series | NRMS sxy | NRMS p | NRMS Z | e sxy | e p | strain to sxy = 0 | p_min/p_ss | strain at p_min | "
        "Z_min/Z_ss | strain at Z_min | strain to 90 % p | strain to 90 % Z | fabric flip strain | dev A dip |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : c.series) {
    const auto& m = s.metrics;
    if (&s == &c.series[1])
      md << "| noise floor of the DEM series | " << pc(c.floor_sxy) << " | " << pc(c.floor_p) << " | " << pc(c.floor_Z)
         << " | | | | | | | | | | | |\n";
    md << "| " << s.name << " | " << pc(m.nrms_sxy) << " | " << pc(m.nrms_p) << " | " << pc(m.nrms_Z) << " | "
       << pc(m.excess_sxy) << " | " << pc(m.excess_p) << " | "
       << f(m.zero_crossing_strain, 3) << " | " << f(m.p_min_ratio, 2) << " | " << f(m.p_min_strain, 3) << " | "
       << f(m.Z_min_ratio, 2) << " | " << f(m.Z_min_strain, 3) << " | " << f(m.p_rebuild90_strain, 2) << " | "
       << f(m.Z_rebuild90_strain, 2) << " | " << f(m.fabric_flip_strain, 3) << " | " << f(m.fabric_dip, 2) << " |\n";
  }
  return md.str();
}

bool held_out_protocol(const StructureRun& run) {
  return run.protocol.kind == "reversal" || (run.protocol.kind == "rotation" && run.protocol.rotation_angle > 90);
}

std::vector<TurnDip> fitted_turn_dips(const std::vector<StructureRun>& runs) {
  std::vector<TurnDip> dips;
  for (const auto& r : runs) {
    if (r.protocol.kind != "rotation" || held_out_protocol(r) || r.Z.empty()) continue;
    const ComparisonSeries dem = dem_series(r);
    const double g = std::abs(r.protocol.shear_rate), ts = r.protocol.switch_time;
    TurnDip d;
    d.label = r.label;
    d.angle = r.protocol.rotation_angle;
    double strain_min, strain90;
    minimum_and_rebuild(r.t, dem.Z, r.switch_index, ts, g, d.Z_min, strain_min, strain90);
    minimum_and_rebuild(r.t, dem.p, r.switch_index, ts, g, d.p_min, strain_min, strain90);
    if (d.p_min <= 0.95) d.zeta_c = (d.Z_min - d.p_min) / (1 - d.p_min);
    dips.push_back(d);
  }
  return dips;
}

StructureStudy run_structure_study(const CalibrationResult& cal, const std::vector<DemRun>& runs,
                                   const std::string& parameters_json, const StructureStudySettings& settings) {
  StructureStudy study;
  const StressPart part = cal.settings.part;
  std::vector<StructureRun> fit_runs, held_out;
  for (const auto& r : runs) {
    StructureRun s = structure_run_of(r, part);
    s.measured_start = !s.steady_start;  // a restart branch starts in the law's steady state
    start_after_gap_closing(s, settings.gap_strain);
    (held_out_protocol(s) ? held_out : fit_runs).push_back(std::move(s));
  }
  if (fit_runs.empty()) throw InputError("Structure/Fit: no start-up, steady, cessation, rate-step or rotation run to fit");
  std::vector<StructureRun> steady, cessation;
  for (auto& r : fit_runs) (r.protocol.kind == "cessation" ? cessation : steady).push_back(r);
  std::vector<StructureRun> objective = average_replicas(steady);
  for (auto& r : average_replicas(cessation)) objective.push_back(r);
  held_out = average_replicas(held_out);
  if (settings.fit_reversal) {
    for (const auto& r : held_out) objective.push_back(r);
    study.in_sample = true;
    study.notes.push_back("diagnostic: the reversal runs are in the objective (Structure/Fit reversal = true); the "
                          "comparison below is in sample, not a prediction");
  }
  // Branches of one parent share its start-up: each sample counts once (in the first run).
  count_shared_samples_once(objective);
  std::size_t shared = 0, samples = 0;
  for (const auto& r : objective) shared += r.fitted_from, samples += r.t.size();
  if (shared > 0)
    study.notes.push_back(std::to_string(shared) + " of the " + std::to_string(samples) +
                          " samples of the fitted runs are samples of an earlier fitted run too (the parent's start-up "
                          "that its branches hold): each is counted once, in the first run that holds it");
  for (const auto& r : objective) {
    if (r.Z.empty()) throw InputError("Structure/Fit: run '" + r.label + "' has no Z column (Statistics pressure)");
    if (r.fabric.empty()) study.notes.push_back("run '" + r.label + "' has no fabric columns: fitted on stress and Z");
    study.objective.push_back(r.label);
  }

  // Noise levels: per-sample standard deviation over the steady window of each state,
  // measured on the (averaged) fit runs of that state themselves. Each run maps zeta to Z with
  // its state's measured steady Z when there are several states.
  const StatePoint& st = cal.states.front();
  const bool several = cal.states.size() > 1;
  std::vector<StateNoise> noise;
  for (const auto& state : cal.states) {
    std::vector<const StructureRun*> of_state;
    for (const auto& r : objective)
      if (&state_of(cal, r) == &state) of_state.push_back(&r);
    noise.push_back(of_state.empty() ? StateNoise{} : measure_noise(of_state, state));
  }
  if (several)
    for (auto* list : {&objective, &held_out})
      for (auto& r : *list) {
        const std::size_t k = std::size_t(&state_of(cal, r) - &cal.states.front());
        r.Z_ss = cal.states[k].steady.Z;
        r.stress_noise = noise[k].stress, r.Z_noise = noise[k].Z, r.fabric_noise = noise[k].fabric;
        if (list == &objective && !(r.stress_noise > 0 && r.Z_noise > 0))
          throw InputError("Structure/Fit: the state of run '" + r.label + "' has no fit run to measure its noise");
      }
  study.turn_dips = fitted_turn_dips(objective);
  const StructureRun& ref = *noise.front().ref;
  StructureFitSettings fs;
  fs.material.set("Coefficient law", "table");
  fs.material.set("Calibration file", parameters_json);
  fs.material.set("Extrapolate", "true");
  fs.material.set("Volume fraction", real_text(ref.phi));
  for (const auto& kv : kStartKeys) fs.material.set(kv.first, settings.start.text(kv.first));
  fs.network.Z_ss = st.steady.Z;
  fs.network.Z_offset = settings.Z_offset;
  const double Z0 = ref.Z.front();
  fs.material.set("network_rest", real_text(std::max(0.0, fs.network.zeta(Z0))));
  fs.stress_noise = noise.front().stress;
  fs.Z_noise = noise.front().Z;
  fs.fabric_noise = noise.front().fabric;
  fs.integration.method = settings.method;
  fs.integration.time_step = settings.time_step;
  fs.integration.tolerance = 1e-9;
  fs.starts = settings.starts;
  // Search = none: nothing is fitted; the free keys (if any) give the covariance, the band and
  // the identifiability table at the law given.
  const bool scored_only = settings.search == "none";
  fs.free = settings.free;
  fs.search = settings.search;
  fs.global = settings.global;
  fs.options.max_iterations = settings.iterations;
  if (scored_only) {
    study.notes.push_back(
        "no fit (Structure/Search = none): the law is the structured_zr keys given, scored on the runs above and "
        "compared with the held-out ones; " +
        std::string(fs.free.empty() ? "no free key, so no parameter band"
                                    : "the band and the intervals are of the covariance of the free keys at the law "
                                      "given, on the runs above (the fit's own when the law is a fit's end point on "
                                      "these runs)") +
        "; nothing fixed" + std::string(settings.reweightings > 0 ? "; Reweightings ignored (they refit)" : ""));
  }
  study.fit = fit_structure(objective, fs);
  // Reweighting (scale_noise_by_misfit), then the polish again from the fit.
  const std::vector<NoiseLevels> dem_noise = noise_levels(objective, fs);
  for (int round = 0; round < (scored_only ? 0 : settings.reweightings); ++round) {
    scale_noise_by_misfit(objective, dem_noise, fs, study.fit);
    const StructureFitSettings again = polish_from(fs, study.fit);
    study.fit = polished(study.fit, fit_structure(objective, again), round == 0 ? " (then reweighted)" : "");
    fs = again;
  }
  if (settings.reweightings > 0 && !scored_only) {
    std::string levels;
    for (const auto& r : objective)
      levels += (levels.empty() ? "" : "; ") + r.label + ": " + sig_text(r.stress_noise, 3) + ", " +
                sig_text(r.Z_noise, 3) + ", " + sig_text(r.fabric_noise, 3);
    study.notes.push_back("reweighted " + std::to_string(settings.reweightings) +
                          " times: the levels (stress, Z, fabric) each fitted run's residuals are divided by: " + levels);
  }

  // Which run determines which key (linearised intervals per run and for all of them); the
  // keys nothing determines are fixed at their start values and the fit is redone from the
  // fitted values of the others.
  auto table_of = [&](const StructureFitResult& f) {
    std::vector<RowSubset> subsets;
    RowSubset all{"all fitted runs", {}};
    for (std::size_t k = 0; k < objective.size(); ++k) {
      subsets.push_back(RowSubset{objective[k].label, f.run_rows[k]});
      all.rows.insert(all.rows.end(), f.run_rows[k].begin(), f.run_rows[k].end());
    }
    subsets.push_back(all);
    Eigen::VectorXd typical(long(f.names.size()));
    for (std::size_t j = 0; j < f.names.size(); ++j) typical[long(j)] = structure_fit_bounds(f.names[j]).typical;
    Identifiability id = identifiability(f.least_squares.jacobian, f.least_squares.residual_variance, f.names, f.value,
                                         typical, subsets);
    // All runs with the residuals' correlation (s^2 times g: intervals sqrt(g) wider, the same
    // correlations) as the last column; the keys fixed are those of the column before it.
    id.subsets.push_back("all fitted runs, with the residuals' correlation (g = " +
                         real_text(std::round(10 * f.inefficiency) / 10) + ")");
    id.sigma.conservativeResize(Eigen::NoChange, id.sigma.cols() + 1);
    id.sigma.col(id.sigma.cols() - 1) = id.sigma.col(id.sigma.cols() - 2) * std::sqrt(f.inefficiency);
    id.correlation.push_back(id.correlation.back());
    return id;
  };
  Identifiability id;
  if (!study.fit.names.empty()) {
    id = table_of(study.fit);
    study.identifiability = identifiability_table(id, settings.determined);
  }
  if (settings.fix_undetermined && !scored_only) {
    study.fixed = undetermined(id, int(id.subsets.size()) - 2, settings.determined);
    if (!study.fixed.empty() && study.fixed.size() < fs.free.size()) {
      const StructureFitSettings refit = polish_from(fs, study.fit, study.fixed);
      // The report names the search that found the minimum; the refit only polishes it.
      study.fit = polished(study.fit, fit_structure(objective, refit),
                           " (then the least-squares refit with the undetermined keys fixed)");
      fs = refit;
      std::string list;
      for (const auto& n : study.fixed) list += (list.empty() ? "" : ", ") + n;
      study.notes.push_back("not determined by the fitted runs (one-sigma interval above " +
                            real_text(100 * settings.determined) + " % of the value), fixed at the start values: " + list);
      study.identifiability += "\nAfter fixing " + list + ":\n\n" + identifiability_table(table_of(study.fit), settings.determined);
    } else if (!study.fixed.empty()) {
      study.notes.push_back("no free key is determined by the fitted runs: nothing fixed, the fit is not identifiable");
      study.fixed.clear();
    }
  }
  study.settings = fs;
  if (!study.fit.least_squares.converged)
    study.notes.push_back("the structure fit did not converge: " + study.fit.least_squares.message);

  std::ostringstream prm;
  prm << "# structured_zr fitted by grainflow calibrate (subsection Structure); Z = " << study.fit.network.Z_offset
      << " + zeta (" << study.fit.network.Z_ss << " - " << study.fit.network.Z_offset << ")\nsubsection Material\n"
      << "  set Model = structured_zr\n";
  // Each law's keys in its own subsection (docs/layout.md): the table's and structured_zr's.
  for (const auto& k : {"Coefficient law", "Volume fraction"})
    prm << "  set " << k << " = " << study.fit.material.text(k) << "\n";
  prm << "  subsection table\n";
  for (const auto& k : {"Calibration file", "Extrapolate"})
    prm << "    set " << k << " = " << study.fit.material.text(k) << "\n";
  prm << "  end\n  subsection structured_zr\n";
  for (const auto& k : {"fabric_rate", "fabric_amplitude", "network_build", "network_break", "network_exponent",
                        "network_rest", "network_viscous", "network_alignment", "network_cooperative",
                        "network_fabric_rate", "network_creation_alignment", "network_break_exponent",
                        "network_viscous_floor", "fabric_renewal", "network_break_phi_slope",
                        "network_break_phi_reference", "fabric_amplitude_phi_slope", "network_break_contact",
                        "network_load_alignment", "network_unloading", "network_rigidity", "network_collapse",
                        "network_break_pressure_exponent", "network_rigidity_jamming",
                        "network_rigidity_jamming_width", "network_extension_stiffness",
                        "network_extension_opening", "network_load_opening", "network_load_exponent"})
    if (study.fit.material.has(k)) prm << "    set " << k << " = " << study.fit.material.text(k) << "\n";
  prm << "  end\nend\n";
  study.material_prm = prm.str();

  // Both laws on the held-out reversals, from the streaming state as the DEM starts; CVODE
  // at a tight tolerance, so that the comparison carries no integration error (fixed
  // SDIRK2 steps overshoot a fast network collapse: R(z) < 0 for h k_d e > 2.41).
  const auto szr = structured_model(study.fit.material);
  const auto zr = table_model(cal.primary(), true);
  StructureIntegration integ;
  integ.method = "cvode";
  integ.time_step = std::min(0.02, settings.time_step);
  integ.tolerance = 1e-8;
  for (const auto& r : held_out) {
    ReversalComparison c;
    c.label = r.label;
    c.switch_time = r.protocol.switch_time;
    c.shear_rate = r.protocol.shear_rate;
    c.t = r.t;
    c.series.push_back(dem_series(r));
    c.series.push_back(model_series("ZR", *zr, r, NetworkScale{state_of(cal, r).steady.Z, 0}, integ));
    c.series.push_back(model_series("structured_zr", *szr, r, network_scale_of(r, study.fit.network), integ));
    c.metric_strain = settings.metric_strain;
    if (!study.fit.names.empty()) add_band(c, r, study.fit, integ);
    compute_metrics(c, r.switch_index);
    study.comparisons.push_back(std::move(c));
  }
  if (held_out.empty()) study.notes.push_back("no reversal run: nothing held out to compare");
  return study;
}

namespace {

void add_band(ReversalComparison& c, const StructureRun& run, const StructureFitResult& fit,
              const StructureIntegration& integ) {
  const std::size_t n = run.t.size();
  // The law's sxy and p along the run at parameters q (clamped to the fit's bounds).
  auto predict = [&](const Eigen::VectorXd& q) {
    ParameterValues m = fit.material;
    NetworkScale z = fit.network;
    for (std::size_t j = 0; j < fit.names.size(); ++j) {
      const StructureBounds b = structure_fit_bounds(fit.names[j]);
      const double v = std::min(std::max(q[long(j)], b.lower), b.upper);
      if (fit.names[j] == "Z_ss") z.Z_ss = v;
      else if (fit.names[j] == "Z_offset") z.Z_offset = v;
      else m.set(fit.names[j], real_text(v));
    }
    const ComparisonSeries s = model_series("band", *structured_model(m), run, network_scale_of(run, z), integ);
    Eigen::VectorXd out(2 * long(n));
    for (std::size_t i = 0; i < n; ++i) out[long(i)] = s.sxy[i], out[long(n + i)] = s.p[i];
    return out;
  };
  PredictionBand b, b_independent;
  try {
    b_independent = prediction_band(predict, fit.value, fit.least_squares.covariance);
  } catch (const NumericalError&) {
    return;  // a one-sigma point where the law fails: no band
  }
  // The covariance g C: linearised, the band sqrt(g) times that of C (evaluated at p +- the
  // axes of g C instead, the law leaves its domain at g ~ 80 and the band is that of the
  // bounds, wide even in steady shear where no fitted key acts).
  b = b_independent;
  b.sigma *= std::sqrt(fit.inefficiency);
  c.inefficiency = fit.inefficiency;
  ComparisonSeries& law = c.series.back();
  law.band_sxy.assign(b.sigma.data(), b.sigma.data() + n);
  law.band_p.assign(b.sigma.data() + n, b.sigma.data() + 2 * n);
  // DEM inside the 95 % band after the switch, within the metric window.
  const ComparisonSeries& dem = c.series.front();
  const double g = std::abs(c.shear_rate);
  std::size_t k0 = run.switch_index, k1 = k0;
  while (k1 < n && g * (run.t[k1] - c.switch_time) <= c.metric_strain * (1 + 1e-12)) ++k1;
  // The DEM's per-sample scatter: the standard deviation over the 20 % of the time before the switch.
  const std::vector<double> tb(run.t.begin(), run.t.begin() + long(k0));
  const std::vector<double> sb(dem.sxy.begin(), dem.sxy.begin() + long(k0)), pb(dem.p.begin(), dem.p.begin() + long(k0));
  const double ns = window_std(sb, 0.8 * c.switch_time, c.switch_time, tb);
  const double np = window_std(pb, 0.8 * c.switch_time, c.switch_time, tb);
  PredictionBand bs, bp;
  bs.center = b.center.head(long(n)), bs.sigma = b.sigma.head(long(n));
  bp.center = b.center.tail(long(n)), bp.sigma = b.sigma.tail(long(n));
  c.inside_sxy = fraction_inside(dem.sxy, bs, k0, k1, 1.96);
  c.inside_p = fraction_inside(dem.p, bp, k0, k1, 1.96);
  c.inside_noise_sxy = fraction_inside(dem.sxy, bs, k0, k1, 1.96, std::isnan(ns) ? 0.0 : ns);
  c.inside_noise_p = fraction_inside(dem.p, bp, k0, k1, 1.96, std::isnan(np) ? 0.0 : np);
  bs.center = b_independent.center.head(long(n)), bs.sigma = b_independent.sigma.head(long(n));
  bp.center = b_independent.center.tail(long(n)), bp.sigma = b_independent.sigma.tail(long(n));
  c.inside_independent_sxy = fraction_inside(dem.sxy, bs, k0, k1, 1.96);
  c.inside_independent_p = fraction_inside(dem.p, bp, k0, k1, 1.96);
}

}  // namespace

void write_structure_study(const StructureStudy& s, const std::string& dir, bool plots) {
  make_directories(dir + "/plots");
  write_file_atomic(dir + "/structure.prm", s.material_prm);
  std::ostringstream md;
  const bool scored_only = s.fit.search_method == "none";
  md << "# The structured_zr law against the ZR law on the held-out runs\n\n"
     << (scored_only ? "Not fitted (Search = none: the structured_zr keys given are the law); scored by the fit's "
                       "objective (stress xx yy zz xy, Z and fabric xx yy xy; xz yz too for rotations) on: "
                     : "Fitted (bounded least squares, stress xx yy zz xy, Z and fabric xx yy xy in one objective; xz "
                       "yz too for rotations) on: ");
  for (std::size_t k = 0; k < s.objective.size(); ++k) md << (k ? ", " : "") << s.objective[k];
  md << (scored_only ? ". Held out of this objective (whether the law given saw them depends on the fit it came from): "
                     : ". Held out of the fit, its start values and its fixed keys: ")
     << (s.in_sample ? "nothing (diagnostic)" : "every reversal and every rotation by more than 90 degrees")
     << ". Search: " << s.fit.search_method
     << (s.fit.global_evaluations ? " (" + std::to_string(s.fit.global_evaluations) + " evaluations in the global phase)"
                                  : std::string())
     << (scored_only ? "" : ", then the least-squares polish");
  // The depth of the minimum found and of the others the polished starts reached: whether the
  // search found one minimum from many starts, or several of similar depth.
  md << ". Objective (sum of squared weighted residuals) " << (scored_only ? "of the law given: " : "at the fit: ")
     << real_text(s.fit.least_squares.rss);
  if (!s.fit.local_rss.empty()) {
    std::vector<double> m = s.fit.local_rss;
    std::sort(m.begin(), m.end());
    md << "; the " << m.size() << " starts ended their short polish (" << s.settings.global.brief_iterations
       << " iterations) at";
    for (std::size_t k = 0; k < m.size(); ++k) md << (k ? ", " : " ") << real_text(std::round(m[k] * 10) / 10);
  }
  md << ". Noise levels (per-sample standard deviation over the steady window): sigma_xy "
     << sig_text(s.settings.stress_noise, 4) << ", Z " << sig_text(s.settings.Z_noise, 4) << ", fabric "
     << sig_text(s.settings.fabric_noise, 4) << ". Both laws share the coefficient law of `parameters.json`; "
        "the fitted law is in `structure.prm`.\n\n";
  if (!s.comparisons.empty()) {
    // One line per held-out series, the metric first: what a reader checks before the rest.
    auto pc = [](double v) { return std::isnan(v) ? std::string("-") : real_text(std::round(1000 * v) / 10) + " %"; };
    md << (s.in_sample ? "In the fit (diagnostic, not a prediction)" : "Held out")
       << ", over reversed strain 0.." << real_text(s.comparisons.front().metric_strain)
       << ": e = sqrt(max(0, NRMS^2 - floor^2)) of sigma_xy and p (goal: e <= 10 %).\n\n"
          "| series | floor sxy | floor p | ZR e sxy | ZR e p | structured_zr NRMS sxy | NRMS p | e sxy | e p | e <= 10 % |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : s.comparisons) {
      const auto &z = c.series[1].metrics, &m = c.series[2].metrics;
      md << "| " << c.label << " | " << pc(c.floor_sxy) << " | " << pc(c.floor_p) << " | " << pc(z.excess_sxy) << " | "
         << pc(z.excess_p) << " | " << pc(m.nrms_sxy) << " | " << pc(m.nrms_p) << " | " << pc(m.excess_sxy) << " | "
         << pc(m.excess_p) << " | " << (m.excess_sxy <= 0.1 && m.excess_p <= 0.1 ? "yes" : "no") << " |\n";
    }
    md << "\n";
  }
  // +- counts every sample as independent; the DEM's samples and the law's misfit are
  // correlated in time, which widens it by sqrt(g) (calibration/residual_correlation.h).
  if (!s.fit.names.empty())
    md << "| parameter | value | +- | +- with the residuals' correlation (g = "
       << real_text(std::round(10 * s.fit.inefficiency) / 10) << ") |\n|---|---|---|---|\n";
  for (std::size_t j = 0; j < s.fit.names.size(); ++j)
    md << "| " << s.fit.names[j] << " | " << sig_text(s.fit.value[j], 4) << " | " << sig_text(s.fit.sigma[j], 2) << " | "
       << sig_text(s.fit.sigma[j] * std::sqrt(s.fit.inefficiency), 2) << " |\n";
  md << "\nWeighted residual RMS (1 = fit to the noise):\n\n| run | stress | Z | fabric |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < s.objective.size(); ++k)
    md << "| " << s.objective[k] << " | " << sig_text(s.fit.stress_rms[k], 3) << " | " << sig_text(s.fit.Z_rms[k], 3)
       << " | " << sig_text(s.fit.fabric_rms[k], 3) << " |\n";
  if (!s.turn_dips.empty()) {
    // What the fitted turns say about the rigidity threshold, from the DEM alone.
    md << "\nDips of the fitted turns (DEM; minima of 5-sample running means over the steady value before the turn) "
          "and the rigidity threshold each implies, zeta_c = (Z_min/Z_ss - p_min/p_ss) / (1 - p_min/p_ss); the "
          "law's network_rigidity is "
       << real_text(s.fit.material.has("network_rigidity")
                        ? std::round(1000 * s.fit.material.real("network_rigidity")) / 1000
                        : 0.0)
       << ":\n\n| run | turn | Z_min/Z_ss | p_min/p_ss | implied zeta_c |\n|---|---|---|---|---|\n";
    for (const auto& d : s.turn_dips)
      md << "| " << d.label << " | " << real_text(d.angle) << " deg | " << real_text(std::round(1000 * d.Z_min) / 1000)
         << " | " << real_text(std::round(1000 * d.p_min) / 1000) << " | "
         << (std::isnan(d.zeta_c) ? std::string("- (p does not dip)") : real_text(std::round(1000 * d.zeta_c) / 1000))
         << " |\n";
  }
  for (const auto& n : s.notes) md << "\nNote: " << n << "\n";
  if (!s.identifiability.empty())
    md << "\n## Identifiability\n\nOne-sigma intervals relative to max(|value|, typical size), linearised "
          "(s^2 (J_S^T J_S)^+ with the rows S of one run or of all; s^2 of the whole fit; the last column g s^2, "
          "g the statistical inefficiency of the residuals, which are correlated in time). Bold: above the "
          "`Determined` fraction; the keys fixed are those above it in the column of all fitted runs with "
          "s^2.\n\n"
       << s.identifiability;

  std::ostringstream csv;
  csv << std::setprecision(10);
  csv << "block,t,strain_after_switch,dem_sxy,dem_p,dem_Z,dem_A,dem_angle,zr_sxy,zr_p,szr_sxy,szr_p,szr_Z,szr_A,szr_angle,"
         "szr_sxy_sigma,szr_p_sigma\n";
  std::vector<std::string> pngs;
  std::string plot_note;
  for (std::size_t b = 0; b < s.comparisons.size(); ++b) {
    const auto& c = s.comparisons[b];
    md << "\n## " << c.label << (s.in_sample ? " (IN THE FIT: diagnostic)" : " (held out)")
       << "\n\nNRMS = RMS(model - DEM)/RMS(DEM) over reversed strain 0.." << real_text(c.metric_strain)
       << "; e = sqrt(max(0, NRMS^2 - floor^2)), the excess over the DEM's noise floor; minima and 90 % "
          "rebuild on 5-sample running means, p_ss and Z_ss the means over the 5 % of the time before the switch; "
          "strains are reversed strains; sxy is the shear stress along the current shear direction.\n\n"
       << comparison_table(c);
    if (!std::isnan(c.inside_sxy))
      md << "\nDEM samples inside the 95 % band of structured_zr (parameter covariance, linearised, widened by the "
            "statistical inefficiency g = "
         << real_text(std::round(10 * c.inefficiency) / 10) << " of the fit's residuals) over the same window: sigma_xy "
         << real_text(std::round(1000 * c.inside_sxy) / 10) << " %, p " << real_text(std::round(1000 * c.inside_p) / 10)
         << " %; with the DEM's per-sample scatter added: sigma_xy "
         << real_text(std::round(1000 * c.inside_noise_sxy) / 10) << " %, p "
         << real_text(std::round(1000 * c.inside_noise_p) / 10)
         << " %; with every sample counted as independent (g = 1): sigma_xy "
         << real_text(std::round(1000 * c.inside_independent_sxy) / 10) << " %, p "
         << real_text(std::round(1000 * c.inside_independent_p) / 10) << " %.\n";
    const auto &d = c.series[0], &z = c.series[1], &m = c.series[2];
    auto at = [](const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : NAN; };
    for (std::size_t i = 0; i < c.t.size(); ++i)
      csv << b << ',' << c.t[i] << ',' << std::abs(c.shear_rate) * (c.t[i] - c.switch_time) << ',' << d.sxy[i] << ','
          << d.p[i] << ',' << at(d.Z, i) << ',' << at(d.fabric_magnitude, i) << ',' << at(d.fabric_angle, i) << ','
          << z.sxy[i] << ',' << z.p[i] << ',' << m.sxy[i] << ',' << m.p[i] << ',' << m.Z[i] << ','
          << m.fabric_magnitude[i] << ',' << m.fabric_angle[i] << ',' << at(m.band_sxy, i) << ',' << at(m.band_p, i)
          << '\n';
  }
  write_file_atomic(dir + "/structure_comparison.csv", csv.str());
  for (std::size_t b = 0; b < s.comparisons.size(); ++b) {
    const auto& c = s.comparisons[b];
    const auto& m = c.series[2];
    if (plots) {
      const std::string png = "structure_reversal" + (b ? "_" + std::to_string(b) : std::string()) + ".png";
      std::ostringstream gp;
      gp << "set output '" << png << "'\nset termoption noenhanced\nset datafile separator ','\n"
         << "set multiplot layout 2,3 title '" << (s.in_sample ? "In the fit (diagnostic)" : "Held out")
         << ": DEM, ZR law, structured_zr (" << c.label << ")'\n"
         << "set xlabel 'reversed strain'\nset xrange [-0.5:*]\nset xtics "
         << (std::abs(c.shear_rate) * (c.t.back() - c.switch_time) > 1.5 ? "0.5" : "0.25")
         << "\nset key bottom right\nset grid\n"
         << "cond(col) = (column(1) == " << b << " ? column(col) : NaN)\n";
      auto panel = [&](const std::string& ylabel, int dem_col, int zr_col, int szr_col, int band_col = 0) {
        gp << "set ylabel '" << ylabel << "'\nplot ";
        if (band_col > 0)
          gp << "'../structure_comparison.csv' skip 1 using 3:(cond(" << szr_col << ") - 1.96 * cond(" << band_col
             << ")):(cond(" << szr_col << ") + 1.96 * cond(" << band_col
             << ")) with filledcurves lc rgb '#f4b0b0' title '95 % band', ";
        gp << "'../structure_comparison.csv' skip 1 using 3:(cond(" << dem_col
           << ")) with lines lw 1 lc rgb 'gray40' title 'DEM'";
        if (zr_col > 0)
          gp << ", '' skip 1 using 3:(cond(" << zr_col << ")) with lines lw 2 lc rgb 'blue' title 'ZR'";
        gp << ", '' skip 1 using 3:(cond(" << szr_col << ")) with lines lw 2 lc rgb 'red' title 'structured_zr'\n";
      };
      panel("sigma_xy", 4, 9, 11, m.band_sxy.empty() ? 0 : 16);
      panel("p", 5, 10, 12, m.band_p.empty() ? 0 : 17);
      panel("Z", 6, 0, 13);
      panel("|dev A|", 7, 0, 14);
      panel("fabric angle [deg]", 8, 0, 15);
      gp << "unset multiplot\n";
      std::string reason;
      if (run_gnuplot(dir + "/plots", png + ".gp", gp.str(), reason))
        pngs.push_back("plots/" + png);
      else
        plot_note = reason;
    }
  }
  md << "\n";
  for (const auto& p : pngs) md << "![" << p << "](" << p << ")\n\n";
  if (!plot_note.empty()) md << "Plots: " << plot_note << "\n";
  write_file_atomic(dir + "/structure.md", md.str());
}

}  // namespace grainflow::calibration
