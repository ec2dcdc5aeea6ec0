// Shear protocols gamma_dot(t), chosen by name (`Shear/Protocol`) from a registry. A change
// of rate is applied homogeneously by the simulation (every particle's x-velocity changes by
// (gamma_dot_new - gamma_dot_old)(y - L_y/2), fluctuations and spins kept).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/parameters.h"
#include "common/registry.h"

namespace grainflow::dem {

class Protocol {
 public:
  static const char* kind() { return "shear protocol"; }
  virtual ~Protocol() = default;
  virtual std::string name() const = 0;
  virtual double shear_rate(double t) const = 0;
  /// Time of the switch (reversal, cessation), or a negative number if none.
  virtual double switch_time() const { return -1.0; }
};

using ProtocolRegistry = Registry<Protocol>;

/// The protocol named in the Shear section values.
std::unique_ptr<Protocol> make_protocol(const ParameterValues& shear);

}  // namespace grainflow::dem
