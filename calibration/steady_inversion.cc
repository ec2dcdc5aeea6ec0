#include "calibration/steady_inversion.h"

#include <cmath>

#include "constitutive/steady_shear.h"

namespace grainflow::calibration {

SteadyInversion invert_steady(const constitutive::Vec6& mean, const Eigen::Matrix<double, 6, 6>& cov_mean, double g,
                              const Estimate& tau_p, double tau_f) {
  // Inputs x = (sxx, syy, szz, sxy, tau_p).
  Eigen::Matrix<double, 5, 1> x;
  x << mean[0], mean[1], mean[2], mean[3], tau_p.value;
  auto f = [&](const Eigen::Matrix<double, 5, 1>& v) {
    const constitutive::SteadyShearStress s{v[0], v[1], v[2], v[3]};
    const auto k = constitutive::invert_steady_shear(s, g, v[4], tau_f);
    return Eigen::Vector4d(k.c1, k.c2, k.c3, k.c4);
  };
  const Eigen::Vector4d c0 = f(x);
  Eigen::Matrix<double, 5, 5> C = Eigen::Matrix<double, 5, 5>::Zero();
  const int idx[4] = {0, 1, 2, 3};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) C(a, b) = cov_mean(idx[a], idx[b]);
  C(4, 4) = std::isfinite(tau_p.sigma) ? tau_p.sigma * tau_p.sigma : 0.0;
  // The inversion is linear in the stress and smooth in tau_p: central differences are exact
  // to rounding for the stress and second order for tau_p.
  Eigen::Matrix<double, 4, 5> J;
  for (int j = 0; j < 5; ++j) {
    const double h = 1e-6 * std::max(std::abs(x[j]), j == 4 ? tau_p.value : mean.head<4>().cwiseAbs().maxCoeff() + 1e-300);
    Eigen::Matrix<double, 5, 1> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (f(xp) - f(xm)) / (2 * h);
  }
  SteadyInversion out;
  out.covariance = J * C * J.transpose();
  for (int i = 0; i < 4; ++i) out.c[i] = {c0[i], std::sqrt(std::max(0.0, out.covariance(i, i))), "estimate"};
  return out;
}

}  // namespace grainflow::calibration
