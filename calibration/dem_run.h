// One DEM run as the engine writes it (docs/dem.md): DIR/stress.csv (t, gamma_dot, the
// contact part sxx..syz and the kinetic part kxx..kyz of the Cauchy stress, tension
// positive, Z, more columns optional), DIR/ages.csv (histograms of live-contact ages and
// ended-contact lifetimes) and DIR/summary.json (shear rate, volume fraction, contact law).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "constitutive/tensor.h"

namespace grainflow::calibration {

using constitutive::Vec6;

enum class StressPart { contact, total };
StressPart stress_part(const std::string& name);  // "contact" | "total"

struct StressSeries {
  std::vector<double> t, gamma_dot, Z;
  std::vector<Vec6> contact, kinetic;  // Voigt xx yy zz xy xz yz
  /// Standard errors of the columns s.., k.. (columns s.._se, k.._se of an ensemble mean);
  /// empty when the file has none.
  std::vector<Vec6> contact_se, kinetic_se;
  Vec6 se_floor_contact = Vec6::Zero(), se_floor_total = Vec6::Zero();  // a tenth of the median se
  /// dt_i / dt_ref: the time sample i stands for (half the distance to its neighbours) over
  /// the sample interval of the steady part (the last half before any switch), where the
  /// noise is measured; 1 on a uniform grid.
  std::vector<double> interval_weight;
  double ensemble_size = 1;  // independent runs averaged into the series (summary ensemble_size)
  std::size_t size() const { return t.size(); }
  /// The stress the fit uses: contact part, or contact + kinetic.
  Vec6 stress(std::size_t i, StressPart part) const {
    return part == StressPart::contact ? contact[i] : Vec6(contact[i] + kinetic[i]);
  }
  /// The factor on (model - data) / noise of Voigt component k of sample i in a least-squares
  /// residual, the square root of the sample's information (docs/calibration.md, "Weights"):
  /// sqrt(interval_weight ensemble_size), or sqrt(interval_weight) noise / se with standard
  /// errors (se floored at a tenth of the run's median se of the component). `noise` is the
  /// single-sample standard deviation of the component.
  double residual_weight(std::size_t i, int k, StressPart part, double noise) const;
};

/// The interval weights of sample times t whose steady part ends before sample `end`.
std::vector<double> interval_weights(const std::vector<double>& t, std::size_t end);

/// Age histograms: bins [lo, hi) (hi may be inf for an overflow bin) with counts.
struct AgeHistogram {
  std::vector<double> lo, hi;
  std::vector<double> live;   // live-contact ages
  std::vector<double> ended;  // ended-contact lifetimes (empty if not written)
  std::string path;
};

struct RunSummary {
  double shear_rate = NAN;
  double volume_fraction = NAN;
  std::string protocol;          // a kind of common/shear_history.h ("" if not stated)
  double switch_time = NAN;      // time of the switch if stated
  double rotation_angle = NAN;   // rotation: theta after the switch [degrees] if stated
  double rate_factor = NAN;      // rate_step: factor if stated
  std::string contact_law;       // parallel | serial | ... ("" if not stated)
  std::map<std::string, double> contact_parameters;  // e.g. K, R, kn, mu, e
  long seed = -1;
  std::string preparation = "lattice";  // the packing the run started from (DEM Preparation/Protocol)
  bool preparation_stated = false;      // the summary says it (a DEM summary without the key: lattice)
  std::string initial_state = "rest";   // rest | steady (run_format::kInitialStateKey)
  std::string replica_of;               // the scene the run is a replica of ("" if not stated)
  int ensemble_size = 1;                // stress.csv is the mean of this many runs
  int version = 1;                      // run format version of the file
};

/// The protocol as read from the gamma_dot column (and the summary where it says more);
/// kinds as in common/shear_history.h.
struct RunProtocol {
  std::string kind;                // steady (constant rate from t = 0) | reversal | cessation | rate_step | rotation
  double shear_rate = NAN;         // rate before the switch
  double switch_time = INFINITY;   // inf for steady
  std::size_t switch_index = 0;    // first sample at or after the switch (size() if none)
  double rotation_angle = 180;     // rotation: theta after the switch [degrees] (from the summary)
  double rate_factor = 1;          // rate_step: rate after / rate before
};

struct DemRun {
  std::string dir;
  RunSummary summary;
  StressSeries stress;
  std::optional<AgeHistogram> ages;
  RunProtocol protocol;
  std::string label() const;  // short name for reports
  /// Runs with the same non-empty key are replicas (averaged where series are averaged):
  /// protocol (kind, rate, switch time, angle, factor), initial state, volume fraction, and
  /// either the same replica_of or the same stated preparation and contact law with its
  /// parameters. "" when the run does not say enough to be anyone's replica.
  std::string replica_key() const;
};

/// Reads DIR/stress.csv, DIR/summary.json and DIR/ages.csv (required if need_ages, else read
/// when present). Errors name the file and the missing column or key.
DemRun read_dem_run(const std::string& dir, bool need_ages);

StressSeries read_stress_csv(const std::string& path);
AgeHistogram read_ages_csv(const std::string& path);
RunSummary read_run_summary(const std::string& path);
/// Finds the switch in the gamma_dot column (a change by more than 1e-6 of the initial
/// rate) and classifies it (reversal, cessation, rate_step); the summary's protocol and
/// switch time take precedence if given. A rotation keeps gamma_dot: its switch time and
/// angle must come from the summary. A run with initial_state steady may switch at its first
/// sample (a branch from a restart): the rate before it is the summary's shear_rate.
RunProtocol detect_protocol(const StressSeries& s, const RunSummary& summary, const std::string& where);

}  // namespace grainflow::calibration
