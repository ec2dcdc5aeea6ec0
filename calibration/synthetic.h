// Synthetic DEM output: the constitutive model's series plus noise, written in the DEM run
// format (common/run_format.h: stress.csv, ages.csv, summary.json). For the round-trip tests
// and demos of the calibration: calibrating these must give back the parameters that made
// them.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "constitutive/model.h"

namespace grainflow::calibration {

struct SyntheticRun {
  std::string protocol = "steady";  // steady | reversal | cessation | rate_step | rotation
  double rotation_angle = 180;      // rotation [degrees]
  double rate_factor = 1;           // rate_step
  double phi = 0.6;
  double gamma_dot = 0.1;
  double switch_time = 50;
  double end_time = 100;
  double dt = 0.1;                 // output interval
  std::vector<double> times;       // sample times (overrides dt; e.g. fine, then coarse)
  std::string initial_state = "rest";  // rest (start-up) | steady (starts sheared, a restart branch)
  double start_time = 0;           // first sample time (with dt)
  std::string preparation = "lattice";  // written as preparation.protocol ("" : not written)
  std::string replica_of;          // written if not empty
  int ensemble_size = 1;           // written if > 1 (the noise is then per sample of the mean)
  bool ages = true;                // write ages.csv
  double noise = 0.0;              // standard deviation of white noise on each contact component
  double kinetic_fraction = 0.0;   // kinetic part = fraction * model stress; contact part the rest
  unsigned long seed = 1;
  // Age histogram: live contacts, a fraction `head_fraction` of short contacts with mean
  // age tau_head, the rest with the exponential tail tau_p.
  double tau_p = 10;
  double tau_head = 0.05;
  double head_fraction = 0.5;
  double contacts = 2e5;   // expected number of counted contacts
  double bin_width = 0.5;
  int bins = 120;
  std::string contact_law = "parallel";
  std::map<std::string, double> contact_parameters;
};

/// Runs `model` along the protocol (from rest, or from its steady state) and writes
/// DIR/stress.csv, DIR/ages.csv (if ages) and DIR/summary.json.
void write_synthetic_run(const std::string& dir, const constitutive::Model& model, const SyntheticRun& spec);

}  // namespace grainflow::calibration
