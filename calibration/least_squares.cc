#include "calibration/least_squares.h"

#include <cmath>

#include "common/parameters.h"

namespace grainflow::calibration {
namespace {

Eigen::VectorXd clamp(const Eigen::VectorXd& p, const LeastSquaresProblem& q) {
  return p.cwiseMax(q.lower).cwiseMin(q.upper);
}

Eigen::MatrixXd jacobian(const LeastSquaresProblem& q, const Eigen::VectorXd& p, const Eigen::VectorXd& r0,
                         double step) {
  const int n = int(p.size());
  Eigen::MatrixXd J(r0.size(), n);
  for (int j = 0; j < n; ++j) {
    double h = step * std::max(std::abs(p[j]), std::abs(q.typical[j]));
    if (h == 0) h = 1e-8;
    Eigen::VectorXd pp = p;
    // Step away from an upper bound (one-sided difference inside the box).
    if (p[j] + h > q.upper[j]) h = -h;
    pp[j] = p[j] + h;
    J.col(j) = (q.residuals(pp) - r0) / h;
  }
  return J;
}

// The largest damping (relative to the diagonal of J^T J) of a step that may end the
// iteration on a small change.
constexpr double kConvergedDamping = 1.0;

// One Levenberg-Marquardt run from p0 to its stop; the covariance is the caller's.
LeastSquaresResult levenberg_marquardt(const LeastSquaresProblem& q, const Eigen::VectorXd& p0,
                                       const LeastSquaresOptions& o) {
  const int n = int(p0.size());
  if (q.lower.size() != n || q.upper.size() != n || q.typical.size() != n)
    throw std::invalid_argument("least squares: bounds and typical sizes differ from the parameter count");
  LeastSquaresResult res;
  Eigen::VectorXd p = clamp(p0, q);
  Eigen::VectorXd r = q.residuals(p);
  double rss = r.squaredNorm();
  if (!std::isfinite(rss)) throw InputError("least squares: the residuals are not finite at the starting point");
  double lambda = 1e-3;
  Eigen::MatrixXd J = jacobian(q, p, r, o.jacobian_step);
  for (res.iterations = 0; res.iterations < o.max_iterations; ++res.iterations) {
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    Eigen::VectorXd d = A.diagonal().cwiseMax(1e-30);
    bool improved = false;
    for (int tries = 0; tries < 30; ++tries) {
      Eigen::MatrixXd M = A;
      M.diagonal() += lambda * d;
      const Eigen::VectorXd step = -M.ldlt().solve(g);
      const Eigen::VectorXd p_new = clamp(p + step, q);
      const Eigen::VectorXd r_new = q.residuals(p_new);
      const double rss_new = r_new.squaredNorm();
      if (std::isfinite(rss_new) && rss_new < rss) {
        const double change = (rss - rss_new) / std::max(rss, 1e-300);
        const double step_size = ((p_new - p).cwiseQuotient(q.typical.cwiseAbs().cwiseMax(1e-300))).norm();
        p = p_new;
        r = r_new;
        rss = rss_new;
        // A small change or step means convergence only for a step near Gauss-Newton's: after
        // rejections the damping is large and the accepted step tiny whatever the distance to
        // the minimum (a clean exponential stopped at T = 3.5 for 6 with the damping at 8e7).
        // A minimum the damped steps cannot leave ends in the branch below.
        const bool gauss_newton_like = lambda <= kConvergedDamping;
        lambda = std::max(lambda / 5, 1e-12);
        improved = true;
        if (gauss_newton_like && (change < o.relative_tolerance || step_size < o.step_tolerance)) res.converged = true;
        break;
      }
      lambda *= 10;
    }
    if (!improved) {
      // No downhill step even with a tiny, steepest-descent-like step: a minimum (in the box).
      res.converged = true;
      res.message = "no further decrease of the residual";
      break;
    }
    J = jacobian(q, p, r, o.jacobian_step);
    if (res.converged) {
      res.message = "converged";
      break;
    }
  }
  if (!res.converged) res.message = "iteration limit reached";
  res.p = p;
  res.rss = rss;
  res.residual_count = int(r.size());
  res.jacobian = J;
  return res;
}

}  // namespace

LeastSquaresResult solve_least_squares(const LeastSquaresProblem& q, const Eigen::VectorXd& p0,
                                       const LeastSquaresOptions& o) {
  LeastSquaresResult res = levenberg_marquardt(q, p0, o);
  for (int k = 0; k < o.restarts; ++k) {
    LeastSquaresResult next = levenberg_marquardt(q, res.p, o);
    const bool gain = next.rss < res.rss * (1 - o.restart_gain);
    next.iterations += res.iterations;
    if (next.rss <= res.rss) res = std::move(next);
    if (!gain) break;
  }
  const int n = int(res.p.size());
  const Eigen::VectorXd& p = res.p;
  const Eigen::MatrixXd& J = res.jacobian;
  const double rss = res.rss;
  res.at_bound.assign(n, false);
  std::vector<int> free;
  for (int j = 0; j < n; ++j) {
    const double tol = 1e-9 * std::max(1.0, std::abs(q.typical[j]));
    res.at_bound[j] = std::abs(p[j] - q.lower[j]) < tol || std::abs(p[j] - q.upper[j]) < tol;
    if (!res.at_bound[j]) free.push_back(j);
  }
  const int dof = res.residual_count - int(free.size());
  res.residual_variance = dof > 0 ? rss / dof : NAN;
  res.covariance = Eigen::MatrixXd::Zero(n, n);
  if (!free.empty()) {
    Eigen::MatrixXd Jf(J.rows(), free.size());
    for (std::size_t k = 0; k < free.size(); ++k) Jf.col(k) = J.col(free[k]);
    const Eigen::MatrixXd Af = Jf.transpose() * Jf;
    // Pseudo-inverse: an unidentifiable direction shows up as a huge variance, not a NaN.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Af, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::VectorXd s = svd.singularValues();
    Eigen::VectorXd sinv(s.size());
    for (int k = 0; k < s.size(); ++k) sinv[k] = 1.0 / std::max(s[k], 1e-14 * s[0] + 1e-300);
    const Eigen::MatrixXd Ainv = svd.matrixV() * sinv.asDiagonal() * svd.matrixU().transpose();
    for (std::size_t a = 0; a < free.size(); ++a)
      for (std::size_t b = 0; b < free.size(); ++b) res.covariance(free[a], free[b]) = res.residual_variance * Ainv(a, b);
  }
  res.sigma = res.covariance.diagonal().cwiseAbs().cwiseSqrt();
  return res;
}

}  // namespace grainflow::calibration
