#include "calibration/global_search.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>
#include <random>

#include "common/parameters.h"

#ifdef GRAINFLOW_HAVE_NLOPT
#include <nlopt.h>
#endif

namespace grainflow::calibration {

namespace {

// Ranges wider than this many typical sizes are sampled geometrically.
constexpr double kLinearRange = 100.0;

double scale_of(const LeastSquaresProblem& q, int j) {
  const double t = std::abs(q.typical[j]);
  return t > 0 ? t : std::max(1e-12, 1e-3 * (q.upper[j] - q.lower[j]));
}

bool geometric(const LeastSquaresProblem& q, int j) { return (q.upper[j] - q.lower[j]) / scale_of(q, j) > kLinearRange; }

double rss_at(const LeastSquaresProblem& q, const Eigen::VectorXd& p) {
  const double v = q.residuals(p).squaredNorm();
  return std::isfinite(v) ? v : 1e300;
}

Eigen::VectorXd to_parameters(const LeastSquaresProblem& q, const Eigen::VectorXd& u) {
  Eigen::VectorXd p(u.size());
  for (int j = 0; j < int(u.size()); ++j) p[j] = from_unit(q, j, u[j]);
  return p;
}

LeastSquaresResult polish(const LeastSquaresProblem& q, const Eigen::VectorXd& p, const LeastSquaresOptions& o) {
  try {
    return solve_least_squares(q, p, o);
  } catch (const InputError&) {
    // Residuals not finite at this start (the model fails there): not a candidate.
    LeastSquaresResult r;
    r.p = p;
    return r;
  }
}

#ifdef GRAINFLOW_HAVE_NLOPT
struct NloptData {
  const LeastSquaresProblem* q;
  int evaluations = 0;
  std::exception_ptr error;
  nlopt_opt opt = nullptr;
};

double nlopt_objective(unsigned n, const double* u, double* grad, void* data) {
  auto* d = static_cast<NloptData*>(data);
  (void)grad;  // derivative-free algorithms only
  ++d->evaluations;
  try {
    const double v = rss_at(*d->q, to_parameters(*d->q, Eigen::Map<const Eigen::VectorXd>(u, n)));
    return std::min(v, 1e100);  // BOBYQA needs finite values
  } catch (...) {
    // An exception must not cross NLopt's C code: keep it and stop.
    d->error = std::current_exception();
    nlopt_force_stop(d->opt);
    return 1e100;
  }
}

Eigen::VectorXd nlopt_search(const LeastSquaresProblem& q, const Eigen::VectorXd& u0, const GlobalSearchOptions& o,
                             int& evaluations) {
  const unsigned n = unsigned(u0.size());
  NloptData data;
  data.q = &q;
  nlopt_opt opt = nlopt_create(NLOPT_G_MLSL_LDS, n);
  nlopt_opt local = nlopt_create(NLOPT_LN_BOBYQA, n);
  data.opt = opt;
  nlopt_set_xtol_rel(local, 1e-3);
  nlopt_set_ftol_rel(local, 1e-6);
  nlopt_set_maxeval(local, std::max(20 * int(n), o.evaluations / 8));
  nlopt_set_local_optimizer(opt, local);
  std::vector<double> lo(n, 0.0), hi(n, 1.0);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, nlopt_objective, &data);
  nlopt_set_maxeval(opt, o.evaluations);
  nlopt_srand(o.seed);
  std::vector<double> x(u0.data(), u0.data() + n);
  double f = 0;
  nlopt_optimize(opt, x.data(), &f);  // a stop at maxeval is the normal end
  nlopt_destroy(local);
  nlopt_destroy(opt);
  evaluations = data.evaluations;
  if (data.error) std::rethrow_exception(data.error);
  return Eigen::Map<Eigen::VectorXd>(x.data(), n);
}
#endif

}  // namespace

bool have_nlopt() {
#ifdef GRAINFLOW_HAVE_NLOPT
  return true;
#else
  return false;
#endif
}

double from_unit(const LeastSquaresProblem& q, int j, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double lo = q.lower[j], hi = q.upper[j];
  if (!geometric(q, j)) return lo + u * (hi - lo);
  const double t = scale_of(q, j);
  return std::min(hi, lo + t * std::expm1(u * std::log1p((hi - lo) / t)));
}

