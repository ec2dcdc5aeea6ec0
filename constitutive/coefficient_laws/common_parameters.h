// Keys shared by the analytic coefficient laws (subsection Material).
#pragma once

#include <vector>

#include "common/parameters.h"

namespace grainflow::constitutive {

inline std::vector<ParameterSpec> coefficient_parameters() {
  using K = PatternKind;
  return {
      {"c1", "0", K::Double, -1e300, 1e300, "", "isotropic production c1 [stress/time] (dense law: prefactor A1)"},
      {"c2", "1", K::Double, -1e300, 1e300, "", "linear production c2 [stress] (dense law: prefactor A2)"},
      {"c3", "0", K::Double, -1e300, 1e300, "", "quadratic production c3 [stress*time] (dense law: prefactor A3)"},
      {"c4", "0", K::Double, -1e300, 1e300, "", "Jaumann-rate coefficient c4 [stress*time] (dense law: prefactor A4)"},
      {"tau_p", "1", K::Double, 0, 1e300, "", "probability relaxation time tau_p [time] (constant law), inf allowed", true},
      {"tau_f", "inf", K::Double, 0, 1e300, "", "force relaxation time tau_f [time], inf allowed", true},
  };
}

}  // namespace grainflow::constitutive
