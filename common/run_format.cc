#include "common/run_format.h"

#include <stdexcept>

namespace grainflow::run_format {

const std::vector<std::string>& voigt_suffixes() {
  static const std::vector<std::string> v = {"xx", "yy", "zz", "xy", "xz", "yz"};
  return v;
}

const std::vector<std::string>& stress_required_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> c = {"t", "gamma_dot"};
    for (const auto& s : voigt_suffixes()) c.push_back("s" + s);
    for (const auto& s : voigt_suffixes()) c.push_back("k" + s);
    c.push_back("Z");
    return c;
  }();
  return c;
}

std::vector<std::string> stress_columns(bool pressure, bool fabric, bool groups, bool energy) {
  std::vector<std::string> c = stress_required_columns();
  c.insert(c.end(), {"strain", "sxy_skew"});
  if (pressure) c.insert(c.end(), {"p", "p_contact", "p_kinetic"});
  if (fabric) c.insert(c.end(), {"Axx", "Ayy", "Azz", "Axy", "Axz", "Ayz", "A_dev", "A_angle"});
  if (groups) c.insert(c.end(), {"group_mean", "group_max"});
  if (energy) c.insert(c.end(), {"E_kin", "E_el", "W_shear", "D_diss", "E_residual"});
  return c;
}

std::size_t column_index(const std::vector<std::string>& columns, const std::string& name) {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw std::out_of_range("run format: no column '" + name + "'");
}

const std::vector<std::string>& ages_columns() {
  static const std::vector<std::string> c = {"age_lo",       "age_hi",        "live",
                                             kAgesEnded,     "live_density",  "ended_density",
                                             "mean_normal_force"};
  return c;
}

const std::vector<std::string>& ages_required_columns() {
  static const std::vector<std::string> c = {"age_lo", "age_hi", "live"};
  return c;
}

const std::vector<std::string>& summary_required_keys() {
  static const std::vector<std::string> k = {"shear_rate", "volume_fraction"};
  return k;
}

const std::vector<std::string>& summary_required_keys_v2() {
  static const std::vector<std::string> k = {"contact_law", "protocol"};
  return k;
}

const std::vector<std::string>& summary_keys() {
  // Written by dem/run.cc (schema ... performance) and calibration/synthetic.cc (synthetic);
  // switch_time and contact_parameters are accepted at the top level as the reader always did.
  static const std::vector<std::string> k = {kVersionKey, "schema",       "version",     "shear_rate",
                                             "volume_fraction", "seed",   "protocol",    "contact_law",
                                             "contact_parameters", "switch_time", "particles", "box",
                                             "time_step", "contact_time", "tau_f",       "statistics",
                                             "steady",    "dimensionless", "contacts_ended_in_window",
                                             "preparation", "performance", "synthetic", kInitialStateKey, kReplicaKey, kEnsembleSizeKey,
                                             "tau_f_nonfinite"};  // tau_f = inf: null + note (common/json_output.h)
  return k;
}

const std::vector<std::string>& protocol_keys() {
  static const std::vector<std::string> k = {"kind",      "switch_time",  "end_time",       "amplitude",
                                             "frequency", "history_file", "rotation_angle", "rate_factor"};
  return k;
}

const std::vector<Alias>& summary_aliases_v1() {
  // tau_p_estimate: a first tail estimate the DEM wrote in version 1; the calibration's tail
  // fit (calibration/tail_fit.h) is the one estimate now.
  static const std::vector<Alias> a = {
      {"gamma_dot", "shear_rate"}, {"phi", "volume_fraction"}, {"contact", "contact_law"}, {"tau_p_estimate", "tau_p_estimate"}};
  return a;
}

const std::vector<Alias>& protocol_aliases_v1() {
  static const std::vector<Alias> a = {{"name", "kind"}, {"type", "kind"}};
  return a;
}

const std::vector<Alias>& ages_aliases_v1() {
  static const std::vector<Alias> a = {{"bin_lo", "age_lo"},       {"lo", "age_lo"},       {"bin_hi", "age_hi"},
                                       {"hi", "age_hi"},           {"live_count", "live"}, {"n_live", "live"},
                                       {"ended_count", kAgesEnded}, {"n_ended", kAgesEnded}};
  return a;
}

namespace {
std::string canonical(const std::string& key, int version, const std::vector<std::string>& keys,
                      const std::vector<Alias>& aliases_v1) {
  for (const auto& k : keys)
    if (k == key) return k;
  if (version <= 1)
    for (const auto& a : aliases_v1)
      if (a.alias == key) return a.key;
  return "";
}
}  // namespace

std::string summary_key(const std::string& key, int version) {
  return canonical(key, version, summary_keys(), summary_aliases_v1());
}

std::string protocol_key(const std::string& key, int version) {
  return canonical(key, version, protocol_keys(), protocol_aliases_v1());
}

}  // namespace grainflow::run_format
