#include "calibration/mu_i_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "calibration/least_squares.h"
#include "common/io.h"
#include "common/json_output.h"
#include "common/run_format.h"

namespace grainflow::calibration {

using constitutive::MuIParameters;
using json = nlohmann::json;

namespace {

std::string str(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

struct HeldFit {
  Eigen::VectorXd x;           // every parameter: the fitted leading ones, the held rest
  Eigen::MatrixXd covariance;  // of the fitted ones
  LeastSquaresResult result;
  int dof = 0;
};

/// Fits the first n entries of `start` (the others held) to the weighted residuals
/// r(x) = (model - data) / sigma. The covariance is (J^T J)^+ at the solution, scaled by
/// max(1, chi2/dof) where dof > 0 (scatter beyond the stated errors widens it); dof = 0 keeps
/// the stated errors alone. The pseudo-inverse turns an undetermined direction into a huge
/// variance instead of a NaN.
HeldFit fit_leading(const Eigen::VectorXd& start, int n,
                    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& residuals,
                    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const Eigen::VectorXd& typical) {
  auto full = [&](const Eigen::VectorXd& q) {
    Eigen::VectorXd x = start;
    x.head(n) = q;
    return x;
  };
  LeastSquaresProblem prob;
  prob.residuals = [&](const Eigen::VectorXd& q) { return residuals(full(q)); };
  prob.lower = lower.head(n);
  prob.upper = upper.head(n);
  prob.typical = typical.head(n);
  LeastSquaresOptions opt;
  opt.max_iterations = 500;
  opt.relative_tolerance = 1e-14;
  HeldFit f;
  f.result = solve_least_squares(prob, start.head(n), opt);
  f.x = full(f.result.p);
  f.dof = int(f.result.residual_count) - n;
  const Eigen::MatrixXd A = f.result.jacobian.transpose() * f.result.jacobian;
  f.covariance = A.completeOrthogonalDecomposition().pseudoInverse();
  if (f.dof > 0) f.covariance *= std::max(1.0, f.result.rss / f.dof);
  return f;
}

Estimate estimate(double value, double variance, bool free) {
  Estimate e;
  e.value = value;
  e.sigma = free ? std::sqrt(std::max(variance, 0.0)) : NAN;
  e.kind = free ? "estimate" : "assumed";
  return e;
}

std::size_t distinct(const std::vector<double>& x) {
  // Values equal to 1e-9 relative are the same state (a rate written with rounding).
  std::vector<double> v = x;
  std::sort(v.begin(), v.end());
  std::size_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (i == 0 || std::abs(v[i] - v[i - 1]) > 1e-9 * std::max(std::abs(v[i]), 1e-300)) ++n;
  return n;
}

void note_undetermined(const std::string& name, const Estimate& e, std::vector<std::string>& notes) {
  if (e.kind == "estimate" && !(e.sigma < std::abs(e.value)))
    notes.push_back(name + " = " + str(e.value) + " +- " + str(e.sigma) +
                    ": not determined by these points (standard error larger than the value)");
}

/// InputError naming the point where I or its standard error `sigma` is not positive.
void check_point(const MuIPoint& q, const std::string& fit, const std::string& sigma_name, double sigma) {
  if (!(q.I > 0) || !(sigma > 0))
    throw InputError(fit + ": point " + q.source + " has I = " + str(q.I) + ", " + sigma_name + " = " + str(sigma) +
                     " (both must be positive)");
}

json estimate_json(const Estimate& e) {
  return {{"value", json_number(e.value)}, {"sigma", json_number(e.sigma)}, {"kind", e.kind}};
}

}  // namespace

MuIPoint mu_i_point(const DemRun& run, StressPart part, const SteadySettings& settings) {
  const std::size_t end = run.protocol.kind == "steady" ? run.stress.size() : run.protocol.switch_index;
  const SteadyAverage a = steady_average(run.stress, part, end, settings, run.dir);
  MuIPoint pt;
  pt.source = run.dir;
  pt.phi = run.summary.volume_fraction;
  pt.gamma_dot = run.protocol.shear_rate;
  const double p = a.pressure(), sxy = a.mean[3];
  if (!(p > 0) || !(std::abs(pt.gamma_dot) > 0)) {
    std::ostringstream m;
    m << run.dir << ": steady pressure " << p << " and shear rate " << pt.gamma_dot
      << " must be positive for an inertial number";
    throw InputError(m.str());
  }
  // Delta method on the block covariance: grad p = -(1, 1, 1, 0, 0, 0)/3, grad sxy = e_xy.
  Vec6 gp = Vec6::Zero(), gmu = Vec6::Zero();
  gp.head<3>().setConstant(-1.0 / 3.0);
  const double sign = pt.gamma_dot > 0 ? 1.0 : -1.0;
  gmu = -(sign * sxy / (p * p)) * gp;
  gmu[3] = sign / p;
  pt.pressure = p;
  pt.sigma_pressure = std::sqrt(std::max(0.0, double(gp.transpose() * a.cov_mean * gp)));
  pt.mu = sign * sxy / p;
  pt.sigma_mu = std::sqrt(std::max(0.0, double(gmu.transpose() * a.cov_mean * gmu)));

  const std::string path = run.dir + "/" + run_format::kSummaryFile;
  const json j = json::parse(read_text_file(path), nullptr, false);
  const auto particles = j.is_object() ? j.find("particles") : j.end();
  if (particles == j.end() || !particles->is_object() || !particles->contains("radius") ||
      !particles->contains("density"))
    throw InputError(path + ": no particles/radius and particles/density: the inertial number needs the grain "
                            "diameter and density (docs/dem.md, summary.json)");
  pt.grain_diameter = 2.0 * read_json_number(*particles, "radius");
  pt.grain_density = read_json_number(*particles, "density");
  // I = |g| d sqrt(rho_s / p): sigma_I / I = sigma_p / (2 p).
  pt.I = std::abs(pt.gamma_dot) * pt.grain_diameter * std::sqrt(pt.grain_density / p);
  pt.sigma_I = 0.5 * pt.I * pt.sigma_pressure / p;
  return pt;
}

MuIFriction fit_mu_i_friction(const std::vector<MuIPoint>& points, const MuIParameters& assumed,
                              std::vector<std::string>& notes) {
  if (points.empty()) throw InputError("mu(I) fit: no steady points");
  std::vector<double> Is;
  for (const auto& q : points) {
    check_point(q, "mu(I) fit", "sigma_mu", q.sigma_mu);
    Is.push_back(q.I);
  }
  MuIFriction f;
  f.points = int(points.size());
  f.free = int(std::min<std::size_t>(3, distinct(Is)));
  // Parameters (mu_s, mu_2 - mu_s, ln I_0): the box keeps mu_2 >= mu_s and I_0 > 0.
  const double mu_min = std::min_element(points.begin(), points.end(), [](auto& a, auto& b) { return a.mu < b.mu; })->mu;
  const char* names[3] = {"mu_s", "mu_2 - mu_s", "I0"};
  auto fit_with = [&](int n) {
    return fit_leading(
        Eigen::Vector3d(mu_min, assumed.mu_2 - assumed.mu_s, std::log(assumed.I_0)), n,
        [&](const Eigen::VectorXd& x) {
          MuIParameters m;
          m.mu_s = x[0];
          m.mu_2 = x[0] + x[1];
          m.I_0 = std::exp(x[2]);
          Eigen::VectorXd r(points.size());
          for (std::size_t i = 0; i < points.size(); ++i)
            r[i] = (m.friction(points[i].I) - points[i].mu) / points[i].sigma_mu;
          return r;
        },
        Eigen::Vector3d(0, 0, std::log(1e-8)), Eigen::Vector3d(10, 10, std::log(1e4)), Eigen::Vector3d(0.3, 0.3, 1.0));
  };
  // A fit that stops at a bound has keys the points push out of the mu(I) shape (a saturated
  // or flat curve over the sampled I): it is redone with the last free key held (I0, then
  // mu_2 - mu_s) until no key sits at a bound.
  int n = f.free;
  HeldFit h = fit_with(n);
  while (n > 1) {
    int bound = -1;
    for (int k = 0; k < n; ++k)
      if (h.result.at_bound[k]) bound = k;
    if (bound < 0) break;
    notes.push_back(std::string("mu(I) fit: with ") + std::to_string(n) + " free keys " + names[bound] +
                    " stops at its bound (the points do not follow the full mu(I) shape); fitted again with " +
                    names[n - 1] + " held at its assumed value");
    h = fit_with(--n);
  }
  f.free = n;
  const LeastSquaresResult& r = h.result;
  const Eigen::VectorXd& x = h.x;
  f.dof = h.dof;
  f.chi2 = r.rss;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C.topLeftCorner(n, n) = h.covariance;
  // To (mu_s, mu_2, I_0): mu_2 = mu_s + dmu, I_0 = exp(l).
  const double I0 = std::exp(x[2]);
  Eigen::Matrix3d T;
  T << 1, 0, 0, 1, 1, 0, 0, 0, I0;
  f.covariance = T * C * T.transpose();
  f.mu_s = estimate(x[0], f.covariance(0, 0), n >= 1);
  f.mu_2 = estimate(x[0] + x[1], f.covariance(1, 1), n >= 2);
  f.I_0 = estimate(I0, f.covariance(2, 2), n >= 3);
  // slope s = dmu / I_0: grad (0, 1/I_0, -s) in (mu_s, dmu, ln I_0).
  const double s = x[1] / I0;
  const Eigen::Vector3d gs(0, 1 / I0, -s);
  f.initial_slope = estimate(s, gs.dot(C * gs), n >= 2);
  for (int k = 0; k < n; ++k)
    if (r.at_bound[k])
      notes.push_back(std::string("mu(I) fit: ") + names[k] + " stopped at its bound");
  if (n >= 2) note_undetermined("mu(I) fit: mu_2 - mu_s", estimate(x[1], C(1, 1), true), notes);
  if (distinct(Is) < 3)
    notes.push_back("mu(I) fit: " + std::to_string(distinct(Is)) + " distinct I: " +
                    (distinct(Is) == 1 ? "only mu(I) at that I is determined; mu_2 - mu_s and I0 are assumed"
                                       : "mu_s and the slope (mu_2 - mu_s)/I0 are determined; I0 is assumed"));
  note_undetermined("mu(I) fit: mu_s", f.mu_s, notes);
  note_undetermined("mu(I) fit: mu_2", f.mu_2, notes);
  note_undetermined("mu(I) fit: I0", f.I_0, notes);
  if (n == 3 && f.initial_slope.sigma < std::abs(s) && !(f.I_0.sigma < I0))
    notes.push_back("mu(I) fit: the points lie at I << I0: they determine mu_s and the initial slope (mu_2 - mu_s)/I0 = " +
                    str(s) + " +- " + str(f.initial_slope.sigma) + ", not mu_2 and I0 separately");
  if (f.dof > 0 && r.rss / f.dof > 4)
    notes.push_back("mu(I) fit: chi2/dof = " + str(r.rss / f.dof) +
                    ": the points scatter beyond their standard errors (covariance scaled by chi2/dof)");
  return f;
}

MuIDilatancy fit_mu_i_dilatancy(const std::vector<MuIPoint>& points, const MuIParameters& assumed,
                                std::vector<std::string>& notes) {
  if (points.empty()) throw InputError("phi(I) fit: no steady points");
  std::vector<double> phis;
  double phi_hi = 0, I_mean = 0, w_sum = 0;
  for (const auto& q : points) {
    check_point(q, "phi(I) fit", "sigma_I", q.sigma_I);
    phis.push_back(q.phi);
    phi_hi = std::max(phi_hi, q.phi);
    const double w = 1 / (q.sigma_I * q.sigma_I);
    I_mean += w * q.I;
    w_sum += w;
  }
  I_mean /= w_sum;
  MuIDilatancy d;
  d.points = int(points.size());
  d.free = distinct(phis) >= 2 ? 2 : 1;
  const int n = d.free;
  const HeldFit h = fit_leading(
      Eigen::Vector2d(phi_hi + assumed.phi_slope * I_mean, assumed.phi_slope), n,
      [&](const Eigen::VectorXd& x) {
        Eigen::VectorXd r(points.size());
        for (std::size_t i = 0; i < points.size(); ++i)
          r[i] = ((x[0] - points[i].phi) / x[1] - points[i].I) / points[i].sigma_I;
        return r;
      },
      Eigen::Vector2d(phi_hi + 1e-12, 1e-8), Eigen::Vector2d(0.74048, 1e4), Eigen::Vector2d(0.01, 0.1));
  const LeastSquaresResult& r = h.result;
  const Eigen::VectorXd& x = h.x;
  d.dof = h.dof;
  d.chi2 = r.rss;
  d.covariance.topLeftCorner(n, n) = h.covariance;
  d.phi_max = estimate(x[0], d.covariance(0, 0), true);
  d.b = estimate(x[1], d.covariance(1, 1), n >= 2);
  for (int k = 0; k < n; ++k)
    if (r.at_bound[k]) notes.push_back(std::string("phi(I) fit: ") + (k == 0 ? "phi_max" : "b") + " stopped at its bound");
  if (n == 1) {
    notes.push_back("phi(I) fit: one volume fraction (phi = " + str(phi_hi) + "): the points fix one point of the line, " +
                    "I* = " + str(I_mean) + "; b = " + str(x[1]) + " is assumed and phi_max = phi + b I*; every " +
                    "(phi_max, b) with (phi_max - phi)/b = I* gives the same flows at this phi");
    if (d.dof > 0 && r.rss / d.dof > 4)
      notes.push_back("phi(I) fit: at one phi the inertial number changes with the shear rate (chi2/dof = " +
                      str(r.rss / d.dof) + "): rigid grains would have one I per phi (p ~ gamma_dot^2); these do not");
  } else if (d.dof > 0 && r.rss / d.dof > 4) {
    notes.push_back("phi(I) fit: chi2/dof = " + str(r.rss / d.dof) +
                    ": the points scatter beyond their standard errors (covariance scaled by chi2/dof)");
  }
  note_undetermined("phi(I) fit: phi_max", d.phi_max, notes);
  note_undetermined("phi(I) fit: b", d.b, notes);
  return d;
}

MuIFit fit_mu_i(const std::vector<MuIPoint>& points, const MuIParameters& assumed) {
  if (points.empty()) throw InputError("mu(I) fit: no steady points");
  MuIFit fit;
  fit.points = points;
  fit.grain_diameter = points[0].grain_diameter;
  fit.grain_density = points[0].grain_density;
  for (const auto& q : points)
    if (std::abs(q.grain_diameter - fit.grain_diameter) > 1e-9 * fit.grain_diameter ||
        std::abs(q.grain_density - fit.grain_density) > 1e-9 * fit.grain_density)
      throw InputError("mu(I) fit: " + q.source + " has another grain (d = " + str(q.grain_diameter) + ", rho_s = " +
                       str(q.grain_density) + ") than " + points[0].source);
  fit.friction = fit_mu_i_friction(points, assumed, fit.notes);
  fit.dilatancy = fit_mu_i_dilatancy(points, assumed, fit.notes);
  return fit;
}

MuIParameters MuIFit::parameters() const {
  MuIParameters p;
  p.mu_s = friction.mu_s.value;
  p.mu_2 = friction.mu_2.value;
  p.I_0 = friction.I_0.value;
  p.phi_max = dilatancy.phi_max.value;
  p.phi_slope = dilatancy.b.value;
  p.grain_diameter = grain_diameter;
  p.grain_density = grain_density;
  return p;
}

json mu_i_json(const MuIFit& fit) {
  json keys = {{"mu_s", estimate_json(fit.friction.mu_s)},
               {"mu_2", estimate_json(fit.friction.mu_2)},
               {"I0", estimate_json(fit.friction.I_0)},
               {"phi_max", estimate_json(fit.dilatancy.phi_max)},
               {"phi_slope", estimate_json(fit.dilatancy.b)},
               {"grain_diameter", {{"value", json_number(fit.grain_diameter)}, {"kind", "exact"}}},
               {"grain_density", {{"value", json_number(fit.grain_density)}, {"kind", "exact"}}}};
  json pts = json::array();
  for (const auto& q : fit.points)
    pts.push_back({{"phi", json_number(q.phi)},
                   {"gamma_dot", json_number(q.gamma_dot)},
                   {"I", json_number(q.I)},
                   {"sigma_I", json_number(q.sigma_I)},
                   {"mu", json_number(q.mu)},
                   {"sigma_mu", json_number(q.sigma_mu)},
                   {"pressure", json_number(q.pressure)},
                   {"sigma_pressure", json_number(q.sigma_pressure)},
                   {"source", q.source}});
  auto cov = [](const Eigen::MatrixXd& c) {
    json rows = json::array();
    for (int i = 0; i < c.rows(); ++i) {
      json row = json::array();
      for (int k = 0; k < c.cols(); ++k) row.push_back(json_number(c(i, k)));
      rows.push_back(row);
    }
    return rows;
  };
  return {{"schema", "grainflow.mu_i"},
          {"version", 1},
          {"model", "mu_i"},
          {"keys", keys},
          {"initial_slope", estimate_json(fit.friction.initial_slope)},
          {"covariance_mu_s_mu_2_I0", cov(fit.friction.covariance)},
          {"covariance_phi_max_phi_slope", cov(fit.dilatancy.covariance)},
          {"friction_fit", {{"points", fit.friction.points}, {"free", fit.friction.free}, {"dof", fit.friction.dof},
                            {"chi2", json_number(fit.friction.chi2)}}},
          {"dilatancy_fit", {{"points", fit.dilatancy.points}, {"free", fit.dilatancy.free},
                             {"dof", fit.dilatancy.dof}, {"chi2", json_number(fit.dilatancy.chi2)}}},
          {"points", pts},
          {"notes", fit.notes}};
}

}  // namespace grainflow::calibration
