// Dense slow flow (docs/model.md, seed 001): the contact-age relaxation time scales with the
// inverse shear rate, tau_p gamma_eq -> kappa, a constant of the material. The one home of
// tau_p = kappa / gamma_eq and of its inverse kappa = tau_p gamma_dot: used by the `dense`
// coefficient law, the `table` law's single-point scaling and the calibration's rate fit.
#pragma once

namespace grainflow::constitutive {

/// tau_p = kappa / gamma_eq.
inline double dense_tau_p(double kappa, double gamma_eq) { return kappa / gamma_eq; }
/// d tau_p / d gamma_eq of dense_tau_p.
inline double dense_tau_p_derivative(double kappa, double gamma_eq) { return -kappa / (gamma_eq * gamma_eq); }
/// kappa = tau_p gamma_dot: the constant a measured tau_p at shear rate gamma_dot gives.
inline double dense_kappa(double tau_p, double gamma_dot) { return tau_p * gamma_dot; }

}  // namespace grainflow::constitutive
