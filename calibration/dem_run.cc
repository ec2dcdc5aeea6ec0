#include "calibration/dem_run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/csv_table.h"
#include "common/parameters.h"
#include "common/run_format.h"
#include "common/shear_history.h"

namespace grainflow::calibration {

StressPart stress_part(const std::string& name) {
  if (name == "contact") return StressPart::contact;
  if (name == "total") return StressPart::total;
  throw InputError("Stress = '" + name + "' is not contact or total");
}

std::string DemRun::label() const {
  std::ostringstream s;
  s << std::filesystem::path(dir).filename().string();
  return s.str();
}

StressSeries read_stress_csv(const std::string& path) {
  namespace rf = run_format;
  const CsvTable t = CsvTable::read(path);
  StressSeries s;
  s.t = t.column("t");
  s.gamma_dot = t.column("gamma_dot");
  std::vector<const std::vector<double>*> sc(6), kc(6);
  for (int i = 0; i < 6; ++i) {
    sc[i] = &t.column("s" + rf::voigt_suffixes()[i]);
    kc[i] = &t.column("k" + rf::voigt_suffixes()[i]);
  }
  s.Z = t.column("Z");
  if (t.rows() < 2) throw InputError(path + ": fewer than two rows");
  // Standard errors of an ensemble mean: all twelve s.._se, k.._se columns or none.
  std::vector<const std::vector<double>*> se;
  for (const auto& part : {"s", "k"})
    for (const auto& c : rf::voigt_suffixes()) {
      const std::string name = part + c + rf::kStandardErrorSuffix;
      if (t.has(name)) se.push_back(&t.column(name));
      else if (!se.empty()) throw InputError(path + ": has standard-error columns but not '" + name + "' (all of s.._se, k.._se or none)");
    }
  if (!se.empty() && se.size() != 12)
    throw InputError(path + ": has standard-error columns but not '" + std::string("s") + rf::voigt_suffixes()[0] +
                     rf::kStandardErrorSuffix + "' (all of s.._se, k.._se or none)");
  s.contact.resize(t.rows());
  s.kinetic.resize(t.rows());
  if (!se.empty()) s.contact_se.resize(t.rows()), s.kinetic_se.resize(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (int i = 0; i < 6; ++i) {
      s.contact[r][i] = (*sc[i])[r];
      s.kinetic[r][i] = (*kc[i])[r];
      if (!se.empty()) {
        s.contact_se[r][i] = (*se[i])[r];
        s.kinetic_se[r][i] = (*se[6 + i])[r];
        if (!(s.contact_se[r][i] >= 0 && s.kinetic_se[r][i] >= 0))
          throw InputError(path + ": negative or non-numeric standard error at row " + std::to_string(r + 2));
      }
    }
    if (r > 0 && !(s.t[r] >= s.t[r - 1]))
      throw InputError(path + ": time column t is not non-decreasing at row " + std::to_string(r + 2));
  }
  if (!se.empty()) {
    // Floors: samples where every member of the ensemble agrees (the start from rest) would
    // otherwise weigh infinitely; a tenth of the median standard error of the component.
    for (int c = 0; c < 6; ++c) {
      std::vector<double> sc_, st_;
      for (std::size_t r = 0; r < s.size(); ++r) {
        sc_.push_back(s.contact_se[r][c]);
        st_.push_back(std::hypot(s.contact_se[r][c], s.kinetic_se[r][c]));
      }
      for (auto* v : {&sc_, &st_}) std::nth_element(v->begin(), v->begin() + long(v->size() / 2), v->end());
      s.se_floor_contact[c] = 0.1 * sc_[sc_.size() / 2];
      s.se_floor_total[c] = 0.1 * st_[st_.size() / 2];
    }
  }
  s.interval_weight = interval_weights(s.t, s.size());
  return s;
}

std::vector<double> interval_weights(const std::vector<double>& t, std::size_t end) {
  const std::size_t n = t.size();
  std::vector<double> w(n, 1.0);
  if (n < 2) return w;
  // The time each sample stands for: half the distance between its neighbours (the
  // trapezoidal rule's weights).
  std::vector<double> span(n);
  for (std::size_t i = 0; i < n; ++i)
    span[i] = i == 0 ? t[1] - t[0] : i + 1 == n ? t[n - 1] - t[n - 2] : 0.5 * (t[i + 1] - t[i - 1]);
  // The reference: the median interval of the last half of the steady part, where the noise
  // and its inefficiency are measured.
  end = std::clamp<std::size_t>(end, 2, n);
  std::vector<double> d;
  for (std::size_t i = end / 2; i < end; ++i)
    if (i > 0 && t[i] > t[i - 1]) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return w;
  std::nth_element(d.begin(), d.begin() + long(d.size() / 2), d.end());
  const double ref = d[d.size() / 2];
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::max(0.0, span[i]) / ref;
    w[i] = std::abs(r - 1) < 1e-6 ? 1.0 : r;  // a uniform grid keeps exactly the weights of counts
  }
  return w;
}

