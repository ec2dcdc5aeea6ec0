// The production of the Zhang-Rauenzahn law in its split form sigma = sigma_p + c4 D
// (docs/model.md section 2): the one home of
//   c1 I + (c2 - c4/tau) D + c3 D.D          (the production of sigma_p)
// and of the -(dc4/dt) D term that keeps sigma continuous when c4 changes along the path.
// The ZR law adds the two; the structure-enriched law scales the first by the network.
#pragma once

#include "constitutive/coefficient_law.h"
#include "constitutive/tensor.h"

namespace grainflow::constitutive {

/// c1 I + (c2 - c4/tau) D + c3 D.D.
Mat3 zr_production(const Kinematics& k, const Coefficients& c);

/// -(dc4/dt) D, dc4/dt = dc4/dgamma_eq * dgamma_eq/dt + dc4/dphi * dphi/dt with
/// dgamma_eq/dt = 2 D:Ddot / gamma_eq (Ddot the symmetric part of Ldot) and dphi/dt = -phi tr D.
Mat3 c4_rate_term(const CoefficientLaw& law, double phi, const Kinematics& k, const Mat3& Ldot);

}  // namespace grainflow::constitutive
