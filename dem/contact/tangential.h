// Tangential parts. CoulombSpring: linear spring on the accumulated tangential displacement
// xi (kept in the tangent plane as the pair rotates: projected and rescaled to its old
// length), force -K_t xi, capped at mu F_n with xi rescaled on sliding (the cut energy is
// dissipated). The Coulomb limit uses max(F_n, 0): no friction in tension.
#pragma once

#include <algorithm>

#include "dem/contact/normal.h"
#include "dem/contact/v3.h"
#include "dem/vec.h"

namespace grainflow::dem::contact {

struct NoTangential {
  static constexpr bool kActive = false;
  double end_energy(const ContactHistory&) const { return 0.0; }
};

struct CoulombSpring {
  static constexpr bool kActive = true;
  double kt = 0.0;
  double mu = 0.0;

  /// Keeps xi in the tangent plane of the current normal n as the pair turns: projected,
  /// then rescaled to its old length (a zero or fresh xi stays as it is). Plain doubles,
  /// no branches, so that the force loop runs it on packets of contacts (force_loop.h).
  static void turn(double& x, double& y, double& z, double nx, double ny, double nz) {
    const double m2 = x * x + y * y + z * z;
    const double c = x * nx + y * ny + z * nz;
    const double px = x - c * nx, py = y - c * ny, pz = z - c * nz;
    const double p2 = px * px + py * py + pz * pz;
    const double s = p2 > 0 ? std::sqrt(m2 / p2) : 1.0;
    x = m2 > 0 ? px * s : x;
    y = m2 > 0 ? py * s : y;
    z = m2 > 0 ? pz * s : z;
  }
  /// Force from the turned displacement xi (turn()) and the tangential velocity vt.
  template <bool kEnergy>
  V3 force(ContactHistory& h, V3 xi, const V3& vt, double fn, double dt, EnergyTally& e) const {
    V3 xi_old;
    if constexpr (kEnergy) xi_old = xi;
    const V3 step = vt * dt;
    xi += step;
    V3 ft = -kt * xi;
    const double limit = mu * std::max(fn, 0.0);
    const double f2 = ft.squaredNorm();
    if (f2 > limit * limit) {
      const double s = f2 > 0 ? limit / std::sqrt(f2) : 0.0;
      ft *= s;
      xi *= s;
      // Dissipated = work done on the spring (trapezoid of the force over the tangential
      // displacement) - change of its energy: 0 while sticking, mu F_n |slip| when sliding.
      if constexpr (kEnergy)
        e.dissipated += 0.5 * kt * (xi_old + xi).dot(step) - 0.5 * kt * (xi.squaredNorm() - xi_old.squaredNorm());
    }
    if constexpr (kEnergy) e.stored += 0.5 * kt * xi.squaredNorm();
    h.xi[0] = xi.x();
    h.xi[1] = xi.y();
    h.xi[2] = xi.z();
    return ft;
  }
  /// Energy left in the spring when the contact ends (lost with it).
  double end_energy(const ContactHistory& h) const {
    return 0.5 * kt * (h.xi[0] * h.xi[0] + h.xi[1] * h.xi[1] + h.xi[2] * h.xi[2]);
  }
};

}  // namespace grainflow::dem::contact
