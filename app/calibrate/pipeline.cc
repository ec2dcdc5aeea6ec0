#include "app/calibrate/pipeline.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "calibration/model_series.h"
#include "constitutive/coefficient_laws/dense_slow_flow.h"
#include "app/calibrate/report.h"

namespace grainflow::calibration {

SectionSpec fit_section() {
  using K = PatternKind;
  return {"Fit",
          {{"Mode", "both", K::Selection, 0, 0, "steady|transient|both",
            "steady: c1..c4 by the exact steady inversion; transient: least squares of the model against start-up and "
            "cessation series; both: the two, compared on the reversal (parameters.json = steady)"},
           {"Stress", "contact", K::Selection, 0, 0, "contact|total", "fit the contact part or contact + kinetic"},
           {"Steady start strain", "-1", K::Double, -1, 1e300, "",
            "strain gamma_dot*t after which a run counts as steady; < 0: automatic (MSER-5 on sigma_xy, sigma_yy)"},
           {"Blocks", "10", K::Integer, 2, 1000, "", "blocks of the steady window for the standard errors"},
           {"Drift tolerance", "4", K::Double, 0, 1e300, "",
            "largest difference of the two window halves, in standard errors, for a run to count as steady"},
           {"Tail start", "-1", K::Double, -1, 1e300, "", "contact age where the exponential tail starts; < 0: automatic"},
           {"Tail min counts", "100", K::Double, 1, 1e300, "", "counts the age tail must hold"},
           {"Fit tau_p", "false", K::Bool, 0, 0, "", "transient mode: fit tau_p too (otherwise fixed at the tail value)"},
           {"Bound factor", "10", K::Double, 1, 1e300, "",
            "transient bounds: c in [c0 - F|c0|, c0 + F|c0|] about the steady inversion, tau_p in [tau_p/F, F tau_p]"},
           {"Lower bounds", "", K::DoubleList, -1e300, 1e300, "", "explicit lower bounds c1,c2,c3,c4[,tau_p] (override)"},
           {"Upper bounds", "", K::DoubleList, -1e300, 1e300, "", "explicit upper bounds c1,c2,c3,c4[,tau_p] (override)"},
           {"Power laws", "auto", K::Selection, 0, 0, "auto|true|false",
            "fit q = A gamma^n over the shear rates (true: an error with fewer than two rates; auto: where possible)"},
           {"Rest shear rate", "0", K::Double, 0, 1e300, "",
            "gamma_min of the table law (rest after cessation is the law at this rate) [1/time]; 0: slowest calibrated rate"},
           {"Cessation skip", "-1", K::Double, -1, 1e300, "",
            "time after a cessation left out of the decay fit (the fast drop) [time]; < 0: two samples"},
           {"Plots", "true", K::Bool, 0, 0, "", "write PNG plots with gnuplot (skipped, and said so, without gnuplot)"}}};
}

SectionSpec sweep_section() {
  using K = PatternKind;
  return {"Sweep",
          {{"Runs", "", K::TextList, 0, 0, "",
            "existing DEM output directories (stress.csv, ages.csv, summary.json), relative to the scene file; when "
            "given, no DEM is run"},
           {"DEM scene", "", K::Text, 0, 0, "", "DEM scene to start from (relative to this scene file)"},
           {"Volume fractions", "", K::DoubleList, 0, 1, "", "volume fractions of the sweep"},
           {"Shear rates", "", K::DoubleList, 1e-300, 1e300, "", "shear rates of the sweep [1/time]"},
           {"Protocols", "steady, cessation, reversal", K::TextList, 0, 0, "",
            "protocols to run: steady (= start-up), cessation, reversal, rate_step, rotation (the DEM scene's Rate "
            "factor and Rotation angle; reversal, rate_step and rotation are held out of every fit)"},
           {"Seeds", "1", K::Integer, 1, 1000, "", "independent replicas of every run"},
           {"Jobs", "1", K::Integer, 1, 1024, "", "DEM runs at the same time"},
           {"Switch time", "0", K::Double, 0, 1e300, "",
            "time of the reversal / cessation [time]; 0: the DEM scene's value"},
           {"End time", "0", K::Double, 0, 1e300, "", "end of every run [time]; 0: the DEM scene's value"},
           {"Fixed tau_p", "0", K::Double, 0, 1e300, "",
            "tau_p of every run [time] (age histograms then not needed); 0: measure from ages.csv"}}};
}

FitSettings fit_settings(const ParameterValues& fit, const ParameterValues& sweep) {
  FitSettings s;
  s.mode = fit.text("Mode");
  s.stress_name = fit.text("Stress");
  s.part = stress_part(s.stress_name);
  s.steady.start_strain = fit.real("Steady start strain");
  s.steady.blocks = int(fit.integer("Blocks"));
  s.steady.drift_z = fit.real("Drift tolerance");
  s.tail.tail_start = fit.real("Tail start");
  s.tail.min_counts = fit.real("Tail min counts");
  s.transient.fit_tau_p = fit.boolean("Fit tau_p");
  s.transient.bound_factor = fit.real("Bound factor");
  s.transient.lower = fit.reals("Lower bounds");
  s.transient.upper = fit.reals("Upper bounds");
  s.power_laws = fit.text("Power laws");
  s.rest_rate = fit.real("Rest shear rate");
  s.cessation_skip = fit.real("Cessation skip");
  s.fixed_tau_p = sweep.real("Fixed tau_p");
  return s;
}

std::vector<DemRun> read_runs(const std::vector<std::string>& dirs, const FitSettings& settings) {
  std::vector<DemRun> runs;
  // ages.csv is optional per run: tau_p comes from the runs of a state that have one
  // (calibrate_runs names the state and its runs when none has).
  (void)settings;
  for (const auto& d : dirs) runs.push_back(read_dem_run(d, false));
  return runs;
}

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

SteadyAverage pool(const std::vector<SteadyAverage>& w) {
  SteadyAverage p = w.front();
  const double n = double(w.size());
  if (w.size() == 1) return p;
  p.mean.setZero();
  p.cov_mean.setZero();
  p.sample_std.setZero();
  p.inefficiency.setZero();
  double Z = 0, Z2 = 0;
  for (const auto& a : w) {
    p.mean += a.mean / n;
    p.cov_mean += a.cov_mean / (n * n);
    p.sample_std += a.sample_std / n;
    p.inefficiency += a.inefficiency / n;
    Z += a.Z / n;
    Z2 += a.Z_se * a.Z_se / (n * n);
  }
  if (w.size() >= 3) {
    // Independent replicas: the scatter of the run means is the honest error.
    Eigen::Matrix<double, 6, 6> between = Eigen::Matrix<double, 6, 6>::Zero();
    for (const auto& a : w) between += (a.mean - p.mean) * (a.mean - p.mean).transpose();
    between /= (n - 1) * n;
    if (between.trace() > p.cov_mean.trace()) p.cov_mean = between;
  }
  p.Z = Z;
  p.Z_se = std::sqrt(Z2);
  return p;
}

/// Sums the histograms of runs with the same bins (independent seeds).
std::optional<AgeHistogram> summed_ages(const std::vector<const DemRun*>& runs) {
  std::optional<AgeHistogram> h;
  for (const DemRun* r : runs) {
    if (!r->ages) continue;
    if (!h) {
      h = *r->ages;
      continue;
    }
    if (r->ages->lo != h->lo || r->ages->hi != h->hi) continue;  // different bins: first one only
    for (std::size_t i = 0; i < h->live.size(); ++i) h->live[i] += r->ages->live[i];
    if (h->ended.size() == r->ages->ended.size())
      for (std::size_t i = 0; i < h->ended.size(); ++i) h->ended[i] += r->ages->ended[i];
  }
  return h;
}

}  // namespace

