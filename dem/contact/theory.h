// Closed-form binary collisions of the two contact laws (head-on, reduced mass m_red,
// normal stiffness K), used to set the dashpots from the restitution coefficient, to choose
// the time step and to check the engine.
//
// parallel (Kelvin-Voigt): m_red d'' = -K d - c d', c = 2 zeta sqrt(K m_red),
//   zeta = -ln e / sqrt(pi^2 + ln^2 e). The overlap d = (u0/w_d) exp(-zeta w0 t) sin(w_d t)
//   returns to zero at t_c = pi / (w0 sqrt(1 - zeta^2)), w0 = sqrt(K/m_red), and the
//   rebound speed is e u0 with e = exp(-zeta w0 t_c). K = 40000, m_red = 1/2, e = 0.8 gives
//   t_c = 0.01114 (seed 003: 0.011).
//
// serial (Maxwell): the overlap is shared by the spring and the dashpot, d = x_s + x_d,
//   and both carry the same force F = K x_s = R x_d'. Hence
//       dF/dt = K d' - F / tau_f,   tau_f = R / K,   m_red d'' = -F.
//   Eliminating d: F'' + F'/tau_f + w0^2 F = 0 with F(0) = 0, F'(0) = K u0, so
//       F = (K u0 / w_d) exp(-b t) sin(w_d t),  b = 1/(2 tau_f),  w_d = sqrt(w0^2 - b^2),
//       d'(t) = u0 exp(-b t) (cos w_d t + (b/w_d) sin w_d t),
//       d(t)  = F/K + (1/R) int_0^t F
//             = (u0/w_d) [exp(-b t) sin w_d t + 2 (b/w0)(w_d - exp(-b t)(b sin w_d t + w_d cos w_d t))/w0].
//   The force returns to zero at t = pi/w_d, but the dashpot has then taken up a permanent
//   share x_d > 0 of the overlap, so the grains still overlap. Beyond that instant the
//   spring is stretched: the force is attractive (the resin film resists separation) and
//   decelerates the rebound until the surfaces part, d = 0, which ends the contact. That
//   reading reproduces both figures of seed 000: e = 0.8 needs tau_f = 0.02965, the contact
//   lasts T = 0.01207 ("about 0.0121") and tau_f / T = 2.457 ("about 2.45"). The other
//   readings do not: ending at F = 0 gives T = 0.01114 and tau_f/T = 2.24; clamping F >= 0
//   and ending at d = 0 gives T = 0.01226 and tau_f/T = 2.03.
#pragma once

namespace grainflow::dem::theory {

double parallel_damping_ratio(double e);
double parallel_contact_time(double K, double m_red, double e);

/// Head-on serial collision for given tau_f (tau_f = inf: elastic). Times in units of t.
struct SerialCollision {
  double contact_time;   // first return of the overlap to zero
  double restitution;    // -d'(T)/u0
  double force_zero_time;  // pi / w_d
};
SerialCollision serial_collision(double K, double m_red, double tau_f);
/// tau_f = R/K giving restitution e (e = 1: inf). Throws InputError for e outside (0.05, 1].
double serial_tau_from_restitution(double K, double m_red, double e);

}  // namespace grainflow::dem::theory
