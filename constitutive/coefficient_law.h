// A coefficient law gives tau_p, tau_f and c1..c4 as functions of the volume fraction and
// the equivalent shear rate. Chosen by `set Coefficient law = <name>` in subsection Material.
#pragma once

#include <memory>
#include <string>

#include "common/registry.h"
#include "constitutive/coefficients.h"

namespace grainflow::constitutive {

class CoefficientLaw {
 public:
  static const char* kind() { return "coefficient law"; }
  virtual ~CoefficientLaw() = default;

  /// Coefficients at (phi, gamma_eq). Laws that diverge as gamma_eq -> 0 evaluate at
  /// max(gamma_eq, gamma_min()).
  virtual Coefficients evaluate(double phi, double gamma_eq) const = 0;

  /// Derivatives of every coefficient with respect to gamma_eq and phi (defaults: central
  /// differences; zero below gamma_min where the law is frozen).
  virtual Coefficients d_dgamma(double phi, double gamma_eq) const;
  virtual Coefficients d_dphi(double phi, double gamma_eq) const;

  virtual bool depends_on_phi() const { return false; }
  /// Rate below which the law is held constant (0: no floor).
  virtual double gamma_min() const { return 0.0; }
  /// Range of volume fraction the law is valid for.
  virtual double phi_max() const { return 1.0; }
};

using CoefficientLawRegistry = Registry<CoefficientLaw>;

/// Creates the law named in `values.text("Coefficient law")`.
std::unique_ptr<CoefficientLaw> create_coefficient_law(const ParameterValues& material);

}  // namespace grainflow::constitutive
