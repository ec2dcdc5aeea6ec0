// Where a DEM run is steady, and the block averages of its stress there.
//
// The window starts at a given strain or, by default, where the Marginal Standard Error
// Rule (MSER-5, White 1997) puts the end of the start-up transient of sigma_xy and
// sigma_yy, and ends at the switch (or the end of the run). The window is split into
// `blocks` consecutive blocks; the covariance of the mean is the covariance of the block
// means divided by their number, which holds as long as a block is longer than the
// correlation time of the stress. A run whose two window halves differ by more than
// `drift_z` combined standard errors (sigma_xy or sigma_yy), or whose transient fills more
// than half of the run, never reached steady state: InputError naming the run.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "calibration/dem_run.h"

namespace grainflow::calibration {

struct SteadySettings {
  double start_strain = -1;  // < 0: automatic (MSER-5)
  int blocks = 10;
  double drift_z = 4.0;
};

struct SteadyAverage {
  std::size_t begin = 0, end = 0;  // sample range [begin, end)
  double t_begin = 0, t_end = 0;
  Vec6 mean = Vec6::Zero();
  Eigen::Matrix<double, 6, 6> cov_mean = Eigen::Matrix<double, 6, 6>::Zero();
  Vec6 sample_std = Vec6::Zero();  // standard deviation of single samples (noise level)
  /// Statistical inefficiency n var(mean) / var(sample) per component (1 for white noise):
  /// the factor by which correlated samples inflate the variance of a least-squares fit.
  Vec6 inefficiency = Vec6::Ones();
  double Z = NAN, Z_se = NAN;
  double pressure() const { return -(mean[0] + mean[1] + mean[2]) / 3; }
  Vec6 se() const { return cov_mean.diagonal().cwiseSqrt(); }
  double drift_z_sxy = 0, drift_z_syy = 0;
};

/// MSER-5 truncation point of x (index into x), searched over the first half.
std::size_t mser_truncation(const std::vector<double>& x);

/// Steady average of `s` (stress part `part`) over samples before `end_index`.
SteadyAverage steady_average(const StressSeries& s, StressPart part, std::size_t end_index,
                             const SteadySettings& settings, const std::string& where);

/// Mean and standard error of x[begin, end) by `blocks` block means.
void block_mean(const std::vector<double>& x, std::size_t begin, std::size_t end, int blocks, double& mean, double& se);

}  // namespace grainflow::calibration
