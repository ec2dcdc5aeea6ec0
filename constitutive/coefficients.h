// Coefficients of the Zhang-Rauenzahn law at one state (docs/model.md, Zhang-Rauenzahn law).
#pragma once

#include <cmath>

namespace grainflow::constitutive {

struct Coefficients {
  double c1 = 0;     // stress / time
  double c2 = 0;     // stress
  double c3 = 0;     // stress * time
  double c4 = 0;     // stress * time (c4/2 acts as a solvent viscosity)
  double tau_p = INFINITY;  // probability (contact-age) relaxation time
  double tau_f = INFINITY;  // force relaxation time
  /// 1/tau = 1/tau_p + 1/tau_f (0 when both are infinite: no relaxation).
  double inv_tau() const { return 1.0 / tau_p + 1.0 / tau_f; }
  double tau() const { return 1.0 / inv_tau(); }
};

}  // namespace grainflow::constitutive
