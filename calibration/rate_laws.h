// Laws over gamma_eq from the calibrated states at one phi: q = sign * A gamma^n, a straight
// line in (ln gamma, ln|q|) fitted by weighted least squares with weights 1/sigma_ln q,
// sigma_ln q = sigma_q / |q|. With more points than parameters the covariance is scaled by
// max(1, chi2/dof) (scatter beyond the stated errors widens the uncertainty). The seed-004
// rate index of a stress component is c = n/2 (sigma ~ gamma_dot^(2c): c = 0 rate
// independent, solid-like; c = 1 Bagnold, gas-like).
#pragma once

#include <string>
#include <vector>

#include "calibration/parameters_file.h"

namespace grainflow::calibration {

/// Throws InputError (naming `quantity`) with fewer than two distinct rates, or if q changes
/// sign or is zero over the sweep.
PowerLaw fit_power_law(const std::string& quantity, double phi, const std::vector<double>& gamma,
                       const std::vector<double>& q, const std::vector<double>& sigma_q);

struct RateIndex {
  std::string component;  // sxy, syy, pressure
  double phi = NAN;
  double c = NAN, sigma = NAN;
};
RateIndex rate_index(const PowerLaw& stress_law);

}  // namespace grainflow::calibration