CalibrationResult calibrate_runs(const std::vector<DemRun>& runs, const FitSettings& settings) {
  CalibrationResult res;
  res.settings = settings;
  if (runs.empty()) throw InputError("calibration: no DEM runs");
  // Group by state.
  for (const DemRun& r : runs) {
    const double phi = r.summary.volume_fraction, g = std::abs(r.protocol.shear_rate);
    auto it = std::find_if(res.states.begin(), res.states.end(), [&](const StatePoint& s) {
      return std::abs(s.phi - phi) < 1e-9 && std::abs(s.gamma_dot - g) < 1e-9 * g;
    });
    if (it == res.states.end()) {
      res.states.emplace_back();
      it = res.states.end() - 1;
      it->phi = phi;
      it->gamma_dot = g;
    }
    if (r.protocol.kind == "steady") it->steady_runs.push_back(&r);
    if (r.protocol.kind == "cessation") it->cessation_runs.push_back(&r);
    if (r.protocol.kind == "reversal") it->reversal_runs.push_back(&r);
    if (r.protocol.kind == "rate_step" || r.protocol.kind == "rotation") it->other_runs.push_back(&r);
  }
  std::sort(res.states.begin(), res.states.end(), [](const StatePoint& a, const StatePoint& b) {
    return a.phi != b.phi ? a.phi < b.phi : a.gamma_dot < b.gamma_dot;
  });
  const bool want_steady = settings.mode != "transient", want_transient = settings.mode != "steady";
  double slowest = INFINITY;
  for (const auto& s : res.states) slowest = std::min(slowest, s.gamma_dot);
  const double gamma_min = settings.rest_rate > 0 ? settings.rest_rate : slowest;

  for (StatePoint& st : res.states) {
    const std::string where = "state phi = " + num(st.phi) + ", gamma_dot = " + num(st.gamma_dot);
    // Steady averages: steady runs over their whole length, cessation runs before the switch.
    // Reversal runs are held out of everything.
    std::vector<const DemRun*> fit_runs = st.steady_runs;
    fit_runs.insert(fit_runs.end(), st.cessation_runs.begin(), st.cessation_runs.end());
    if (fit_runs.empty())
      throw InputError(where + ": only reversal runs, which are held out of the fit; add a steady or cessation run");
    // A branch that switches at (or just after) its first sample has no steady window: it
    // enters the transient fit and the validation only.
    std::vector<const DemRun*> window_runs;
    for (const DemRun* r : fit_runs)
      if (r->protocol.kind == "steady" || r->protocol.switch_index >= std::size_t(4 * settings.steady.blocks))
        window_runs.push_back(r);
      else
        st.notes.push_back(r->label() + ": " + std::to_string(r->protocol.switch_index) +
                           " samples before the switch, not in the steady average");
    if (window_runs.empty()) window_runs = fit_runs;  // steady_average then says what is missing
    for (const DemRun* r : window_runs) {
      const std::size_t end = r->protocol.kind == "steady" ? r->stress.size() : r->protocol.switch_index;
      st.windows.push_back(steady_average(r->stress, settings.part, end, settings.steady, r->dir));
    }
    st.steady = pool(st.windows);
    st.noise_std = st.steady.sample_std;
    st.inefficiency = std::max({st.steady.inefficiency[0], st.steady.inefficiency[1], st.steady.inefficiency[2],
                                st.steady.inefficiency[3]});
    // tau_p.
    CalibrationPoint p;
    p.phi = st.phi;
    p.gamma_dot = st.gamma_dot;
    if (settings.fixed_tau_p > 0) {
      p.tau_p = {settings.fixed_tau_p, 0.0, "fixed"};
    } else {
      // The ages of every run of the state: ages.csv holds the steady window (before any
      // switch), whatever the protocol, so reversal and branch runs count too.
      std::vector<const DemRun*> all = fit_runs;
      for (const auto* list : {&st.reversal_runs, &st.other_runs}) all.insert(all.end(), list->begin(), list->end());
      auto h = summed_ages(all);
      if (!h) {
        std::string names;
        for (const DemRun* r : all) names += (names.empty() ? "" : ", ") + r->dir;
        throw InputError(where + ": none of its runs has an ages.csv (" + names +
                         "); give one, or set Sweep/Fixed tau_p to calibrate without age histograms");
      }
      st.tail = fit_exponential_tail(h->lo, h->hi, h->live, settings.tail, h->path + " (live ages)");
      p.tau_p = {st.tail->tau, st.tail->sigma, "estimate"};
      if (!h->ended.empty()) {
        try {
          st.tail_ended = fit_exponential_tail(h->lo, h->hi, h->ended, settings.tail, h->path + " (ended lifetimes)");
          p.tau_p_ended = {st.tail_ended->tau, st.tail_ended->sigma, "estimate"};
        } catch (const InputError& e) {
          st.notes.push_back(std::string("ended-contact lifetimes: ") + e.what());
        }
      }
    }
    // tau_f.
    st.tau_f = extract_tau_f(fit_runs.front()->summary, st.cessation_runs, settings.part, where, settings.cessation_skip);
    p.tau_f = st.tau_f.estimate;
    p.tau_f_model = st.tau_f.model_value;
    p.tau_f_model_note = st.tau_f.note;
    p.runs = int(fit_runs.size());
    for (const DemRun* r : fit_runs) p.sources.push_back(r->dir);
    // c1..c4 by the steady inversion (also the start of the transient fit).
    st.inversion = invert_steady(st.steady.mean, st.steady.cov_mean, st.gamma_dot, p.tau_p, p.tau_f_model);
    for (int i = 0; i < 4; ++i) p.c[i] = st.inversion.c[i];
    st.steady_point = p;
    if (want_transient) {
      std::vector<const DemRun*> tr = st.steady_runs;
      tr.insert(tr.end(), st.cessation_runs.begin(), st.cessation_runs.end());
      st.transient = fit_transient(tr, settings.part, p, gamma_min, st.noise_std, st.inefficiency, settings.transient);
    }
  }

  auto make_file = [&](const std::string& mode, bool transient) {
    ParametersFile f;
    f.fit_mode = mode;
    f.stress = settings.stress_name;
    f.gamma_min = gamma_min;
    for (const auto& st : res.states) f.points.push_back(transient ? st.transient->point : st.steady_point);
    return f;
  };
  if (want_steady) {
    res.steady_parameters = make_file("steady", false);
    res.have_steady = true;
  }
  if (want_transient) {
    res.transient_parameters = make_file("transient", true);
    res.have_transient = true;
  }

  // Laws over gamma_eq, per phi.
  if (settings.power_laws != "false") {
    std::map<double, std::vector<const StatePoint*>> by_phi;
    for (const auto& st : res.states) by_phi[st.phi].push_back(&st);
    for (auto* file : {&res.steady_parameters, &res.transient_parameters}) {
      if ((file == &res.steady_parameters && !res.have_steady) || (file == &res.transient_parameters && !res.have_transient))
        continue;
      for (const auto& [phi, sts] : by_phi) {
        if (sts.size() < 2 && settings.power_laws == "auto") {
          if (file == &res.primary())
            res.notes.push_back("phi = " + num(phi) + ": one shear rate, no power laws over gamma_eq");
          continue;
        }
        std::vector<const CalibrationPoint*> pts;
        for (const auto& q : file->points)
          if (std::abs(q.phi - phi) < 1e-9) pts.push_back(&q);
        auto fit = [&](const std::string& name, auto value, auto sigma) {
          std::vector<double> g, q, sq;
          for (std::size_t i = 0; i < pts.size(); ++i) {
            g.push_back(pts[i]->gamma_dot);
            q.push_back(value(i));
            sq.push_back(sigma(i));
          }
          try {
            file->laws.push_back(fit_power_law(name, phi, g, q, sq));
          } catch (const InputError& e) {
            if (std::set<double>(g.begin(), g.end()).size() < 2) throw;  // one rate asked for a law
            if (file == &res.primary()) res.notes.push_back(e.what());
          }
        };
        fit("tau_p", [&](std::size_t i) { return pts[i]->tau_p.value; }, [&](std::size_t i) { return pts[i]->tau_p.sigma; });
        fit("kappa", [&](std::size_t i) { return constitutive::dense_kappa(pts[i]->tau_p.value, pts[i]->gamma_dot); },
            [&](std::size_t i) { return constitutive::dense_kappa(pts[i]->tau_p.sigma, pts[i]->gamma_dot); });
        for (int k = 0; k < 4; ++k)
          fit("c" + std::to_string(k + 1), [&](std::size_t i) { return pts[i]->c[k].value; },
              [&](std::size_t i) { return pts[i]->c[k].sigma; });
        if (file == &res.primary()) {
          // Seed-004 rate index of the measured steady stress.
          auto stress_fit = [&](const std::string& name, auto get, auto get_se) {
            std::vector<double> g, q, sq;
            for (const StatePoint* st : sts) {
              g.push_back(st->gamma_dot);
              q.push_back(get(*st));
              sq.push_back(get_se(*st));
            }
            try {
              const PowerLaw l = fit_power_law(name, phi, g, q, sq);
              file->laws.push_back(l);
              res.rate_indices.push_back(rate_index(l));
            } catch (const InputError& e) {
              res.notes.push_back(e.what());
            }
          };
          stress_fit("sxy", [](const StatePoint& s) { return s.steady.mean[3]; },
                     [](const StatePoint& s) { return s.steady.se()[3]; });
          stress_fit("syy", [](const StatePoint& s) { return s.steady.mean[1]; },
                     [](const StatePoint& s) { return s.steady.se()[1]; });
          stress_fit("pressure", [](const StatePoint& s) { return s.steady.pressure(); },
                     [](const StatePoint& s) {
                       return std::sqrt(s.steady.cov_mean.topLeftCorner<3, 3>().sum()) / 3;
                     });
        }
      }
    }
  }

  // Validation: every reversal (held out of every fit) and every cessation (held out of the
  // steady fit only), with the parameters of each mode.
  for (auto& st : res.states) {
    auto run_all = [&](const ParametersFile& f, const std::string& mode) {
      const auto model = table_model(f, true);
      for (const DemRun* r : st.reversal_runs) res.validations.push_back(validate(*r, *model, settings.part, mode, true));
      for (const DemRun* r : st.other_runs) res.validations.push_back(validate(*r, *model, settings.part, mode, true));
      for (const DemRun* r : st.cessation_runs)
        res.validations.push_back(validate(*r, *model, settings.part, mode, mode == "steady"));
    };
    if (res.have_steady) run_all(res.steady_parameters, "steady");
    if (res.have_transient) run_all(res.transient_parameters, "transient");
    if (st.reversal_runs.empty())
      res.notes.push_back("state phi = " + num(st.phi) + ", gamma_dot = " + num(st.gamma_dot) +
                          ": no reversal run, no held-out validation there");
    for (const auto& n : flow_admissibility_notes(st.steady_point, "steady")) st.notes.push_back(n);
    if (st.transient)
      for (const auto& n : flow_admissibility_notes(st.transient->point, "transient")) st.notes.push_back(n);
  }
  return res;
}

std::vector<std::string> flow_admissibility_notes(const CalibrationPoint& p, const std::string& mode) {
  std::vector<std::string> notes;
  const Estimate& c4 = p.c[3];
  if (std::isfinite(c4.value) && c4.value < 0) {
    std::ostringstream m;
    m << mode << " fit: c4 = " << c4.value;
    if (std::isfinite(c4.sigma)) m << " +- " << c4.sigma;
    m << " < 0, a negative instantaneous viscosity: the point driver integrates this law, Couette flows refuse it "
         "(their momentum equation would be ill-posed; docs/flow.md, Known limits)";
    notes.push_back(m.str());
  }
  return notes;
}

}  // namespace grainflow::calibration
