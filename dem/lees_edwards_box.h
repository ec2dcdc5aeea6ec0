// Periodic box under homogeneous simple shear u_x = gamma_dot (y - L_y/2) by Lees-Edwards
// boundaries: the image of the box at y + L_y is displaced by `offset` in x and moves with
// velocity gamma_dot L_y in x. offset = L_y * (accumulated strain), kept in [0, L_x).
#pragma once

#include <cmath>

#include "dem/vec.h"

namespace grainflow::dem {

struct LeesEdwardsBox {
  Vec3 L = Vec3::Ones();
  double offset = 0.0;
  double gamma_dot = 0.0;

  double volume() const { return L.x() * L.y() * L.z(); }
  /// Streaming (imposed) x-velocity at height y.
  double streaming(double y) const { return gamma_dot * (y - 0.5 * L.y()); }

  /// Minimum image of d = x_i - x_j: shifts by the nearest periodic image of j (with the
  /// Lees-Edwards x-offset across y) and returns the x-velocity that image of j has on top
  /// of v_j (add it to v_j, i.e. subtract from v_i - v_j).
  double minimum_image(Vec3& d) const {
    double dvx = 0.0;
    const double ly = L.y();
    if (d.y() > 0.5 * ly) {
      d.y() -= ly;
      d.x() -= offset;
      dvx = gamma_dot * ly;
    } else if (d.y() < -0.5 * ly) {
      d.y() += ly;
      d.x() += offset;
      dvx = -gamma_dot * ly;
    }
    // |d_x| < 2 L_x here (offset in [0, L_x)): two conditional shifts, no rounding call.
    const double lx = L.x(), lz = L.z(), hx = 0.5 * lx;
    if (d.x() > hx) {
      d.x() -= lx;
      if (d.x() > hx) d.x() -= lx;
    } else if (d.x() < -hx) {
      d.x() += lx;
      if (d.x() < -hx) d.x() += lx;
    }
    if (d.z() > 0.5 * lz) d.z() -= lz;
    else if (d.z() < -0.5 * lz) d.z() += lz;
    return dvx;
  }

  /// Maps a particle back into [0, L) (crossing y changes x by the offset and v_x by the
  /// image velocity, so the velocity relative to the streaming profile is continuous).
  void wrap(Vec3& x, Vec3& v) const {
    const double ly = L.y();
    if (x.y() >= ly) {
      x.y() -= ly;
      x.x() -= offset;
      v.x() -= gamma_dot * ly;
    } else if (x.y() < 0) {
      x.y() += ly;
      x.x() += offset;
      v.x() += gamma_dot * ly;
    }
    const double lx = L.x(), lz = L.z();
    if (x.x() >= lx || x.x() < 0) x.x() -= lx * std::floor(x.x() / lx);
    if (x.z() >= lz) x.z() -= lz;
    else if (x.z() < 0) x.z() += lz;
    // Rounding can leave x == L exactly.
    if (x.x() >= lx) x.x() = 0;
    if (x.y() >= ly) x.y() = 0;
    if (x.z() >= lz) x.z() = 0;
  }

  /// Advances the image offset by one time step at the current shear rate.
  void advance(double dt) {
    offset += gamma_dot * L.y() * dt;
    offset -= L.x() * std::floor(offset / L.x());
  }
};

}  // namespace grainflow::dem
