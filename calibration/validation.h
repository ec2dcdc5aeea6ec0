// The point of the calibration: the model with calibrated parameters against a DEM protocol,
// above all the reversal test that no fit saw. NRMS = RMS(model - DEM) over the samples
// after the switch / RMS(DEM) over the steady second half before it; protocol numbers are
// measured the same way on both series.
#pragma once

#include <string>
#include <vector>

#include "calibration/dem_run.h"
#include "constitutive/model.h"

namespace grainflow::calibration {

/// Numbers of one series (t, sxy, pressure) through a switch at t_s (index k0 first after).
struct ProtocolMetrics {
  double steady_sxy = NAN;       // mean over the second half of the time before the switch
  double steady_pressure = NAN;
  double jump_sxy = NAN;         // first sample after the switch minus steady_sxy
  double jump_fraction = NAN;    // jump / steady
  double zero_crossing_strain = NAN;  // reversal: |g| (t0 - t_s) at the first sign change
  double half_rebuild_strain = NAN;   // reversal: strain to sigma_xy = -steady/2 (5-sample mean)
  double residual_fraction = NAN;     // cessation: mean of the last 10 % / steady
  double pressure_min_fraction = NAN; // min (5-sample running mean) pressure after the switch / steady
  double pressure_min_strain = NAN;   // |g| (t - t_s) where the pressure is lowest
};

ProtocolMetrics protocol_metrics(const std::vector<double>& t, const std::vector<double>& sxy,
                                 const std::vector<double>& pressure, std::size_t k0, double t_switch, double g,
                                 const std::string& kind);

std::vector<double> running_mean(const std::vector<double>& x, std::size_t k0, int width);

struct Validation {
  std::string run, mode, kind;   // run dir, which parameters (steady | transient), protocol
  bool held_out = true;          // not used by the fit that made the parameters
  double phi = NAN, gamma_dot = NAN;
  double nrms_sxy = NAN, nrms_syy = NAN, nrms_pressure = NAN;
  /// NRMS of the DEM about its own steady mean (second half before the switch): what a
  /// perfect mean-field model scores against these fluctuations.
  double floor_sxy = NAN, floor_syy = NAN, floor_pressure = NAN;
  ProtocolMetrics dem, model;
  double Z_steady = NAN, Z_min_fraction = NAN, Z_min_strain = NAN;  // DEM coordination number
  std::vector<double> t;
  std::vector<Vec6> dem_stress, model_stress;
  std::vector<double> Z;
};

Validation validate(const DemRun& run, const constitutive::Model& model, StressPart part, const std::string& mode,
                    bool held_out);

}  // namespace grainflow::calibration