double StressSeries::residual_weight(std::size_t i, int k, StressPart part, double noise) const {
  const double iw = interval_weight.empty() ? 1.0 : interval_weight[i];
  if (contact_se.empty()) return std::sqrt(iw * ensemble_size);
  auto se_of = [&](std::size_t r) {
    const double c = contact_se[r][k], kk = kinetic_se[r][k];
    return part == StressPart::contact ? c : std::hypot(c, kk);
  };
  const double se = std::max(se_of(i), (part == StressPart::contact ? se_floor_contact : se_floor_total)[k]);
  if (!(se > 0)) return std::sqrt(iw * ensemble_size);
  return std::sqrt(iw) * noise / se;
}

AgeHistogram read_ages_csv(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  // A column under its name, or under a version-1 spelling (run_format::ages_aliases_v1).
  auto spellings = [](const std::string& name) {
    std::vector<std::string> n = {name};
    for (const auto& a : run_format::ages_aliases_v1())
      if (a.key == name) n.push_back(a.alias);
    return n;
  };
  AgeHistogram h;
  h.path = path;
  h.lo = t.column_any(spellings("age_lo"));
  h.hi = t.column_any(spellings("age_hi"));
  h.live = t.column_any(spellings("live"));
  for (const auto& n : spellings(run_format::kAgesEnded))
    if (t.has(n)) {
      h.ended = t.column(n);
      break;
    }
  for (std::size_t i = 0; i < h.lo.size(); ++i) {
    if (!(h.hi[i] > h.lo[i])) throw InputError(path + ": bin " + std::to_string(i) + " has hi <= lo");
    if (i > 0 && h.lo[i] < h.hi[i - 1] - 1e-12 * std::abs(h.hi[i - 1]))
      throw InputError(path + ": bins overlap at row " + std::to_string(i + 2));
  }
  return h;
}

namespace {

using json = nlohmann::json;

double json_real(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    try {
      return parse_real(j.get<std::string>(), "");
    } catch (const InputError&) {
      return NAN;
    }
  }
  return NAN;
}

// The summary's keys under their canonical names (version-1 spellings mapped); unknown keys
// are an error naming the key and the file.
std::map<std::string, const json*> canonical_keys(const json& j, int version, const std::string& path,
                                                  const std::string& where,
                                                  std::string (*canonical)(const std::string&, int)) {
  std::map<std::string, const json*> out;
  for (const auto& [k, v] : j.items()) {
    const std::string c = canonical(k, version);
    if (c.empty())
      throw InputError(path + ": unknown key \"" + where + k + "\" (run format version " + std::to_string(version) +
                       "; the keys are listed in common/run_format.cc)");
    if (c == k || !out.count(c)) out[c] = &v;  // the canonical spelling wins over an alias
  }
  return out;
}

const json* get(const std::map<std::string, const json*>& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? nullptr : it->second;
}

const json* find_any(const json& j, const std::vector<std::string>& keys) {
  if (!j.is_object()) return nullptr;
  for (const auto& k : keys)
    if (j.contains(k)) return &j.at(k);
  return nullptr;
}

}  // namespace

