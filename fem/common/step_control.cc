#include "fem/common/step_control.h"

#include <algorithm>
#include <cmath>

namespace grainflow::fem {

namespace {
constexpr double kSafety = 0.9, kMinFactor = 0.2;
// PI exponents of Gustafsson (1991) divided by k = 2: the local error ~ h^3 over the allowed
// error ~ h (error per unit step, see the header).
constexpr double kOrder = 2, kIntegral = 0.7 / kOrder, kProportional = 0.4 / kOrder;
// An unchecked step (no predictor yet, or no error) grows like the fixed-step path after a jump.
constexpr double kUncheckedGrowth = 2.0;
}  // namespace

void StepHistory::push(double t, const std::vector<double>& q) {
  t_[2] = t_[1];
  t_[1] = t_[0];
  t_[0] = t;
  std::swap(q_[2], q_[1]);
  std::swap(q_[1], q_[0]);
  q_[0] = q;
  n_ = std::min(n_ + 1, 3);
}

double bdf2_milne_factor(double h, double h1, double h2) {
  // Errors (numerical - exact) for y = (t - t_n)^3 / 6, i.e. per unit y''' (local, y exact
  // at the earlier ends). BDF2: a0 y1 + a1 y0 + a2 y_-1 = y'(t1) leaves the residual tau of
  // the exact solution, so y1 - y(t1) = -tau / a0.
  const double w = h / h1;
  const double a0 = (1 + 2 * w) / ((1 + w) * h), a2 = w * w / ((1 + w) * h);
  const double tau = a0 * h * h * h / 6 - a2 * h1 * h1 * h1 / 6 - h * h / 2;
  const double e_bdf = -tau / a0;
  // Quadratic extrapolation: minus the node polynomial over 3!.
  const double e_pred = -h * (h + h1) * (h + h1 + h2) / 6;
  return e_bdf / (e_bdf - e_pred);
}

void StepHistory::local_error(double t1, const std::vector<double>& q1, std::vector<double>& err) const {
  const double h = t1 - t_[0], h1 = t_[0] - t_[1], h2 = t_[1] - t_[2];
  const double factor = bdf2_milne_factor(h, h1, h2);
  // Lagrange weights of the quadratic through t_[0], t_[1], t_[2] at t1.
  const double x0 = t_[0], x1 = t_[1], x2 = t_[2];
  const double l0 = (t1 - x1) * (t1 - x2) / ((x0 - x1) * (x0 - x2));
  const double l1 = (t1 - x0) * (t1 - x2) / ((x1 - x0) * (x1 - x2));
  const double l2 = (t1 - x0) * (t1 - x1) / ((x2 - x0) * (x2 - x1));
  err.resize(q1.size());
  for (std::size_t i = 0; i < q1.size(); ++i)
    err[i] = factor * (q1[i] - (l0 * q_[0][i] + l1 * q_[1][i] + l2 * q_[2][i]));
}

void StepHistory::shift(const std::vector<double>& d) {
  for (int j = 0; j < n_; ++j)
    for (std::size_t i = 0; i < q_[j].size() && i < d.size(); ++i) q_[j][i] += d[i];
}

double StepController::accepted(double h, double err) {
  double factor = kUncheckedGrowth;
  if (err > 0) {
    factor = kSafety * std::pow(err, -kIntegral) * (err_prev_ > 0 ? std::pow(err_prev_, kProportional) : 1.0);
    if (err_prev_ <= 0) factor = kSafety * std::pow(err, -1.0 / kOrder);
    err_prev_ = std::max(err, 1e-4);  // a tiny error would freeze the proportional part
  }
  factor = std::clamp(factor, kMinFactor, max_growth_);
  if (after_rejection_) factor = std::min(factor, 1.0);
  after_rejection_ = false;
  return h * factor;
}

double StepController::rejected(double h, double err) {
  after_rejection_ = true;
  return h * std::clamp(kSafety * std::pow(err, -1.0 / kOrder), kMinFactor, 0.9);
}

}  // namespace grainflow::fem
