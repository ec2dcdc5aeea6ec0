// c1..c4 from a steady stress (docs/model.md, Zhang-Rauenzahn law) by the constitutive module's
// invert_steady_shear, with the uncertainty propagated linearly from the covariance of
// the block-averaged stress and the uncertainty of tau_p (independent of the stress).
#pragma once

#include <Eigen/Dense>

#include "calibration/parameters_file.h"
#include "constitutive/tensor.h"

namespace grainflow::calibration {

struct SteadyInversion {
  Estimate c[4];
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
};

/// mean: steady stress (Voigt), cov_mean: its covariance, g > 0 the shear rate.
SteadyInversion invert_steady(const constitutive::Vec6& mean, const Eigen::Matrix<double, 6, 6>& cov_mean, double g,
                              const Estimate& tau_p, double tau_f);

}  // namespace grainflow::calibration