RunSummary read_run_summary(const std::string& path) {
  namespace rf = run_format;
  std::ifstream in(path);
  if (!in) throw InputError("cannot read " + path);
  json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object()) throw InputError(path + ": not a JSON object");
  RunSummary s;
  int version = 1;
  if (j.contains(rf::kVersionKey)) {
    const json& v = j.at(rf::kVersionKey);
    if (!v.is_number_integer() || v.get<int>() < 1 || v.get<int>() > rf::kVersion)
      throw InputError(path + ": \"" + std::string(rf::kVersionKey) + "\" = " + v.dump() + " is not a run format version " +
                       "this build reads (1 ... " + std::to_string(rf::kVersion) + ")");
    version = v.get<int>();
  }
  s.version = version;
  const auto keys = canonical_keys(j, version, path, "", &rf::summary_key);
  for (const auto& k : rf::summary_required_keys())
    if (!get(keys, k)) throw InputError(path + ": missing key \"" + k + "\"");
  if (version >= 2)
    for (const auto& k : rf::summary_required_keys_v2())
      if (!get(keys, k))
        throw InputError(path + ": missing key \"" + k + "\" (required from run format version 2; " +
                         (k == std::string("protocol") ? "{\"kind\": ..., \"switch_time\": ...}" : "{\"name\": ..., \"parameters\": {...}}") + ")");
  s.shear_rate = json_real(*get(keys, "shear_rate"));
  s.volume_fraction = json_real(*get(keys, "volume_fraction"));
  if (!std::isfinite(s.shear_rate) || !std::isfinite(s.volume_fraction))
    throw InputError(path + ": shear_rate and volume_fraction must be numbers");
  if (const json* p = get(keys, "protocol")) {
    if (!p->is_object())
      throw InputError(path + ": key \"protocol\" = " + p->dump() +
                       " is not an object; write {\"kind\": ..., \"switch_time\": ...} (docs/dem.md, summary.json)");
    {
      const auto pk = canonical_keys(*p, version, path, "protocol.", &rf::protocol_key);
      const json* k = get(pk, "kind");
      if (!k || !k->is_string()) throw InputError(path + ": key \"protocol.kind\" missing or not a string");
      s.protocol = k->get<std::string>();
      if (const json* t = get(pk, "switch_time")) s.switch_time = json_real(*t);
      if (const json* a = get(pk, "rotation_angle")) s.rotation_angle = json_real(*a);
      if (const json* f = get(pk, "rate_factor")) s.rate_factor = json_real(*f);
    }
  }
  if (const json* t = get(keys, "switch_time")) s.switch_time = json_real(*t);
  if (const json* p = get(keys, "preparation")) {
    const json* k = find_any(*p, {"protocol"});
    if (!k || !k->is_string())
      throw InputError(path + ": key \"preparation.protocol\" missing or not a string (lattice, unjammed, jammed)");
    s.preparation = k->get<std::string>();
    s.preparation_stated = true;
  } else if (j.value("schema", "") == "grainflow.dem.summary") {
    s.preparation_stated = true;  // the DEM writes the key for prepared packings only: lattice (docs/dem.md)
  }
  if (const json* c = get(keys, "contact_law")) {
    if (c->is_string() && version <= 1) s.contact_law = c->get<std::string>();
    else if (!c->is_object())
      throw InputError(path + ": key \"contact_law\" = " + c->dump() + " is not an object {\"name\": ..., \"parameters\": {...}}");
    if (c->is_object()) {
      if (const json* n = find_any(*c, {"name", "kind", "law", "type"}); n && n->is_string()) s.contact_law = n->get<std::string>();
      if (s.contact_law.empty()) throw InputError(path + ": key \"contact_law.name\" missing or not a string");
      for (const auto& [k, v] : c->items())
        if (v.is_number()) s.contact_parameters[k] = v.get<double>();
      if (const json* p = find_any(*c, {"parameters"}); p && p->is_object())
        for (const auto& [k, v] : p->items())
          if (v.is_number()) s.contact_parameters[k] = v.get<double>();
    }
  }
  if (const json* p = get(keys, "contact_parameters"); p && p->is_object())
    for (const auto& [k, v] : p->items())
      if (v.is_number()) s.contact_parameters[k] = v.get<double>();
  if (const json* sd = get(keys, "seed"); sd && sd->is_number_integer()) s.seed = sd->get<long>();
  if (const json* v = get(keys, rf::kInitialStateKey)) {
    if (!v->is_string() || (v->get<std::string>() != "rest" && v->get<std::string>() != "steady"))
      throw InputError(path + ": key \"" + std::string(rf::kInitialStateKey) + "\" = " + v->dump() + " is not \"rest\" or \"steady\"");
    s.initial_state = v->get<std::string>();
  }
  if (const json* v = get(keys, rf::kReplicaKey)) {
    if (!v->is_string() || v->get<std::string>().empty())
      throw InputError(path + ": key \"" + std::string(rf::kReplicaKey) + "\" = " + v->dump() + " is not a non-empty string");
    s.replica_of = v->get<std::string>();
  }
  if (const json* v = get(keys, rf::kEnsembleSizeKey)) {
    if (!v->is_number_integer() || v->get<long>() < 1)
      throw InputError(path + ": key \"" + std::string(rf::kEnsembleSizeKey) + "\" = " + v->dump() + " is not an integer >= 1");
    s.ensemble_size = v->get<int>();
  }
  return s;
}

