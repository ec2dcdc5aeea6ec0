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

  template <bool kEnergy>
  V3 force(ContactHistory& h, bool fresh, const V3& n, const V3& vt, double fn, double dt, EnergyTally& e) const {
    V3 xi = fresh ? V3() : V3(h.xi[0], h.xi[1], h.xi[2]);
    V3 xi_old;
    if (!fresh) {
      const double m2 = xi.squaredNorm();
      if (m2 > 0) {
        xi -= xi.dot(n) * n;
        const double p2 = xi.squaredNorm();
        if (p2 > 0) xi *= std::sqrt(m2 / p2);
      }
    }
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
