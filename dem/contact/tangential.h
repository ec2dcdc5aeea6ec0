// Tangential parts. CoulombSpring: linear spring on the accumulated tangential displacement
// xi (kept in the tangent plane as the pair rotates: projected and rescaled to its old
// length), force -K_t xi, capped at mu F_n with xi rescaled on sliding (the cut energy is
// dissipated). The Coulomb limit uses max(F_n, 0): no friction in tension.
#pragma once

#include <algorithm>

#include "dem/contact/normal.h"
#include "dem/vec.h"

namespace grainflow::dem::contact {

struct NoTangential {
  static constexpr bool kActive = false;
};

struct CoulombSpring {
  static constexpr bool kActive = true;
  double kt = 0.0;
  double mu = 0.0;

  template <bool kEnergy>
  Vec3 force(ContactHistory& h, bool fresh, const Vec3& n, const Vec3& vt, double fn, double dt,
             EnergyTally& e) const {
    Vec3 xi = fresh ? Vec3::Zero() : Vec3(h.xi[0], h.xi[1], h.xi[2]);
    if (!fresh) {
      const double m2 = xi.squaredNorm();
      if (m2 > 0) {
        xi -= xi.dot(n) * n;
        const double p2 = xi.squaredNorm();
        if (p2 > 0) xi *= std::sqrt(m2 / p2);
      }
    }
    xi += vt * dt;
    Vec3 ft = -kt * xi;
    const double limit = mu * std::max(fn, 0.0);
    const double f2 = ft.squaredNorm();
    if (f2 > limit * limit) {
      const double s = f2 > 0 ? limit / std::sqrt(f2) : 0.0;
      if constexpr (kEnergy) e.dissipated += 0.5 * kt * xi.squaredNorm() * (1 - s * s);
      ft *= s;
      xi *= s;
    }
    if constexpr (kEnergy) e.stored += 0.5 * kt * xi.squaredNorm();
    h.xi[0] = xi.x();
    h.xi[1] = xi.y();
    h.xi[2] = xi.z();
    return ft;
  }
};

}  // namespace grainflow::dem::contact
