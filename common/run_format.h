// The DEM run format (docs/dem.md "Outputs", docs/layout.md): the files of a run directory,
// their column names and the summary.json keys, with a version. Written by the DEM
// (dem/run.cc, dem/simulation.cc) and by the synthetic-data writer (calibration/synthetic.cc),
// read by the calibration (calibration/dem_run.cc): all three take the names from here.
//
// Versions: 2 writes "run_format_version": 2 and the protocol's rotation_angle / rate_factor;
// a summary without the key is version 1 (the same files and columns; the version-1
// spellings in summary_aliases_v1() and ages_aliases_v1() are accepted). A version-2 summary
// must state contact_law {name, parameters} and protocol {kind, ...}; version 1 may omit
// both (the DEM wrote them, foreign files did not), and neither may give the protocol as a
// plain string. Optional version-2 keys for runs as they come (docs/calibration.md, "Runs"):
// initial_state, replica_of, ensemble_size.
#pragma once

#include <string>
#include <vector>

namespace grainflow::run_format {

constexpr int kVersion = 2;
constexpr const char* kVersionKey = "run_format_version";

constexpr const char* kStressFile = "stress.csv";
constexpr const char* kAgesFile = "ages.csv";
constexpr const char* kSummaryFile = "summary.json";

/// The six Voigt components xx yy zz xy xz yz, the suffixes of the stress columns: s<c> is the
/// contact part, k<c> the kinetic part of the Cauchy stress (tension positive), t<c> their sum
/// (summary.json steady means).
const std::vector<std::string>& voigt_suffixes();

/// stress.csv columns every run has and the reader needs: t, gamma_dot, s.., k.., Z.
const std::vector<std::string>& stress_required_columns();
/// stress.csv columns of a DEM run: the required ones, strain, sxy_skew, then the optional
/// groups of the statistics asked for (pressure: p, p_contact, p_kinetic; fabric: A.., A_dev,
/// A_angle; groups: group_mean, group_max; energy: E_kin, E_el, W_shear, D_diss, E_residual).
std::vector<std::string> stress_columns(bool pressure, bool fabric, bool groups, bool energy);
/// Index of `name` in `columns` (throws std::out_of_range naming it if absent).
std::size_t column_index(const std::vector<std::string>& columns, const std::string& name);

/// ages.csv: bins [age_lo, age_hi) with live-contact and ended-contact counts, then the
/// normalised densities and the mean normal force of the live contacts of each bin.
const std::vector<std::string>& ages_columns();
const std::vector<std::string>& ages_required_columns();  // age_lo, age_hi, live
constexpr const char* kAgesEnded = "ended";

/// summary.json "initial_state": "rest" (default: sheared from a packing at rest, the
/// start-up) or "steady" (the run starts in the sheared steady state at its first rate, e.g.
/// a restart branch).
constexpr const char* kInitialStateKey = "initial_state";
/// summary.json "replica_of": the scene the run is a replica of (the same scene except the
/// seed); runs with the same value (and protocol) are averaged as replicas.
constexpr const char* kReplicaKey = "replica_of";
/// summary.json "ensemble_size": stress.csv is the mean of this many independent runs.
constexpr const char* kEnsembleSizeKey = "ensemble_size";
/// stress.csv: the standard error of a column of an ensemble mean is the column `<name>_se`.
constexpr const char* kStandardErrorSuffix = "_se";

/// summary.json: the keys a reader needs, every key a writer may write (top level and inside
/// "protocol"), and version-1 spellings (alias -> key).
const std::vector<std::string>& summary_required_keys();  // shear_rate, volume_fraction
/// Also required from version 2 on: contact_law, protocol.
const std::vector<std::string>& summary_required_keys_v2();
const std::vector<std::string>& summary_keys();
const std::vector<std::string>& protocol_keys();
struct Alias {
  std::string alias, key;
};
const std::vector<Alias>& summary_aliases_v1();   // gamma_dot -> shear_rate, phi -> volume_fraction, contact -> contact_law
const std::vector<Alias>& protocol_aliases_v1();  // name, type -> kind
const std::vector<Alias>& ages_aliases_v1();      // bin_lo, lo -> age_lo, ...

/// The key `key` of a summary of `version` means: the canonical key, or "" if unknown.
std::string summary_key(const std::string& key, int version);
std::string protocol_key(const std::string& key, int version);

}  // namespace grainflow::run_format
