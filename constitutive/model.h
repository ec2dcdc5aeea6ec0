// A constitutive model: what the state is, how fast it changes under a velocity gradient,
// what stress it carries and what a jump of the velocity gradient does to it. It knows
// nothing of time stepping (integrators/) or of loading paths (point_driver/), as in MFront.
//
// State layout shared by every model: y[0..5] structural stress (Voigt: xx yy zz xy xz yz),
// y[6] volume fraction phi, y[7..] model-specific internal variables.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "common/registry.h"
#include "constitutive/tensor.h"

namespace grainflow::constitutive {

using State = Eigen::VectorXd;

/// A run left the domain where numbers mean anything (NaN, Inf, Newton failure): the message
/// says where and why.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Model {
 public:
  static const char* kind() { return "constitutive model"; }
  static constexpr int kPhi = 6;
  virtual ~Model() = default;

  virtual std::string name() const = 0;
  virtual int state_size() const { return 7; }
  virtual std::vector<std::string> state_names() const;

  /// Zero stress at volume fraction phi.
  virtual State rest_state(double phi) const;
  /// Steady state under constant L at fixed phi (throws NumericalError where none exists).
  virtual State steady_state(const Mat3& L, double phi) const = 0;

  /// Cauchy stress (tension positive) carried by state y under velocity gradient L.
  virtual Mat3 stress(const State& y, const Mat3& L) const = 0;

  /// dy/dt under velocity gradient L changing at the rate Ldot.
  virtual void rate(const State& y, const Mat3& L, const Mat3& Ldot, State& ydot) const = 0;
  /// d(dy/dt)/dy; the default uses central differences.
  virtual void rate_jacobian(const State& y, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& J) const;

  /// The state just after a jump of the velocity gradient from L_before to L_after.
  virtual void jump(State& y, const Mat3& L_before, const Mat3& L_after) const = 0;

  /// Steady Cauchy stress in simple shear u_x = gamma_dot y at volume fraction phi (the flow
  /// curve; zero at gamma_dot = 0). The default is stress(steady_state) under that shear.
  virtual Mat3 steady_shear_stress(double gamma_dot, double phi) const;
  /// Shear rate where the flow curve has a kink (a coefficient law's gamma_min floor), 0 if
  /// none: quadratures of the flow curve split there.
  virtual double flow_curve_kink_rate() const { return 0.0; }

  /// If dy/dt = A y + b with A, b independent of y for this L (and Ldot), fill them and return
  /// true: the `exact` integrator then needs no iteration.
  virtual bool affine_rate(double phi, const Mat3& L, const Mat3& Ldot, Eigen::MatrixXd& A,
                           Eigen::VectorXd& b) const {
    (void)phi, (void)L, (void)Ldot, (void)A, (void)b;
    return false;
  }
};

using ModelRegistry = Registry<Model>;

/// Creates the model named by `Model` in subsection Material (with its coefficient law).
std::unique_ptr<Model> create_model(const ParameterValues& material);

/// Throws NumericalError naming `where` if any entry of y is NaN or infinite.
void check_finite(const State& y, const std::string& where);

}  // namespace grainflow::constitutive
