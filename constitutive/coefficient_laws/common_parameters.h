// Keys of the analytic coefficient laws. A key two laws share (c1..c4, tau_f of constant and
// dense) keeps one default (constitutive/parameters.cc).
#pragma once

#include <vector>

#include "common/parameters.h"

namespace grainflow::constitutive {

/// tau_f, read as a constant by the constant and the dense law.
inline ParameterSpec tau_f_parameter() {
  return {"tau_f", "inf", PatternKind::Double, 0, 1e300, "", "force relaxation time tau_f [time], inf allowed", true};
}

/// The keys of the constant law (subsection Material/constant).
inline std::vector<ParameterSpec> coefficient_parameters() {
  using K = PatternKind;
  return {
      {"c1", "0", K::Double, -1e300, 1e300, "", "isotropic production c1 [stress/time]"},
      {"c2", "1", K::Double, -1e300, 1e300, "", "linear production c2 [stress]"},
      {"c3", "0", K::Double, -1e300, 1e300, "", "quadratic production c3 [stress*time]"},
      {"c4", "0", K::Double, -1e300, 1e300, "", "Jaumann-rate coefficient c4 [stress*time]"},
      {"tau_p", "1", K::Double, 0, 1e300, "", "probability relaxation time tau_p [time], inf allowed", true},
      tau_f_parameter(),
  };
}

}  // namespace grainflow::constitutive
