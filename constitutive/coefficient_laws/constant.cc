// `constant`: every coefficient fixed; with finite tau this is the co-rotational Jeffreys
// fluid (Maxwell when c4 = 0).
#include <cmath>

#include "constitutive/coefficient_law.h"
#include "constitutive/coefficient_laws/common_parameters.h"

namespace grainflow::constitutive {
namespace {

class ConstantLaw final : public CoefficientLaw {
 public:
  explicit ConstantLaw(const ParameterValues& v) {
    k_.c1 = v.real("c1");
    k_.c2 = v.real("c2");
    k_.c3 = v.real("c3");
    k_.c4 = v.real("c4");
    k_.tau_p = v.real("tau_p");
    k_.tau_f = v.real("tau_f");
    if (!(k_.tau_p > 0) || !(k_.tau_f > 0))
      throw InputError("Material/constant/tau_p and Material/constant/tau_f must be positive (inf allowed)");
  }
  Coefficients evaluate(double, double) const override { return k_; }
  Coefficients d_dgamma(double, double) const override { return {0, 0, 0, 0, 0, 0}; }

 private:
  Coefficients k_;
};

}  // namespace

GRAINFLOW_REGISTER(CoefficientLaw, "constant",
                   "c1..c4, tau_p, tau_f fixed: the co-rotational Jeffreys (Maxwell if c4 = 0) fluid",
                   coefficient_parameters(),
                   [](const ParameterValues& v) { return std::unique_ptr<CoefficientLaw>(new ConstantLaw(v)); })

}  // namespace grainflow::constitutive
