#include "fem/common/steady_couette.h"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <limits>
#include <sstream>

namespace grainflow::fem {

using constitutive::Mat3;

FlowCurve::FlowCurve(const constitutive::Model& model, double phi)
    : model_(model), phi_(phi), kink_rate_(model.flow_curve_kink_rate()) {}

Mat3 FlowCurve::tensor(double g) const { return model_.steady_shear_stress(g, phi_); }

double FlowCurve::rate(double s) const {
  if (s == 0) return 0;
  const double sign = s > 0 ? 1 : -1, target = std::abs(s);
  // Bracket in g > 0 by doubling/halving, then TOMS 748 on log g.
  double hi = 1.0;
  int guard = 0;
  while (stress(hi) < target && guard++ < 400) hi *= 4;
  double lo = hi / 4;
  guard = 0;
  while (stress(lo) > target && guard++ < 400) lo /= 4;
  if (!(stress(hi) >= target) || !(stress(lo) <= target)) {
    std::ostringstream m;
    m << "the steady flow curve of Material/Model (with its Material/Coefficient law) cannot be inverted at shear stress " << s
      << ": no shear rate in [" << lo << ", " << hi << "] gives it (check the values of subsection Material)";
    throw constitutive::NumericalError(m.str());
  }
  auto f = [&](double x) { return stress(std::exp(x)) / target - 1.0; };
  boost::uintmax_t iters = 200;
  const auto tol = [](double a, double b) { return std::abs(a - b) <= 1e-15 * std::max(1.0, std::abs(a)); };
  const double flo = f(std::log(lo)), fhi = f(std::log(hi));
  if (flo == 0) return sign * lo;
  if (fhi == 0) return sign * hi;
  const auto r = boost::math::tools::toms748_solve(f, std::log(lo), std::log(hi), flo, fhi, tol, iters);
  return sign * std::exp(0.5 * (r.first + r.second));
}

namespace {
// 5-point Gauss-Legendre on [-1, 1].
constexpr double kGx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
constexpr double kGw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                           0.2369268850561891};
constexpr int kIntervals = 256;
}  // namespace

double SteadyCylindricalCouette::integral(double C, double a, double b) const {
  // Split at the radius where |gamma_dot| crosses the law's kink so each piece is smooth.
  std::vector<double> cuts = {a, b};
  if (curve_.kink_rate() > 0) {
    const double s_kink = std::abs(curve_.stress(curve_.kink_rate()));
    const double r_kink = std::sqrt(std::abs(C) / s_kink);
    if (r_kink > a && r_kink < b) cuts.insert(cuts.begin() + 1, r_kink);
  }
  double sum = 0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    // Geometric subintervals: the band sits at the inner end.
    const double r0 = cuts[p], r1 = cuts[p + 1];
    const int n = std::max(4, int(kIntervals * (r1 - r0) / (Ro_ - Ri_)));
    for (int k = 0; k < n; ++k) {
      const double x0 = r0 + (r1 - r0) * k / n, x1 = r0 + (r1 - r0) * (k + 1) / n;
      for (int q = 0; q < 5; ++q) {
        const double r = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * kGx[q];
        sum += 0.5 * (x1 - x0) * kGw[q] * curve_.rate(C / (r * r)) / r;
      }
    }
  }
  return -sum;
}

SteadyCylindricalCouette::SteadyCylindricalCouette(const FlowCurve& curve, double inner_radius, double outer_radius,
                                                   double wall_speed)
    : curve_(curve), Ri_(inner_radius), Ro_(outer_radius), U_(wall_speed) {
  if (U_ != 0) {
    // u(R_i)/R_i = -integral gamma_dot/r dr is increasing in -C; solve for C on log|C|.
    const double sign = U_ > 0 ? -1.0 : 1.0, target = std::abs(U_) / Ri_;
    auto F = [&](double x) { return std::abs(integral(sign * std::exp(x), Ri_, Ro_)) / target - 1.0; };
    double x_hi = std::log(std::abs(curve_.stress(2 * std::abs(U_) / (Ro_ - Ri_))) * Ri_ * Ri_ + 1e-300);
    int guard = 0;
    while (F(x_hi) < 0 && guard++ < 200) x_hi += std::log(4.0);
    double x_lo = x_hi - std::log(4.0);
    guard = 0;
    while (F(x_lo) > 0 && guard++ < 200) x_lo -= std::log(4.0);
    boost::uintmax_t iters = 200;
    const auto tol = [](double a, double b) { return std::abs(a - b) <= 1e-14; };
    const auto r = boost::math::tools::toms748_solve(F, x_lo, x_hi, tol, iters);
    C_ = sign * std::exp(0.5 * (r.first + r.second));
  }
  // Table of u(r) from the outer wall inwards.
  const int n = 400;
  r_.resize(n + 1);
  u_.assign(n + 1, 0.0);
  for (int k = 0; k <= n; ++k) r_[k] = Ri_ + (Ro_ - Ri_) * k / n;
  if (U_ != 0) {
    double acc = 0;  // integral_{r_k}^{R_o} gamma_dot / r dr
    for (int k = n - 1; k >= 0; --k) {
      acc += -integral(C_, r_[k], r_[k + 1]);
      u_[k] = -r_[k] * acc;
    }
  }
}

double SteadyCylindricalCouette::velocity(double r) const {
  if (U_ == 0) return 0;
  r = std::clamp(r, Ri_, Ro_);
  const std::size_t n = r_.size() - 1;
  std::size_t k = std::min<std::size_t>(n - 1, std::size_t((r - Ri_) / (Ro_ - Ri_) * n));
  // Cubic Hermite with du/dr = u/r + gamma_dot (exact slopes at the nodes).
  const double h = r_[k + 1] - r_[k], t = (r - r_[k]) / h;
  const double d0 = u_[k] / r_[k] + shear_rate(r_[k]), d1 = u_[k + 1] / r_[k + 1] + shear_rate(r_[k + 1]);
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t), h01 = t * t * (3 - 2 * t),
               h11 = t * t * (t - 1);
  return h00 * u_[k] + h10 * h * d0 + h01 * u_[k + 1] + h11 * h * d1;
}

double SteadyCylindricalCouette::torque() const { return -2.0 * M_PI * Ri_ * Ri_ * shear_stress(Ri_); }

double SteadyCylindricalCouette::band_edge() const {
  if (curve_.kink_rate() <= 0 || C_ == 0) return Ro_;
  const double s_kink = std::abs(curve_.stress(curve_.kink_rate()));
  return std::clamp(std::sqrt(std::abs(C_) / s_kink), Ri_, Ro_);
}

}  // namespace grainflow::fem
