// Error control of the coupled velocity-stress step (Discretization/Tolerance, issue #16).
// No deal.II here.
//
// Estimate (Milne's device for variable-step BDF2, as in DASSL/IDA): the values that the
// error is measured on (the wall stresses and sigma_xy at every quadrature point) are
// predicted by the quadratic through the last three accepted step ends; the local error of
// the step is the difference corrector - predictor times E_bdf / (E_bdf - E_pred), the ratio
// of the error constants of the two formulas for the steps taken (both ~ h^3 y'''). It costs
// no extra solve.
//
// Control: the error per step (not per unit step), in units of Tolerance * stress scale, is
// kept below 1 by the PI controller of Gustafsson (h_new = h 0.9 err^-0.7/3 err_prev^0.4/3),
// growth limited to [0.2, max] with max the BDF2 ratio limit, a step with err > 1 rejected.
#pragma once

#include <cstddef>
#include <vector>

namespace grainflow::fem {

/// The last three accepted values (times and vectors) of the quantities under control.
class StepHistory {
 public:
  void clear() { n_ = 0; }
  void push(double t, const std::vector<double>& q);
  /// Three step ends since the last clear: the predictor exists.
  bool ready() const { return n_ >= 3; }
  /// Local error of the corrector `q1` at t1 (per component, signed), Milne's device for the
  /// BDF2 step from the newest stored end (previous step the one before it).
  void local_error(double t1, const std::vector<double>& q1, std::vector<double>& err) const;
  /// Adds d to every stored value: after a change of the mesh the same quantities of the new
  /// mesh differ from the stored ones by the change of the space error (d, measured at the
  /// newest end), which is not an error of the time step.
  void shift(const std::vector<double>& d);

 private:
  double t_[3] = {0, 0, 0};         // t_[0] newest
  std::vector<double> q_[3];
  int n_ = 0;
};

/// E_bdf / (E_bdf - E_pred) for the BDF2 step h after h1 and the quadratic predictor through
/// the ends of h2, h1 and the current time (2/11 for equal steps).
double bdf2_milne_factor(double h, double h1, double h2);

/// The PI step-size controller; err is the error of the step in units of the allowed error.
class StepController {
 public:
  explicit StepController(double max_growth) : max_growth_(max_growth) {}
  /// The next step after an accepted step h with error err (after a rejection, no growth).
  double accepted(double h, double err);
  /// The retry after a rejected step h with err > 1.
  double rejected(double h, double err);
  /// Forget the previous error (after a jump of the wall speed).
  void restart() { err_prev_ = 0; after_rejection_ = false; }

 private:
  double max_growth_;
  double err_prev_ = 0;
  bool after_rejection_ = false;
};

}  // namespace grainflow::fem
