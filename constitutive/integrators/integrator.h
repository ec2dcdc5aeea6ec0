// Time integration of a Model along a LoadingPath, chosen by `set Method = ...` in
// subsection Integration: exact | implicit | cvode (and auto: exact where it applies).
#pragma once

#include <memory>
#include <string>

#include "common/registry.h"
#include "constitutive/model.h"
#include "constitutive/point_driver/loading_path.h"

namespace grainflow::constitutive {

struct IntegrationSettings {
  std::string method = "auto";
  double time_step = 1e-2;   // implicit: step; exact: quadrature step where L varies
  double tolerance = 1e-8;   // cvode: relative tolerance (absolute: tolerance * stress_scale)
  double stress_scale = 1.0; // typical stress magnitude for absolute tolerances
};

struct IntegratorStats {
  long steps = 0;
  long rate_evaluations = 0;
  long jacobian_evaluations = 0;
  long factorizations = 0;
};

class Integrator {
 public:
  static const char* kind() { return "integration method"; }
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  /// Advances y from t0 to t1; L has no jump inside (t0, t1]. The integrator may keep
  /// history between calls that continue each other; reset() drops it (after a jump).
  virtual void advance(const Model& model, State& y, double t0, double t1, const LoadingPath& path) = 0;
  virtual void reset() {}
  const IntegratorStats& stats() const { return stats_; }

 protected:
  IntegratorStats stats_;
};

using IntegratorRegistry = Registry<Integrator>;

/// Creates the integrator named by settings.method ("auto" picks exact when the model is
/// affine for the path's velocity gradients, implicit otherwise).
std::unique_ptr<Integrator> create_integrator(const IntegrationSettings& settings, const Model& model,
                                              const LoadingPath& path);

/// Registry factories read these keys (subsection Integration).
IntegrationSettings integration_settings(const ParameterValues& integration);

}  // namespace grainflow::constitutive
