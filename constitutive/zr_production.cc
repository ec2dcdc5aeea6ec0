#include "constitutive/zr_production.h"

namespace grainflow::constitutive {

Mat3 zr_production(const Kinematics& k, const Coefficients& c) {
  return c.c1 * Mat3::Identity() + (c.c2 - c.c4 * c.inv_tau()) * k.D + c.c3 * k.D * k.D;
}

Mat3 c4_rate_term(const CoefficientLaw& law, double phi, const Kinematics& k, const Mat3& Ldot) {
  double c4dot = 0;
  if (k.gamma_eq > 0 && Ldot.squaredNorm() > 0) {
    const Mat3 Ddot = 0.5 * (Ldot + Ldot.transpose());
    c4dot += law.d_dgamma(phi, k.gamma_eq).c4 * 2.0 * (k.D.array() * Ddot.array()).sum() / k.gamma_eq;
  }
  if (law.depends_on_phi()) c4dot += law.d_dphi(phi, k.gamma_eq).c4 * (-phi * k.D.trace());
  return -c4dot * k.D;
}

}  // namespace grainflow::constitutive
