// Tensors of the continuum model. Symmetric tensors are stored as six components in the
// order xx, yy, zz, xy, xz, yz (the order of every CSV this project writes).
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace grainflow::constitutive {

using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

inline Vec6 to_voigt(const Mat3& a) {
  Vec6 v;
  v << a(0, 0), a(1, 1), a(2, 2), 0.5 * (a(0, 1) + a(1, 0)), 0.5 * (a(0, 2) + a(2, 0)),
      0.5 * (a(1, 2) + a(2, 1));
  return v;
}

inline Mat3 from_voigt(const Vec6& v) {
  Mat3 a;
  a << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  return a;
}

/// Rate of deformation, spin and the equivalent shear rate of a velocity gradient
/// L_ij = dv_i/dx_j; gamma_eq = sqrt(2 D:D) equals |gamma_dot| in simple shear.
struct Kinematics {
  Mat3 D;
  Mat3 W;
  double gamma_eq;
  explicit Kinematics(const Mat3& L)
      : D(0.5 * (L + L.transpose())), W(0.5 * (L - L.transpose())), gamma_eq(std::sqrt(2.0 * D.squaredNorm())) {}
};

/// Velocity gradient of simple shear u_x = gamma_dot * y.
inline Mat3 simple_shear(double gamma_dot) {
  Mat3 L = Mat3::Zero();
  L(0, 1) = gamma_dot;
  return L;
}

}  // namespace grainflow::constitutive
