#include "calibration/rate_laws.h"

#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <sstream>

#include "common/parameters.h"

namespace grainflow::calibration {

PowerLaw fit_power_law(const std::string& quantity, double phi, const std::vector<double>& gamma,
                       const std::vector<double>& q, const std::vector<double>& sigma_q) {
  std::set<double> distinct(gamma.begin(), gamma.end());
  std::ostringstream where;
  where << "power law of " << quantity << " over gamma_eq at phi = " << phi;
  if (distinct.size() < 2) {
    where << ": needs at least two shear rates, the sweep has " << distinct.size()
          << (distinct.empty() ? "" : " (gamma_dot = " + std::to_string(*distinct.begin()) + ")")
          << "; add rates to Sweep/Shear rates or set Fit/Power laws = false";
    throw InputError(where.str());
  }
  const std::size_t n = gamma.size();
  const double sign = q[0] < 0 ? -1.0 : 1.0;
  for (std::size_t i = 0; i < n; ++i)
    if (!(q[i] * sign > 0)) {
      where << ": " << quantity << " is zero or changes sign over the sweep (" << q[i] << " at gamma_dot = " << gamma[i]
            << "): no power law";
      throw InputError(where.str());
    }
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n), wts(n);
  for (std::size_t i = 0; i < n; ++i) {
    double s = sigma_q[i] / std::abs(q[i]);
    if (!(s > 0) || !std::isfinite(s)) s = 1e-3;  // an exact number: a small floor keeps the fit defined
    wts[i] = 1 / s;
    A(i, 0) = wts[i];
    A(i, 1) = wts[i] * std::log(gamma[i]);
    b[i] = wts[i] * std::log(std::abs(q[i]));
  }
  const Eigen::Matrix2d AtA = A.transpose() * A;
  const Eigen::Vector2d x = AtA.ldlt().solve(A.transpose() * b);
  Eigen::Matrix2d cov = AtA.inverse();
  const double chi2 = (A * x - b).squaredNorm();
  const int dof = int(n) - 2;
  PowerLaw l;
  l.quantity = quantity;
  l.phi = phi;
  l.sign = sign;
  l.prefactor = std::exp(x[0]);
  l.exponent = x[1];
  if (dof > 0) {
    l.chi2_per_dof = chi2 / dof;
    cov *= std::max(1.0, l.chi2_per_dof);
  }
  l.sigma_ln_prefactor = std::sqrt(cov(0, 0));
  l.sigma_exponent = std::sqrt(cov(1, 1));
  l.cov_ln_prefactor_exponent = cov(0, 1);
  l.gamma_lo = *distinct.begin();
  l.gamma_hi = *distinct.rbegin();
  l.points = int(n);
  return l;
}

RateIndex rate_index(const PowerLaw& law) {
  return {law.quantity, law.phi, law.exponent / 2, law.sigma_exponent / 2};
}

}  // namespace grainflow::calibration
