#include "calibration/tau_f.h"

#include <cmath>
#include <sstream>

#include "calibration/least_squares.h"
#include "common/parameters.h"

namespace grainflow::calibration {

double serial_tau_f(const RunSummary& s, const std::string& where) {
  const auto& p = s.contact_parameters;
  const std::pair<const char*, const char*> names[] = {{"R", "K"}, {"R_n", "K_n"}, {"Rn", "Kn"}, {"damping", "stiffness"}};
  for (const auto& [r, k] : names)
    if (p.count(r) && p.count(k)) {
      if (!(p.at(r) > 0 && p.at(k) > 0)) throw InputError(where + ": serial contact law needs R > 0 and K > 0");
      return p.at(r) / p.at(k);
    }
  if (p.count("tau_f") && p.at("tau_f") > 0) return p.at("tau_f");
  throw InputError(where + ": serial contact law without R and K in summary.json (contact_law parameters)");
}

namespace {
// The share of the stress after the fast drop that must decay for T to be read as tau_f.
constexpr double kMinDecayShare = 0.5;
}  // namespace

DecayFit fit_cessation_decay(const DemRun& run, StressPart part, double skip) {
  const auto& s = run.stress;
  const std::size_t k0 = run.protocol.switch_index;
  DecayFit d;
  if (k0 < 3 || k0 + 6 > s.size()) return d;
  const double ts = run.protocol.switch_time;
  d.s_switch = 0;
  const std::size_t nb = std::min<std::size_t>(5, k0);
  for (std::size_t i = k0 - nb; i < k0; ++i) d.s_switch += s.stress(i, part)[3] / nb;
  std::size_t a = k0;
  if (skip < 0) a = k0 + 2;
  else
    while (a < s.size() && s.t[a] < ts + skip) ++a;
  if (a + 5 > s.size()) return d;
  std::vector<double> t, y;
  for (std::size_t i = a; i < s.size(); ++i) {
    t.push_back(s.t[i] - ts);
    y.push_back(s.stress(i, part)[3]);
  }
  const std::size_t n = t.size();
  d.s_after = y.front();
  d.window = t.back();
  d.s_end = 0;
  const std::size_t tail = std::max<std::size_t>(1, n / 10);
  for (std::size_t i = n - tail; i < n; ++i) d.s_end += y[i] / tail;
  double early = 0;
  const std::size_t ne = std::min<std::size_t>(5, n);
  for (std::size_t i = 0; i < ne; ++i) early += y[i] / ne;
  if (std::abs(early) < 0.1 * std::abs(d.s_switch)) {
    // Nothing left to decay: the stress went in the fast drop (fluid-like rest).
    d.relaxed_in_drop = true;
    return d;
  }
  // Straight line y = a + b t: relative decay rate k = -b/a and its standard error.
  double mt = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mt += t[i] / n, my += y[i] / n;
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < n; ++i) stt += (t[i] - mt) * (t[i] - mt), sty += (t[i] - mt) * (y[i] - my);
  const double b = sty / stt, a0 = my - b * mt;
  double rss = 0;
  for (std::size_t i = 0; i < n; ++i) rss += std::pow(y[i] - a0 - b * t[i], 2);
  // Serial correlation of the residuals inflates the slope variance: lag-1 correction.
  double r1 = 0, r0 = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double e0 = y[i] - a0 - b * t[i], e1 = y[i + 1] - a0 - b * t[i + 1];
    r1 += e0 * e1;
    r0 += e0 * e0;
  }
  const double rho = r0 > 0 ? std::max(0.0, std::min(0.95, r1 / r0)) : 0.0;
  const double sb = std::sqrt(rss / (n - 2) / stt * (1 + rho) / (1 - rho));
  const double k = -b / a0, sk = std::abs(sb / a0);
  // Exponential fit s_inf + A exp(-t/T).
  LeastSquaresProblem q;
  q.residuals = [&](const Eigen::VectorXd& p) {
    Eigen::VectorXd r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = y[i] - (p[0] + p[1] * std::exp(-t[i] / p[2]));
    return r;
  };
  const double scale = std::max(std::abs(d.s_after), 1e-300);
  q.lower = Eigen::Vector3d(-10 * scale, -10 * scale, 1e-3 * d.window);
  q.upper = Eigen::Vector3d(10 * scale, 10 * scale, 1e3 * d.window);
  q.typical = Eigen::Vector3d(scale, scale, d.window);
  bool exp_ok = false;
  if (k > 3 * sk) {
    const double T0 = std::max(0.05 * d.window, std::min(d.window, 1.0 / k));
    const auto r = solve_least_squares(q, Eigen::Vector3d(d.s_end, d.s_after - d.s_end, T0));
    // Resolved: decay time inside the window, relative error below 1/2, a real drop, and a
    // relaxation of the stress rather than a settling onto a residual that stays: in the
    // model a finite tau_f takes the whole stress after the drop to zero, so at least half of
    // it must decay in the fit. (A dry packing's last 1 % settling in T = 0.37 onto a
    // residual of 3.82, once read as tau_f, gave the demo a c4 of -306: docs/calibration.md.)
    if (r.converged && !r.at_bound[2] && r.p[2] < d.window && r.sigma[2] < 0.5 * r.p[2] &&
        std::abs(r.p[1]) > 3 * std::sqrt(r.residual_variance) && std::abs(r.p[1]) >= kMinDecayShare * std::abs(d.s_after)) {
      d.decays = true;
      d.T = r.p[2];
      d.sigma_T = r.sigma[2];
      exp_ok = true;
    }
  }
  if (!exp_ok) d.lower_bound = 1.0 / (std::max(k, 0.0) + 2 * sk);
  return d;
}

