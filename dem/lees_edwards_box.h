// Periodic box under homogeneous simple shear by Lees-Edwards boundaries. The imposed
// velocity is u = gamma_dot (y - L_y/2) (cos theta e_x + sin theta e_z): theta turns the
// shear direction in the flow-vorticity plane (0 for every protocol but rotation). The
// image of the box at y + L_y is displaced by (offset, 0, offset_z) and moves with
// gamma_dot L_y (cos theta, 0, sin theta); the offset is accumulated along the direction of
// each step and kept in [0, L_x) x [0, L_z). With theta = 0, offset_z stays 0 and every
// operation reduces to the x-only one bit for bit.
#pragma once

#include <cmath>

#include "dem/vec.h"

namespace grainflow::dem {

struct LeesEdwardsBox {
  Vec3 L = Vec3::Ones();
  double offset = 0.0;    // x part of the image offset
  double offset_z = 0.0;  // z part of the image offset
  double gamma_dot = 0.0;
  double angle = 0.0;              // theta [rad]
  double cos_a = 1.0, sin_a = 0.0;  // of theta

  void set_angle(double a) {
    angle = a;
    cos_a = a == 0.0 ? 1.0 : std::cos(a);
    sin_a = a == 0.0 ? 0.0 : std::sin(a);
  }
  double volume() const { return L.x() * L.y() * L.z(); }
  /// Streaming (imposed) x- and z-velocity at height y.
  double streaming(double y) const { return gamma_dot * (y - 0.5 * L.y()) * cos_a; }
  double streaming_z(double y) const { return gamma_dot * (y - 0.5 * L.y()) * sin_a; }
  /// v - u(y): the velocity relative to the streaming profile.
  Vec3 peculiar(const Vec3& x, const Vec3& v) const {
    Vec3 c = v;
    c.x() -= streaming(x.y());
    c.z() -= streaming_z(x.y());
    return c;
  }

  /// Minimum image of d = x_i - x_j: shifts by the nearest periodic image of j (with the
  /// Lees-Edwards offset across y) and returns the x-velocity that image of j has on top
  /// of v_j (add it to v_j, i.e. subtract from v_i - v_j); dvz gets the z part.
  template <class V>
  double minimum_image(V& d, double& dvz) const {
    double dvx = 0.0;
    dvz = 0.0;
    const double ly = L.y();
    if (d.y() > 0.5 * ly) {
      d.y() -= ly;
      d.x() -= offset;
      d.z() -= offset_z;
      dvx = gamma_dot * ly * cos_a;
      dvz = gamma_dot * ly * sin_a;
    } else if (d.y() < -0.5 * ly) {
      d.y() += ly;
      d.x() += offset;
      d.z() += offset_z;
      dvx = -gamma_dot * ly * cos_a;
      dvz = -gamma_dot * ly * sin_a;
    }
    // |d_x| < 2 L_x and |d_z| < 2 L_z here (offsets in [0, L)): two conditional shifts each,
    // no rounding call.
    const double lx = L.x(), lz = L.z(), hx = 0.5 * lx, hz = 0.5 * lz;
    if (d.x() > hx) {
      d.x() -= lx;
      if (d.x() > hx) d.x() -= lx;
    } else if (d.x() < -hx) {
      d.x() += lx;
      if (d.x() < -hx) d.x() += lx;
    }
    if (d.z() > hz) {
      d.z() -= lz;
      if (d.z() > hz) d.z() -= lz;
    } else if (d.z() < -hz) {
      d.z() += lz;
      if (d.z() < -hz) d.z() += lz;
    }
    return dvx;
  }
  template <class V>
  double minimum_image(V& d) const {
    double dvz;
    return minimum_image(d, dvz);
  }

  /// Maps a particle back into [0, L) (crossing y shifts x and z by the offset and v by the
  /// image velocity, so the velocity relative to the streaming profile is continuous).
  void wrap(Vec3& x, Vec3& v) const {
    const double ly = L.y();
    if (x.y() >= ly) {
      x.y() -= ly;
      x.x() -= offset;
      x.z() -= offset_z;
      v.x() -= gamma_dot * ly * cos_a;
      v.z() -= gamma_dot * ly * sin_a;
    } else if (x.y() < 0) {
      x.y() += ly;
      x.x() += offset;
      x.z() += offset_z;
      v.x() += gamma_dot * ly * cos_a;
      v.z() += gamma_dot * ly * sin_a;
    }
    const double lx = L.x(), lz = L.z();
    if (x.x() >= lx || x.x() < 0) x.x() -= lx * std::floor(x.x() / lx);
    if (x.z() >= lz || x.z() < 0) x.z() -= lz * std::floor(x.z() / lz);
    // Rounding can leave x == L exactly.
    if (x.x() >= lx) x.x() = 0;
    if (x.y() >= ly) x.y() = 0;
    if (x.z() >= lz) x.z() = 0;
  }

  /// Advances the image offset by one time step at the current shear rate and direction.
  void advance(double dt) {
    offset += gamma_dot * L.y() * dt * cos_a;
    offset -= L.x() * std::floor(offset / L.x());
    offset_z += gamma_dot * L.y() * dt * sin_a;
    offset_z -= L.z() * std::floor(offset_z / L.z());
  }
};

}  // namespace grainflow::dem
