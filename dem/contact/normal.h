// Normal parts of the contact laws. Each returns the normal force on i along n = r_ij/|r_ij|
// (repulsive positive) from the overlap delta > 0 and its rate, and optionally tallies the
// energy stored in the contact and dissipated during the step.
#pragma once

#include <cmath>

#include "dem/contact_store.h"

namespace grainflow::dem::contact {

struct EnergyTally {
  double stored = 0.0;      // elastic energy held by the contacts now
  double dissipated = 0.0;  // energy dissipated during this step
};

/// Linear spring K delta.
struct LinearSpring {
  double k = 0.0;
  double force(double delta) const { return k * delta; }
  double energy(double delta) const { return 0.5 * k * delta * delta; }
};

/// Linear dashpot c delta', c = 2 zeta sqrt(K m_red) with zeta from the restitution, so every
/// pair has the same binary-collision restitution whatever its reduced mass.
struct ViscousDashpot {
  double two_zeta_sqrt_k = 0.0;
  double coefficient(double m_red) const { return two_zeta_sqrt_k * std::sqrt(m_red); }
};

/// Kelvin-Voigt (parallel) normal element: spring + dashpot side by side.
struct KelvinVoigt {
  LinearSpring spring;
  ViscousDashpot dashpot;
  bool damped = true;
  double m_red_cached = -1.0, c_cached = 0.0;  // the coefficient of the reference pair
  void cache(double m_red) {
    m_red_cached = m_red;
    c_cached = dashpot.coefficient(m_red);
  }

  template <bool kEnergy>
  double force(ContactHistory&, bool /*fresh*/, double delta, double rate, double m_red, double dt,
               EnergyTally& e) const {
    const double c = damped ? (m_red == m_red_cached ? c_cached : dashpot.coefficient(m_red)) : 0.0;
    if constexpr (kEnergy) {
      e.stored += spring.energy(delta);
      e.dissipated += c * rate * rate * dt;
    }
    return spring.force(delta) + c * rate;
  }
  double end_energy(const ContactHistory&) const { return 0.0; }  // the spring is relaxed at delta = 0
};

/// Maxwell (serial) normal element: spring K and dashpot R = K tau_f in series. The force F
/// is carried by the spring elongation x_s = F/K and obeys dF/dt = K delta' - F/tau_f
/// (contact/theory.h). Over one step delta is taken linear in time, which integrates this
/// exactly: F_new = F e^{-dt/tau} + K tau (1 - e^{-dt/tau}) (delta - delta_prev)/dt. A new
/// contact starts from F = 0 and delta_prev = 0 (the surfaces touched during the step). The
/// force may become attractive before the surfaces part (delta = 0 ends the contact).
struct MaxwellElement {
  double k = 0.0;
  double tau = 0.0;    // R/K; inf = pure spring
  double decay = 1.0;  // exp(-dt/tau)
  double gain = 0.0;   // K tau (1 - decay)/dt  (-> K as tau -> inf)

  void set(double k_, double tau_, double dt) {
    k = k_;
    tau = tau_;
    if (std::isfinite(tau)) {
      decay = std::exp(-dt / tau);
      gain = k * tau * (-std::expm1(-dt / tau)) / dt;
    } else {
      decay = 1.0;
      gain = k;
    }
  }

  template <bool kEnergy>
  double force(ContactHistory& h, bool fresh, double delta, double /*rate*/, double /*m_red*/, double dt,
               EnergyTally& e) const {
    const double f_old = fresh ? 0.0 : h.normal_force;
    const double d_old = fresh ? 0.0 : h.overlap_prev;
    const double f = f_old * decay + gain * (delta - d_old);
    h.normal_force = f;
    h.overlap_prev = delta;
    if constexpr (kEnergy) {
      e.stored += 0.5 * f * f / k;
      // Dashpot power F^2/R, trapezoidal over the step.
      if (std::isfinite(tau)) e.dissipated += 0.5 * (f_old * f_old + f * f) / (k * tau) * dt;
    }
    return f;
  }
  /// A serial contact ends with its spring stretched (attractive force); that energy is lost
  /// when the film breaks.
  double end_energy(const ContactHistory& h) const { return 0.5 * h.normal_force * h.normal_force / k; }
};

}  // namespace grainflow::dem::contact
