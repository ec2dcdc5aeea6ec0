// Shear protocols gamma_dot(t) and theta(t), chosen by name (`Shear/Protocol`) from a
// registry: the interface the simulation calls, a thin adapter over the one definition of a
// shear history (common/shear_history.h; the `file` table of t, gamma_dot is read here). A
// change of rate is applied homogeneously by the simulation (every particle's x-velocity
// changes by (gamma_dot_new - gamma_dot_old)(y - L_y/2), fluctuations and spins kept).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "common/registry.h"
#include "common/shear_history.h"

namespace grainflow::dem {

class Protocol {
 public:
  static const char* kind() { return "shear protocol"; }
  virtual ~Protocol() = default;
  virtual std::string name() const = 0;
  virtual double shear_rate(double t) const = 0;
  /// Direction of the shear velocity in the flow-vorticity plane just after t [rad]:
  /// u = shear_rate(t) y (cos theta e_x + sin theta e_z). 0 for every protocol but rotation.
  virtual double shear_angle(double t) const { return 0.0; }
  /// Time of the switch (reversal, cessation, rate step, rotation), or a negative number if none.
  virtual double switch_time() const { return -1.0; }
};

using ProtocolRegistry = Registry<Protocol>;

/// How the DEM's `Shear` section spells a shear history (kinds, defaults, documentation).
const ShearHistoryKeys& shear_keys();

/// The protocol named in the Shear section values.
std::unique_ptr<Protocol> make_protocol(const ParameterValues& shear);

}  // namespace grainflow::dem
