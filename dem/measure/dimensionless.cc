#include "dem/measure/dimensionless.h"

#include <cmath>

#include "common/json_output.h"

namespace grainflow::dem {

nlohmann::json dimensionless_groups(const SteadyState& s) {
  const double g = s.shear_rate, K = s.normal_stiffness, rho = s.density, d = s.diameter, p = s.pressure;
  nlohmann::json dim;
  dim["B"] = json_number(g * std::sqrt(s.mass / K));
  dim["K_star"] = json_number(K / (rho * d * d * d * g * g));
  dim["sigma_star_xy"] = json_number(s.txy / (rho * d * d * g * g));
  dim["sigma_star_p"] = json_number(p / (rho * d * d * g * g));
  dim["sigma_prime_xy"] = json_number(s.txy * d / K);
  dim["sigma_prime_p"] = json_number(p * d / K);
  dim["inertial_number"] = json_number(p > 0 ? g * d * std::sqrt(rho / p) : NAN);
  dim["mu_effective"] = json_number(s.txy / (-s.tyy));
  dim["tau_f_gamma_dot"] = json_number(s.tau_f * g);
  return dim;
}

}  // namespace grainflow::dem
