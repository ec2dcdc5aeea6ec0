#include "calibration/transient_fit.h"

#include <cmath>

#include "calibration/model_series.h"
#include "common/parameters.h"

namespace grainflow::calibration {

TransientFit fit_transient(const std::vector<const DemRun*>& runs, StressPart part, const CalibrationPoint& start,
                           double gamma_min, const Vec6& noise_std, double inefficiency, const TransientSettings& s) {
  if (runs.empty()) throw InputError("transient fit at phi = " + std::to_string(start.phi) + ", gamma_dot = " +
                                     std::to_string(start.gamma_dot) + ": no start-up or cessation run");
  const int np = s.fit_tau_p ? 5 : 4;
  const int comps[4] = {0, 1, 2, 3};
  Eigen::Vector4d w;
  for (int k = 0; k < 4; ++k) {
    if (!(noise_std[comps[k]] > 0))
      throw InputError("transient fit: zero noise in stress component " + std::to_string(k) +
                       " of the steady window: cannot weight the residuals");
    w[k] = 1.0 / noise_std[comps[k]];
  }
  std::vector<ProtocolSpec> protocols;
  int m = 0;
  for (const DemRun* r : runs) {
    protocols.push_back(protocol_of(*r));
    m += 4 * int(r->stress.size());
  }
  auto make_point = [&](const Eigen::VectorXd& p) {
    CalibrationPoint q = start;
    for (int i = 0; i < 4; ++i) q.c[i].value = p[i];
    if (s.fit_tau_p) q.tau_p.value = p[4];
    return q;
  };
  // Weighted residuals of the model with the coefficients of `q` against every run.
  auto residuals_of = [&](const CalibrationPoint& q) {
    Eigen::VectorXd r(m);
    const auto model = point_model(q, gamma_min);
    int o = 0;
    for (std::size_t j = 0; j < runs.size(); ++j) {
      const auto& st = runs[j]->stress;
      std::vector<Vec6> sim;
      try {
        sim = model_series(*model, protocols[j], start.phi, st.t, runs[j]->protocol.switch_index);
      } catch (const std::exception&) {
        r.setConstant(INFINITY);  // outside the model's domain: a rejected step
        return r;
      }
      for (std::size_t i = 0; i < st.size(); ++i) {
        const Vec6 d = st.stress(i, part);
        for (int k = 0; k < 4; ++k)  // each sample by its information (dem_run.h, residual_weight)
          r[o++] = w[k] * st.residual_weight(i, comps[k], part, noise_std[comps[k]]) * (sim[i][comps[k]] - d[comps[k]]);
      }
    }
    return r;
  };
  LeastSquaresProblem problem;
  problem.residuals = [&](const Eigen::VectorXd& p) { return residuals_of(make_point(p)); };
  Eigen::VectorXd p0(np), lo(np), hi(np), typ(np);
  const double F = s.bound_factor;
  for (int i = 0; i < 4; ++i) {
    const double c = start.c[i].value, mag = std::abs(c);
    p0[i] = c;
    const double span = mag > 0 ? F * mag : 1e300;
    lo[i] = c - span;
    hi[i] = c + span;
    typ[i] = mag > 0 ? mag : 1.0;
  }
  if (s.fit_tau_p) {
    p0[4] = start.tau_p.value;
    lo[4] = start.tau_p.value / F;
    hi[4] = start.tau_p.value * F;
    typ[4] = start.tau_p.value;
  }
  for (int i = 0; i < np && i < int(s.lower.size()); ++i) lo[i] = s.lower[i];
  for (int i = 0; i < np && i < int(s.upper.size()); ++i) hi[i] = s.upper[i];
  for (int i = 0; i < np; ++i)
    if (!(lo[i] <= p0[i] && p0[i] <= hi[i])) p0[i] = std::min(std::max(p0[i], lo[i]), hi[i]);
  problem.lower = lo;
  problem.upper = hi;
  problem.typical = typ;
  LeastSquaresOptions opt;
  opt.max_iterations = s.max_iterations;
  TransientFit out;
  out.lsq = solve_least_squares(problem, p0, opt);
  out.inefficiency = std::max(1.0, inefficiency);
  out.covariance = out.lsq.covariance * out.inefficiency;
  out.point = make_point(out.lsq.p);
  if (!s.fit_tau_p && std::isfinite(start.tau_p.sigma) && start.tau_p.sigma > 0) {
    // tau_p held at the tail value carries its own uncertainty into the c: by the implicit
    // function theorem at the optimum, dc/dtau_p = -(J^T J)^-1 J^T dr/dtau_p.
    const double h = 1e-4 * start.tau_p.value;
    CalibrationPoint shifted = out.point;
    shifted.tau_p.value += h;
    const Eigen::VectorXd r0 = residuals_of(out.point), r1 = residuals_of(shifted);
    const Eigen::VectorXd Jt = (r1 - r0) / h;
    const Eigen::MatrixXd& J = out.lsq.jacobian;
    const Eigen::VectorXd dc = -(J.transpose() * J).ldlt().solve(J.transpose() * Jt);
    out.covariance += dc * dc.transpose() * start.tau_p.sigma * start.tau_p.sigma;
  }
  out.chi2_per_dof = out.lsq.residual_variance;
  for (int i = 0; i < 4; ++i)
    out.point.c[i] = {out.lsq.p[i], std::sqrt(out.covariance(i, i)), out.lsq.at_bound[i] ? "at_bound" : "estimate"};
  if (s.fit_tau_p) out.point.tau_p = {out.lsq.p[4], std::sqrt(out.covariance(4, 4)), out.lsq.at_bound[4] ? "at_bound" : "estimate"};
  for (const DemRun* r : runs) out.runs.push_back(r->dir);
  return out;
}

}  // namespace grainflow::calibration
