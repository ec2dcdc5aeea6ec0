// The material-point driver: runs a Model along a LoadingPath with an Integrator, cutting the
// step sequence at every jump and applying Model::jump there, and samples the stress.
#pragma once

#include <string>
#include <vector>

#include "constitutive/integrators/integrator.h"

namespace grainflow::constitutive {

struct PointSample {
  double t;
  Mat3 L;      // velocity gradient at t (right limit)
  Mat3 sigma;  // Cauchy stress, tension positive
  State y;
};

struct PointRun {
  std::vector<PointSample> samples;
  IntegratorStats stats;
  double run_seconds = 0;
};

enum class InitialState { rest, steady };

/// Runs from t = 0 to path.end_time(), sampling every output_interval and at both sides of
/// every jump (two samples with the same t). The initial state is rest (zero stress) or the
/// steady state under path.L_initial().
PointRun run_point(const Model& model, const LoadingPath& path, InitialState initial, double phi0,
                   const IntegrationSettings& settings, double output_interval);

/// Protocol numbers the summary reports (NaN where they do not apply).
struct ProtocolSummary {
  double steady_sxy = NAN, steady_syy = NAN, steady_pressure = NAN;  // just before the switch
  double jump_sxy = NAN;               // sigma_xy(switch+) - sigma_xy(switch-)
  double strain_to_zero_crossing = NAN;  // |gamma_dot| (t0 - t_switch) after a reversal or a
                                       // rotation by more than 90 degrees (stress along the new direction)
  double residual_fraction = NAN;      // sigma_xy(end) / sigma_xy(switch-) after cessation
  double final_sxy = NAN;
};

ProtocolSummary summarize(const std::vector<PointSample>& samples, const ShearProtocol& protocol);

}  // namespace grainflow::constitutive
