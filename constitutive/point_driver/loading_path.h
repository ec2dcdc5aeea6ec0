// A prescribed history of the velocity gradient L(t), piecewise smooth with jumps at known
// times (protocol switches). Integrators never step across a jump: the driver cuts the step
// sequence there and calls Model::jump.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/shear_history.h"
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

/// The simple-shear histories of common/shear_history.h (the one definition of the kinds,
/// gamma_dot(t) and the shear direction theta(t)).
using ShearProtocol = ShearHistory;

/// How the point driver's `Loading` section spells a shear history (every kind; `file` is a
/// table of the full velocity gradient, read by read_history_file).
const ShearHistoryKeys& loading_keys();

/// The velocity gradient of a shear history: L = gamma_dot (cos theta e_x (x) e_y +
/// sin theta e_z (x) e_y), just after t (`before`: just before t).
Mat3 shear_velocity_gradient(const ShearProtocol& p, double t, bool before = false);

/// The loading path of a shear history (not `file`); L jumps at the switch where the rate or
/// the direction changes.
std::unique_ptr<LoadingPath> make_shear_path(const ShearProtocol& p);

/// A CSV of t and the nine components of L (Lxx,Lxy,Lxz,Lyx,...,Lzz), linear between rows;
/// two rows with the same t make a jump there.
std::unique_ptr<LoadingPath> read_history_file(const std::string& path);

/// A path from tabulated (t, L) points, linear in between (repeated t: a jump).
std::unique_ptr<LoadingPath> make_tabulated_path(std::vector<double> t, std::vector<Mat3> L);

}  // namespace grainflow::constitutive
