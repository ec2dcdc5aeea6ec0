#include "dem/contact/theory.h"

#include <cmath>
#include <limits>

#include "common/parameters.h"

namespace grainflow::dem::theory {

double parallel_damping_ratio(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

double parallel_contact_time(double K, double m_red, double e) {
  const double z = parallel_damping_ratio(e);
  return M_PI / (std::sqrt(K / m_red) * std::sqrt(1 - z * z));
}

SerialCollision serial_collision(double K, double m_red, double tau_f) {
  const double w0 = std::sqrt(K / m_red);
  if (!std::isfinite(tau_f)) return {M_PI / w0, 1.0, M_PI / w0};
  // Dimensionless time s = w0 t, bh = b/w0, wd = w_d/w0 (underdamped: bh < 1).
  const double bh = 0.5 / (tau_f * w0);
  if (bh >= 1.0) return {std::numeric_limits<double>::infinity(), 0.0, std::numeric_limits<double>::infinity()};
  const double wd = std::sqrt(1 - bh * bh);
  auto overlap = [&](double s) {
    const double E = std::exp(-bh * s), S = std::sin(wd * s), C = std::cos(wd * s);
    return (E * S + 2 * bh * (wd - E * (bh * S + wd * C))) / wd;
  };
  auto rate = [&](double s) {
    const double E = std::exp(-bh * s);
    return E * (std::cos(wd * s) + bh / wd * std::sin(wd * s));
  };
  // d > 0 at s = pi/wd (the dashpot share x_d); from there d decreases while d' < 0. The
  // contact ends at the first root after pi/wd: scan for the sign change, then bisect.
  const double s0 = M_PI / wd, s1 = 2 * M_PI / wd;
  double lo = s0, hi = -1;
  const int n_scan = 4000;
  for (int k = 1; k <= n_scan; ++k) {
    const double s = s0 + (s1 - s0) * k / n_scan;
    if (overlap(s) <= 0) {
      hi = s;
      break;
    }
    lo = s;
  }
  if (hi < 0) return {std::numeric_limits<double>::infinity(), 0.0, s0 / w0};
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (overlap(mid) > 0 ? lo : hi) = mid;
  }
  const double s = 0.5 * (lo + hi);
  return {s / w0, -rate(s), s0 / w0};
}

double serial_tau_from_restitution(double K, double m_red, double e) {
  if (e >= 1.0) return std::numeric_limits<double>::infinity();
  if (!(e > 0.05))
    throw InputError("Contact/Restitution = " + std::to_string(e) +
                     ": the serial law cannot reach restitutions below 0.05 (the grains do not separate)");
  // e increases monotonically with tau_f; bisect in log tau_f * w0.
  const double w0 = std::sqrt(K / m_red);
  double lo = std::log(0.51 / w0), hi = std::log(1e6 / w0);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (serial_collision(K, m_red, std::exp(mid)).restitution < e ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

}  // namespace grainflow::dem::theory
