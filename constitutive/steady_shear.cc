#include "constitutive/steady_shear.h"

#include <cmath>

#include "common/parameters.h"

namespace grainflow::constitutive {

SteadyShearStress steady_shear_stress(const Coefficients& k, double g) {
  const double r = k.inv_tau();
  if (!(r > 0) || !std::isfinite(r))
    throw InputError("steady simple shear needs a finite relaxation time (1/tau_p + 1/tau_f > 0)");
  const double tau = 1.0 / r;
  const double g2 = g * g;
  SteadyShearStress s;
  // xy and xx-yy combine into s (tau g^2 + 1/tau) = g (c2 + tau c4 g^2) / 2.
  s.sxy = 0.5 * g * (k.c2 + tau * k.c4 * g2) / (tau * g2 + r);
  const double iso = k.c1 + 0.25 * k.c3 * g2;
  s.sxx = tau * (iso - 0.5 * k.c4 * g2 + g * s.sxy);
  s.syy = tau * (iso + 0.5 * k.c4 * g2 - g * s.sxy);
  s.szz = tau * k.c1;
  return s;
}

Coefficients invert_steady_shear(const SteadyShearStress& s, double g, double tau_p, double tau_f) {
  if (g == 0 || !std::isfinite(g)) throw InputError("steady-shear inversion needs a finite, non-zero shear rate");
  Coefficients k;
  k.tau_p = tau_p;
  k.tau_f = tau_f;
  const double r = k.inv_tau();
  if (!(r > 0) || !std::isfinite(r)) throw InputError("steady-shear inversion needs a finite relaxation time");
  const double a = s.sxx, b = s.syy, c = s.szz, t = s.sxy, g2 = g * g;
  k.c1 = c * r;
  k.c2 = (a - b) + 2.0 * t * r / g;
  k.c3 = 2.0 * ((a + b) * r - 2.0 * k.c1) / g2;
  k.c4 = (2.0 * g * t + (b - a) * r) / g2;
  return k;
}

}  // namespace grainflow::constitutive
