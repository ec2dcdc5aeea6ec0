#include "calibration/dem_run.h"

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
  s.contact.resize(t.rows());
  s.kinetic.resize(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (int i = 0; i < 6; ++i) {
      s.contact[r][i] = (*sc[i])[r];
      s.kinetic[r][i] = (*kc[i])[r];
    }
    if (r > 0 && !(s.t[r] >= s.t[r - 1]))
      throw InputError(path + ": time column t is not non-decreasing at row " + std::to_string(r + 2));
  }
  return s;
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
  const auto keys = canonical_keys(j, version, path, "", &rf::summary_key);
  for (const auto& k : rf::summary_required_keys())
    if (!get(keys, k)) throw InputError(path + ": missing key \"" + k + "\"");
  s.shear_rate = json_real(*get(keys, "shear_rate"));
  s.volume_fraction = json_real(*get(keys, "volume_fraction"));
  if (!std::isfinite(s.shear_rate) || !std::isfinite(s.volume_fraction))
    throw InputError(path + ": shear_rate and volume_fraction must be numbers");
  if (const json* p = get(keys, "protocol")) {
    if (p->is_string()) s.protocol = p->get<std::string>();
    if (p->is_object()) {
      const auto pk = canonical_keys(*p, version, path, "protocol.", &rf::protocol_key);
      if (const json* k = get(pk, "kind"); k && k->is_string()) s.protocol = k->get<std::string>();
      if (const json* t = get(pk, "switch_time")) s.switch_time = json_real(*t);
      if (const json* a = get(pk, "rotation_angle")) s.rotation_angle = json_real(*a);
      if (const json* f = get(pk, "rate_factor")) s.rate_factor = json_real(*f);
    }
  }
  if (const json* t = get(keys, "switch_time")) s.switch_time = json_real(*t);
  if (const json* p = get(keys, "preparation"); p && p->is_object())
    if (const json* k = find_any(*p, {"protocol"}); k && k->is_string()) s.preparation = k->get<std::string>();
  if (const json* c = get(keys, "contact_law")) {
    if (c->is_string()) s.contact_law = c->get<std::string>();
    if (c->is_object()) {
      if (const json* n = find_any(*c, {"name", "kind", "law", "type"}); n && n->is_string()) s.contact_law = n->get<std::string>();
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
  return s;
}

RunProtocol detect_protocol(const StressSeries& s, const RunSummary& summary, const std::string& where) {
  RunProtocol p;
  const double g0 = s.gamma_dot.front();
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
  return r;
}

}  // namespace grainflow::calibration
