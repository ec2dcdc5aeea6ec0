// A prescribed history of the velocity gradient L(t), piecewise smooth with jumps at known
// times (protocol switches). Integrators never step across a jump: the driver cuts the step
// sequence there and calls Model::jump.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "constitutive/tensor.h"

namespace grainflow::constitutive {

class LoadingPath {
 public:
  virtual ~LoadingPath() = default;
  /// L just after t (right limit at a jump).
  virtual Mat3 L(double t) const = 0;
  /// L just before t (left limit at a jump).
  virtual Mat3 L_before(double t) const { return L(t); }
  /// dL/dt inside a smooth piece.
  virtual Mat3 Ldot(double t) const = 0;
  /// Times in (0, end] where L jumps (sorted).
  virtual std::vector<double> jumps() const { return {}; }
  /// Times where the smooth description changes (includes the jumps; sorted).
  virtual std::vector<double> breakpoints() const { return jumps(); }
  /// True if L is constant on (t0, t1) (the exact integrator needs no quadrature there).
  virtual bool constant_on(double t0, double t1) const = 0;
  virtual double end_time() const = 0;
};

/// Simple-shear protocols of MODEL.md: gamma_dot(t) in u_x = gamma_dot(t) * y.
struct ShearProtocol {
  std::string kind = "startup";  // startup | steady | reversal | cessation | oscillatory
  double shear_rate = 1.0;       // [1/time]
  double switch_time = 1.0;      // reversal / cessation time
  double end_time = 2.0;
  double amplitude = 1.0;        // oscillatory: gamma_dot = amplitude sin(2 pi frequency t)
  double frequency = 1.0;
};

/// Shear rate of a protocol just after t (the only place that defines the protocols).
double protocol_shear_rate(const ShearProtocol& p, double t);

std::unique_ptr<LoadingPath> make_shear_path(const ShearProtocol& p);

/// A CSV of t and the nine components of L (Lxx,Lxy,Lxz,Lyx,...,Lzz), linear between rows;
/// two rows with the same t make a jump there.
std::unique_ptr<LoadingPath> read_history_file(const std::string& path);

/// A path from tabulated (t, L) points, linear in between (repeated t: a jump).
std::unique_ptr<LoadingPath> make_tabulated_path(std::vector<double> t, std::vector<Mat3> L);

}  // namespace grainflow::constitutive