double to_unit(const LeastSquaresProblem& q, int j, double p) {
  const double lo = q.lower[j], hi = q.upper[j];
  p = std::clamp(p, lo, hi);
  if (!geometric(q, j)) return (p - lo) / (hi - lo);
  const double t = scale_of(q, j);
  return std::log1p((p - lo) / t) / std::log1p((hi - lo) / t);
}

Eigen::VectorXd halton_point(long k, const Eigen::VectorXd& shift) {
  static const int primes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53,
                               59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};
  if (shift.size() > 32) throw InputError("Halton sequence: at most 32 dimensions");
  Eigen::VectorXd u(shift.size());
  for (int j = 0; j < int(shift.size()); ++j) {
    // Radical inverse of k in base b.
    const int b = primes[j];
    double f = 1.0, r = 0.0;
    for (long i = k; i > 0; i /= b) f /= b, r += f * double(i % b);
    u[j] = std::fmod(r + shift[j], 1.0);
  }
  return u;
}

GlobalSearchResult global_least_squares(const LeastSquaresProblem& q, const Eigen::VectorXd& p0,
                                        const GlobalSearchOptions& o, const LeastSquaresOptions& local) {
  const int n = int(p0.size());
  for (int j = 0; j < n; ++j)
    if (!std::isfinite(q.lower[j]) || !std::isfinite(q.upper[j]) || !(q.upper[j] > q.lower[j]))
      throw InputError("global search: parameter " + std::to_string(j) + " needs finite bounds lower < upper");
  GlobalSearchResult out;
  out.method = o.method == "auto" ? (have_nlopt() ? "nlopt" : "halton") : o.method;
  std::vector<Eigen::VectorXd> starts = {p0};
  if (out.method == "nlopt") {
#ifdef GRAINFLOW_HAVE_NLOPT
    Eigen::VectorXd u0(n);
    for (int j = 0; j < n; ++j) u0[j] = to_unit(q, j, p0[j]);
    starts.push_back(to_parameters(q, nlopt_search(q, u0, o, out.evaluations)));
#else
    throw InputError("global search: method nlopt, but grainflow was built without NLopt (use halton or auto)");
#endif
  } else if (out.method == "halton") {
    if (o.samples < 1 || o.polished < 1) throw InputError("global search: samples and polished must be positive");
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    Eigen::VectorXd shift(n);
    for (int j = 0; j < n; ++j) shift[j] = uniform(rng);
    std::vector<std::pair<double, Eigen::VectorXd>> sampled;
    for (int k = 1; k <= o.samples; ++k) {
      const Eigen::VectorXd p = to_parameters(q, halton_point(k, shift));
      sampled.emplace_back(rss_at(q, p), p);
      ++out.evaluations;
    }
    std::stable_sort(sampled.begin(), sampled.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (int k = 0; k < std::min(o.polished, int(sampled.size())); ++k) starts.push_back(sampled[k].second);
  } else {
    throw InputError("global search: unknown method '" + o.method + "' (auto, nlopt, halton)");
  }
  // Every start gets a short polish; only the best is polished to the end (with its restarts).
  // In a flat valley the iteration crawls: polishing each start to the end cost ~100
  // iterations of 15 evaluations per start and chose the same valley.
  LeastSquaresOptions brief = local;
  brief.max_iterations = std::min(local.max_iterations, o.brief_iterations);
  brief.restarts = 0;
  bool have = false;
  for (const auto& s : starts) {
    LeastSquaresResult r = polish(q, s, brief);
    out.local_rss.push_back(r.rss);
    if (std::isfinite(r.rss) && (!have || r.rss < out.best.rss)) out.best = std::move(r), have = true;
  }
  if (!have) throw InputError("global search: the residuals are not finite at any start");
  if (!(out.best.converged && local.restarts == 0)) {
    LeastSquaresResult r = polish(q, out.best.p, local);
    r.iterations += out.best.iterations;
    if (std::isfinite(r.rss) && r.rss <= out.best.rss) out.best = std::move(r);
  }
  return out;
}

}  // namespace grainflow::calibration