RunProtocol detect_protocol(const StressSeries& s, const RunSummary& summary, const std::string& where) {
  RunProtocol p;
  double g0 = s.gamma_dot.front();
  if (summary.initial_state == "steady" && std::isfinite(summary.shear_rate) &&
      std::abs(g0 - summary.shear_rate) > 1e-6 * std::abs(summary.shear_rate)) {
    // A branch from a steady state that switches at its first sample: the rate it was sheared
    // at before is the summary's.
    g0 = summary.shear_rate;
    p.shear_rate = g0;
    p.switch_index = 0;
    const double after = s.gamma_dot.front();
    for (std::size_t i = 0; i < s.size(); ++i)
      if (std::abs(s.gamma_dot[i] - after) > 1e-6 * std::abs(g0))
        throw InputError(where + ": gamma_dot changes more than once (row " + std::to_string(i + 2) + ")");
    if (std::abs(after) < 1e-6 * std::abs(g0)) p.kind = "cessation";
    else if (std::abs(after + g0) < 1e-6 * std::abs(g0)) p.kind = "reversal";
    else if (after / g0 > 0) p.kind = "rate_step", p.rate_factor = after / g0;
    else
      throw InputError(where + ": gamma_dot " + std::to_string(after) + " after a steady state at " + std::to_string(g0) +
                       " is neither a reversal, a cessation nor a rate step in the same direction");
    p.switch_time = std::isfinite(summary.switch_time) ? summary.switch_time : s.t.front();
    if (p.switch_time > s.t.front())
      throw InputError(where + ": the rate of the first row differs from shear_rate, but the switch_time " +
                       std::to_string(p.switch_time) + " is after it");
    if (!summary.protocol.empty() && !same_shear_history_kind(summary.protocol, p.kind))
      throw InputError(where + ": summary.json says protocol " + summary.protocol + " but gamma_dot shows a " + p.kind);
    if (p.kind == "rate_step" && std::isfinite(summary.rate_factor)) p.rate_factor = summary.rate_factor;
    return p;
  }
  p.shear_rate = g0;
  if (!(std::abs(g0) > 0)) throw InputError(where + ": the run starts at rest (gamma_dot = 0 in the first row)");
  if (std::isfinite(summary.shear_rate) && std::abs(std::abs(g0) - std::abs(summary.shear_rate)) > 1e-6 * std::abs(g0))
    throw InputError(where + ": summary.json shear_rate " + std::to_string(summary.shear_rate) +
                     " differs from the first gamma_dot in stress.csv " + std::to_string(g0));
  if (!summary.protocol.empty() && !is_shear_history_kind(summary.protocol))
    throw InputError(where + ": summary.json protocol '" + summary.protocol + "' is not a known protocol");
  p.switch_index = s.size();
  for (std::size_t i = 1; i < s.size(); ++i)
    if (std::abs(s.gamma_dot[i] - g0) > 1e-6 * std::abs(g0)) {
      p.switch_index = i;
      break;
    }
  if (p.switch_index == s.size()) {
    if (summary.protocol == "rotation") {
      // The rate stays, the direction turns: only the summary knows when and by how much.
      if (!std::isfinite(summary.switch_time))
        throw InputError(where + ": summary.json says protocol rotation but gives no protocol.switch_time");
      if (!std::isfinite(summary.rotation_angle))
        throw InputError(where + ": summary.json says protocol rotation but gives no protocol.rotation_angle");
      p.kind = "rotation";
      p.switch_time = summary.switch_time;
      p.rotation_angle = summary.rotation_angle;
      p.switch_index = 0;
      while (p.switch_index < s.size() && s.t[p.switch_index] <= p.switch_time) ++p.switch_index;
      if (p.switch_index == s.size())
        throw InputError(where + ": the rotation at t = " + std::to_string(p.switch_time) + " is after the last sample");
      return p;
    }
    p.kind = "steady";  // also a switching protocol whose switch lies beyond the last sample
    return p;
  }
  const double after = s.gamma_dot[p.switch_index];
  if (std::abs(after) < 1e-6 * std::abs(g0))
    p.kind = "cessation";
  else if (std::abs(after + g0) < 1e-6 * std::abs(g0))
    p.kind = "reversal";
  else if (after / g0 > 0) {
    p.kind = "rate_step";
    p.rate_factor = after / g0;
  } else
    throw InputError(where + ": gamma_dot changes from " + std::to_string(g0) + " to " + std::to_string(after) +
                     ", which is neither a reversal, a cessation nor a rate step in the same direction");
  for (std::size_t i = p.switch_index; i < s.size(); ++i)
    if (std::abs(s.gamma_dot[i] - after) > 1e-6 * std::abs(g0))
      throw InputError(where + ": gamma_dot changes more than once (row " + std::to_string(i + 2) + ")");
  // The switch lies between the last sample at the old rate and the first at the new one.
  p.switch_time = std::isfinite(summary.switch_time) ? summary.switch_time : s.t[p.switch_index - 1];
  if (!summary.protocol.empty() && !same_shear_history_kind(summary.protocol, p.kind))
    throw InputError(where + ": summary.json says protocol " + summary.protocol + " but gamma_dot shows a " + p.kind);
  if (p.kind == "rate_step" && std::isfinite(summary.rate_factor)) p.rate_factor = summary.rate_factor;
  // Samples at exactly the switch time with the old rate belong before the switch.
  while (p.switch_index < s.size() && s.t[p.switch_index] < p.switch_time) ++p.switch_index;
  return p;
}

