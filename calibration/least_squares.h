// Bounded non-linear least squares: Levenberg-Marquardt (Marquardt's diagonal scaling) with
// the step projected onto the box [lower, upper], and a forward-difference Jacobian.
// Covariance of the estimates: s^2 (J^T J)^-1 with s^2 = RSS / (m - n), over the parameters
// not held at a bound (those get zero variance and are flagged).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

namespace grainflow::calibration {

struct LeastSquaresProblem {
  /// r(p): the weighted residuals (size fixed for every p).
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> residuals;
  Eigen::VectorXd lower, upper;  // bounds (-inf/inf allowed)
  Eigen::VectorXd typical;       // typical magnitude of each parameter (difference steps)
};

struct LeastSquaresOptions {
  int max_iterations = 100;
  double relative_tolerance = 1e-8;  // stop when RSS changes by less than this (relative)
  double step_tolerance = 1e-10;     // or when the step is this small relative to typical
  // Forward-difference step of the Jacobian, relative to max(|p|, typical). Residuals from an
  // adaptive integration carry noise of about its tolerance eps: the step should be near
  // sqrt(eps) (the structure fit: 1e-4 at eps = 1e-9), else the Jacobian is that noise over
  // the step and the iteration stalls far from the minimum.
  double jacobian_step = 1e-6;
  // After a stop (converged, no decrease, iteration limit), start again from the end point
  // with a fresh damping and Jacobian, up to this many times while the RSS still falls by
  // more than restart_gain (relative): a stall in a flat valley is not a minimum.
  int restarts = 0;
  double restart_gain = 1e-5;
};

struct LeastSquaresResult {
  Eigen::VectorXd p;
  Eigen::MatrixXd covariance;   // s^2 (J^T J)^-1
  Eigen::VectorXd sigma;        // sqrt of the diagonal
  Eigen::MatrixXd jacobian;     // at the solution
  std::vector<bool> at_bound;
  double rss = NAN;
  double residual_variance = NAN;  // s^2
  int residual_count = 0;
  int iterations = 0;
  bool converged = false;
  std::string message;
};

LeastSquaresResult solve_least_squares(const LeastSquaresProblem& problem, const Eigen::VectorXd& p0,
                                       const LeastSquaresOptions& options = {});

}  // namespace grainflow::calibration
