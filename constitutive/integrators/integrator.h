// Time integration of a Model along a LoadingPath, chosen by `set Method = ...` in
// subsection Integration: exact | implicit | cvode (and auto: exact where it applies).
//
// Every driver advances the state through one entry, Integrator::integrate, with MFront's
// behaviour-integration contract: the state at t0 and the velocity gradient on (t0, t1] in,
// the state at t1 out with (ok, dt_scale) and, only when asked, the consistent tangent
// d sigma(t1) / d L(t1). The material-point driver calls it between its events, the
// finite-element solver at each quadrature point for each coupled step (docs/model.md,
// "Integration").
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

/// The consistent tangent of one step: d sigma(t1) / d L(t1) for L linear in time on
/// [t0, t1] with L(t0) held fixed. Column k = 3 i + j is L_ij (row-major: xx xy xz yx yy yz
/// zx zy zz), rows the Voigt stress. Only the columns set in `columns` are computed, the
/// others are left zero (a simple-shear solver needs only L_xy).
struct Tangent {
  static constexpr unsigned all = 0x1ff;
  static constexpr unsigned shear_xy = 1u << 1;
  unsigned columns = all;
  Eigen::Matrix<double, 6, 9> dsigma_dL = Eigen::Matrix<double, 6, 9>::Zero();
  bool wants(int k) const { return (columns >> k) & 1u; }
};

/// What one step reports (MFront's integrate): ok, or not ok with a factor dt_scale < 1 by
/// which the caller should shrink the step before retrying; the state is then unchanged.
struct StepOutcome {
  bool ok = true;
  double dt_scale = 1.0;
  std::string message;  // why the step failed
};

class Integrator {
 public:
  static const char* kind() { return "integration method"; }
  /// Factor a failed step suggests: the step cut of the drivers.
  static constexpr double kFailureScale = 0.25;
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;

  /// The integration step: advances y from t0 to t1 along `path` (no jump inside (t0, t1]).
  /// With `tangent` the path must be linear in time on [t0, t1]; its wanted columns are filled.
  /// The integrator may keep history between calls that continue each other (same t0 as the
  /// last t1 and the same state); reset() drops it (after a jump).
  StepOutcome integrate(const Model& model, State& y, double t0, double t1, const LoadingPath& path,
                        Tangent* tangent = nullptr);
  /// integrate() for drivers without step control: throws NumericalError where it fails.
  void advance(const Model& model, State& y, double t0, double t1, const LoadingPath& path);
  virtual void reset() {}
  const IntegratorStats& stats() const { return stats_; }

 protected:
  /// The step itself; throws NumericalError where it fails. Fills *tangent when non-null; the
  /// default (tangent_by_differences) suits integrators without stage equations to differentiate.
  virtual void step(const Model& model, State& y, double t0, double t1, const LoadingPath& path,
                    Tangent* tangent) = 0;
  /// Central differences of step() from y0 at t0 in L(t1), relative increment `epsilon`.
  void tangent_by_differences(const Model& model, const State& y0, double t0, double t1,
                              const LoadingPath& path, double epsilon, Tangent& tangent);
  IntegratorStats stats_;
};

using IntegratorRegistry = Registry<Integrator>;

/// Creates the integrator named by settings.method ("auto" picks exact when the model is
/// affine for the path's velocity gradients, cvode otherwise).
std::unique_ptr<Integrator> create_integrator(const IntegrationSettings& settings);
std::unique_ptr<Integrator> create_integrator(const IntegrationSettings& settings, const Model& model,
                                              const LoadingPath& path);

/// Registry factories read these keys (subsection Integration).
IntegrationSettings integration_settings(const ParameterValues& integration);

}  // namespace grainflow::constitutive