DemRun read_dem_run(const std::string& dir, bool need_ages) {
  DemRun r;
  r.dir = dir;
  if (!std::filesystem::is_directory(dir)) throw InputError("run directory " + dir + " does not exist");
  r.summary = read_run_summary(dir + "/summary.json");
  r.stress = read_stress_csv(dir + "/stress.csv");
  if (need_ages) r.ages = read_ages_csv(dir + "/ages.csv");
  else if (std::filesystem::exists(dir + "/ages.csv")) r.ages = read_ages_csv(dir + "/ages.csv");
  r.protocol = detect_protocol(r.stress, r.summary, dir);
  r.stress.interval_weight = interval_weights(r.stress.t, r.protocol.switch_index);
  r.stress.ensemble_size = r.summary.ensemble_size;
  return r;
}

std::string DemRun::replica_key() const {
  std::ostringstream k;
  k.precision(12);
  k << "phi=" << summary.volume_fraction << "|" << protocol.kind << "|rate=" << protocol.shear_rate
    << "|switch=" << protocol.switch_time << "|angle=" << protocol.rotation_angle << "|factor=" << protocol.rate_factor
    << "|start=" << summary.initial_state;
  if (!summary.replica_of.empty()) return k.str() + "|replica_of=" + summary.replica_of;
  // Without a scene name: the preparation and the contact law must be stated and equal.
  if (!summary.preparation_stated || summary.contact_law.empty()) return "";
  k << "|preparation=" << summary.preparation << "|law=" << summary.contact_law;
  for (const auto& [name, v] : summary.contact_parameters) k << "|" << name << "=" << v;
  return k.str();
}

}  // namespace grainflow::calibration
