#include "calibration/tail_fit.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/parameters.h"

namespace grainflow::calibration {
namespace {

struct Tail {
  std::vector<double> a, b, n;  // bin edges relative to the tail start, counts
  double N = 0;
};

double bin_mass(double a, double b, double tau) {
  return std::exp(-a / tau) - (std::isinf(b) ? 0.0 : std::exp(-b / tau));
}

// Profile log-likelihood sum n_i ln f_i - N ln sum f_i.
double profile(const Tail& t, double tau) {
  double s = 0, l = 0;
  for (std::size_t i = 0; i < t.n.size(); ++i) {
    const double f = bin_mass(t.a[i], t.b[i], tau);
    s += f;
    if (t.n[i] > 0) {
      if (!(f > 0)) return -INFINITY;
      l += t.n[i] * std::log(f);
    }
  }
  return s > 0 ? l - t.N * std::log(s) : -INFINITY;
}

double deviance(const Tail& t, double tau, double& amplitude) {
  double s = 0;
  for (std::size_t i = 0; i < t.n.size(); ++i) s += bin_mass(t.a[i], t.b[i], tau);
  amplitude = t.N / s;
  double D = 0;
  for (std::size_t i = 0; i < t.n.size(); ++i) {
    const double mu = amplitude * bin_mass(t.a[i], t.b[i], tau);
    D += 2 * ((t.n[i] > 0 ? t.n[i] * std::log(t.n[i] / mu) : 0.0) - (t.n[i] - mu));
  }
  return D;
}

struct Fit1 {
  double tau, lmax, D, A;
  int dof;
  double N = 0;      // counts in the tail
  double sigma = 0;  // quasi-Poisson sigma of tau (curvature, widened by max(1, D/dof))
};

Fit1 fit_tail(const Tail& t) {
  double span = 0, width = INFINITY;
  for (std::size_t i = 0; i < t.n.size(); ++i) {
    if (std::isfinite(t.b[i])) {
      span = std::max(span, t.b[i]);
      width = std::min(width, t.b[i] - t.a[i]);
    } else {
      span = std::max(span, t.a[i]);
    }
  }
  double u_lo = std::log(width / 20), u_hi = std::log(100 * span);
  // Coarse grid, then golden section around the best node (the profile is unimodal in
  // practice; the grid guards against flat regions).
  const int G = 40;
  int best = 0;
  double best_l = -INFINITY;
  for (int k = 0; k <= G; ++k) {
    const double l = profile(t, std::exp(u_lo + (u_hi - u_lo) * k / G));
    if (l > best_l) {
      best_l = l;
      best = k;
    }
  }
  double a = u_lo + (u_hi - u_lo) * std::max(0, best - 1) / G, b = u_lo + (u_hi - u_lo) * std::min(G, best + 1) / G;
  const double gr = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
  double f1 = profile(t, std::exp(x1)), f2 = profile(t, std::exp(x2));
  for (int it = 0; it < 100 && b - a > 1e-10; ++it) {
    if (f1 > f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - gr * (b - a), f1 = profile(t, std::exp(x1));
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + gr * (b - a), f2 = profile(t, std::exp(x2));
    }
  }
  Fit1 f;
  f.tau = std::exp(0.5 * (a + b));
  f.lmax = profile(t, f.tau);
  f.D = deviance(t, f.tau, f.A);
  f.dof = int(t.n.size()) - 2;
  f.N = t.N;
  const double h = 1e-3 * f.tau;
  const double l2 = (profile(t, f.tau + h) - 2 * f.lmax + profile(t, f.tau - h)) / (h * h);
  f.sigma = l2 < 0 ? std::sqrt(std::max(1.0, f.dof > 0 ? f.D / f.dof : 1.0) / -l2) : INFINITY;
  return f;
}

}  // namespace

TailFit fit_exponential_tail(const std::vector<double>& lo, const std::vector<double>& hi,
                             const std::vector<double>& counts, const TailFitSettings& settings,
                             const std::string& where) {
  const std::size_t m = counts.size();
  if (lo.size() != m || hi.size() != m) throw InputError(where + ": histogram edges and counts differ in length");
  for (double c : counts)
    if (!(c >= 0)) throw InputError(where + ": negative or non-numeric count in the age histogram");
  std::size_t last = m;
  while (last > 0 && counts[last - 1] <= 0) --last;
  if (last == 0) throw InputError(where + ": the age histogram is empty");
  auto tail_from = [&](std::size_t k) {
    Tail t;
    for (std::size_t i = k; i < last; ++i) {
      t.a.push_back(lo[i] - lo[k]);
      t.b.push_back(hi[i] - lo[k]);
      t.n.push_back(counts[i]);
      t.N += counts[i];
    }
    return t;
  };
  auto admissible = [&](const Tail& t) {
    int nonempty = 0;
    for (double c : t.n) nonempty += c > 0;
    return t.N >= settings.min_counts && nonempty >= settings.min_bins && int(t.n.size()) >= 4;
  };
  std::vector<std::size_t> starts;
  std::vector<Fit1> fits;
  TailFit out;
  // Candidate starts: every bin, thinned to about 60 candidates for long histograms.
  std::size_t n_adm = 0;
  for (std::size_t k = 0; k < last && admissible(tail_from(k)); ++k) ++n_adm;
  const std::size_t stride = settings.tail_start >= 0 ? 1 : std::max<std::size_t>(1, (n_adm + 59) / 60);
  for (std::size_t k = 0; k < last; k += stride) {
    if (settings.tail_start >= 0 && hi[k] <= settings.tail_start) continue;
    const Tail t = tail_from(k);
    if (!admissible(t)) break;
    starts.push_back(k);
    fits.push_back(fit_tail(t));
    out.start_ages.push_back(lo[k]);
    out.tau_by_start.push_back(fits.back().tau);
    if (settings.tail_start >= 0) break;
  }
  if (starts.empty()) {
    std::ostringstream msg;
    msg << where << ": no exponential tail to fit: fewer than " << settings.min_counts << " counts in at least "
        << settings.min_bins << " non-empty bins" << (settings.tail_start >= 0 ? " beyond the given tail start" : "");
    throw InputError(msg.str());
  }
  std::size_t chosen = 0;
  if (settings.tail_start < 0) {
    // Dispersion of the far tail: median D/dof over the later half of the admissible starts.
    std::vector<double> later;
    for (std::size_t j = fits.size() / 2; j < fits.size(); ++j) later.push_back(fits[j].D / std::max(1, fits[j].dof));
    std::nth_element(later.begin(), later.begin() + later.size() / 2, later.end());
    const double plateau = std::max(1.0, later[later.size() / 2]);
    chosen = fits.size() - 1;
    for (std::size_t j = 0; j < fits.size(); ++j) {
      const double dof = std::max(1, fits[j].dof);
      if (!(fits[j].D / dof < plateau * (1 + 3 * std::sqrt(2 / dof)))) continue;
      // Stability: the fit from where half of these counts remain must agree within two
      // combined sigmas (a head mistaken for tail shifts tau; the dispersion test alone
      // cannot see that when snapshots over-disperse every bin).
      std::size_t j2 = j;
      while (j2 + 1 < fits.size() && fits[j2].N > 0.5 * fits[j].N) ++j2;
      if (j2 != j && std::abs(fits[j].tau - fits[j2].tau) >
                         2 * std::sqrt(fits[j].sigma * fits[j].sigma + fits[j2].sigma * fits[j2].sigma))
        continue;
      chosen = j;
      break;
    }
  }
  const Fit1& f = fits[chosen];
  const Tail t = tail_from(starts[chosen]);
  out.first_bin = starts[chosen];
  out.tail_start = lo[starts[chosen]];
  out.tau = f.tau;
  out.amplitude = f.A;
  out.counts = t.N;
  out.deviance = f.D;
  out.dof = f.dof;
  out.dispersion = std::max(1.0, f.dof > 0 ? f.D / f.dof : 1.0);
  // Curvature of the profile in tau.
  const double h = 1e-3 * f.tau;
  const double l2 = (profile(t, f.tau + h) - 2 * f.lmax + profile(t, f.tau - h)) / (h * h);
  out.sigma = l2 < 0 ? std::sqrt(out.dispersion / -l2) : INFINITY;
  // Profile-likelihood interval: l(tau) = lmax - dispersion z^2 / 2.
  const double drop = 0.5 * settings.z * settings.z * out.dispersion;
  auto edge = [&](double dir) {
    double inner = std::log(f.tau), outer = inner + dir * 0.1;
    int grow = 0;
    while (profile(t, std::exp(outer)) > f.lmax - drop && grow++ < 60) outer += dir * 0.5;
    if (grow > 60) return dir > 0 ? INFINITY : 0.0;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (inner + outer);
      (profile(t, std::exp(mid)) > f.lmax - drop ? inner : outer) = mid;
    }
    return std::exp(0.5 * (inner + outer));
  };
  out.ci_lo = edge(-1);
  out.ci_hi = edge(+1);
  return out;
}

}  // namespace grainflow::calibration
