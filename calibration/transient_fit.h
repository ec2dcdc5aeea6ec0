// `transient` mode: c1..c4 (and optionally tau_p) by least squares of the model, integrated
// by the constitutive module from rest along each run's protocol, against the DEM start-up
// and cessation series at one state (phi, gamma_dot). Residuals: sxx, syy, szz, sxy of every
// sample, each divided by the single-sample noise of that component in the steady window.
// Levenberg-Marquardt with bounds (least_squares.h). Covariance s^2 (J^T J)^-1, multiplied
// by the statistical inefficiency of the DEM noise (correlated samples carry less
// information than independent ones; 1 for white noise).
#pragma once

#include <vector>

#include "calibration/dem_run.h"
#include "calibration/least_squares.h"
#include "calibration/parameters_file.h"

namespace grainflow::calibration {

struct TransientSettings {
  bool fit_tau_p = false;
  double bound_factor = 10;  // c in [c0 - F|c0|, c0 + F|c0|], tau_p in [tau_p/F, F tau_p]
  std::vector<double> lower, upper;  // explicit bounds (c1..c4[, tau_p]) override the factor
  int max_iterations = 60;
};

struct TransientFit {
  CalibrationPoint point;  // start point with c (and tau_p) replaced by the fit
  Eigen::MatrixXd covariance;
  LeastSquaresResult lsq;
  double inefficiency = 1;
  double chi2_per_dof = NAN;  // residual variance in units of the noise (1 if the model fits)
  std::vector<std::string> runs;
};

TransientFit fit_transient(const std::vector<const DemRun*>& runs, StressPart part, const CalibrationPoint& start,
                           double gamma_min, const Vec6& noise_std, double inefficiency, const TransientSettings& settings);

}  // namespace grainflow::calibration