TauFResult extract_tau_f(const RunSummary& summary, const std::vector<const DemRun*>& cessations, StressPart part,
                         const std::string& where, double skip) {
  TauFResult r;
  for (const DemRun* c : cessations) {
    r.decay = fit_cessation_decay(*c, part, skip);
    r.have_decay = true;
    break;
  }
  std::ostringstream note;
  if (summary.contact_law == "serial") {
    const double v = serial_tau_f(summary, where);
    r.estimate = {v, 0.0, "exact"};
    r.model_value = v;
    note << "serial contacts: tau_f = R/K = " << v;
    if (r.have_decay) {
      if (r.decay.decays)
        note << "; DEM decay after cessation T = " << r.decay.T << " +- " << r.decay.sigma_T << " (T/tau_f = " << r.decay.T / v
             << ")";
      else if (r.decay.relaxed_in_drop)
        note << "; after cessation sigma_xy fell below 10 % of its steady value within the fast drop (consistent with "
                "a tau_f shorter than the sampling interval)";
      else
        note << "; no resolved decay after cessation (T > " << r.decay.lower_bound << ")";
    }
  } else if (r.have_decay && r.decay.relaxed_in_drop) {
    r.estimate = {INFINITY, NAN, "assumed"};
    r.model_value = INFINITY;
    note << (summary.contact_law.empty() ? "contact law not stated" : summary.contact_law + " contacts")
         << ": sigma_xy fell below 10 % of its steady value within the fast drop after cessation (residual "
         << r.decay.s_end / r.decay.s_switch << "): the contacts opened, no force relaxation can be seen; the model uses tau_f = inf";
  } else if (r.have_decay && r.decay.decays) {
    r.estimate = {r.decay.T, r.decay.sigma_T, "estimate"};
    r.model_value = r.decay.T;
    note << (summary.contact_law.empty() ? "contact law not stated" : summary.contact_law + " contacts")
         << ": tau_f from the decay after cessation, T = " << r.decay.T << " +- " << r.decay.sigma_T;
  } else if (r.have_decay) {
    r.estimate = {r.decay.lower_bound, NAN, "lower_bound"};
    r.model_value = INFINITY;
    note << (summary.contact_law.empty() ? "contact law not stated" : summary.contact_law + " contacts")
         << ": no decay after cessation within " << r.decay.window << " time units: tau_f > " << r.decay.lower_bound
         << " (95 %); the model uses tau_f = inf";
  } else {
    r.estimate = {INFINITY, NAN, "assumed"};
    r.model_value = INFINITY;
    note << (summary.contact_law.empty() ? "contact law not stated" : summary.contact_law + " contacts")
         << ": no cessation run, tau_f not measured; the model uses tau_f = inf";
  }
  r.note = note.str();
  return r;
}

}  // namespace grainflow::calibration
