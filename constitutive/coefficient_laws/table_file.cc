#include "constitutive/coefficient_laws/table_file.h"

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/io.h"
#include "common/json_output.h"
#include "common/parameters.h"

namespace grainflow::constitutive {
namespace {

using json = nlohmann::json;

// JSON has no infinity: non-finite values are null, +-inf with a "<key>_nonfinite" note
// (common/json_output.h, docs/reliability.md); "inf" strings of older files are still read.
json number(double v) { return json_number(v); }

json estimate(const Estimate& e) {
  json o = {{"kind", e.kind}};
  put_number(o, "value", e.value);
  put_number(o, "sigma", e.sigma);
  return o;
}

double read_number(const json& j, const std::string& where) {
  if (j.is_number()) return j.get<double>();
  if (j.is_null()) return NAN;
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw InputError(where + ": expected a number (or \"inf\"), got " + j.dump());
}

const json& member(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(where + ": missing key \"" + key + "\"");
  return j.at(key);
}

double required(const json& j, const std::string& key, const std::string& where) {
  const double v = read_number(member(j, key, where), where + "/" + key);
  if (std::isnan(v)) throw InputError(where + "/" + key + ": value is null");
  return v;
}

double optional(const json& j, const std::string& key, const std::string& where, double fallback = NAN) {
  return j.is_object() && j.contains(key) ? read_number(j.at(key), where + "/" + key) : fallback;
}

Estimate read_estimate(const json& j, const std::string& key, const std::string& where, bool needed) {
  Estimate e;
  if (!j.contains(key)) {
    if (needed) throw InputError(where + ": missing key \"" + key + "\"");
    return e;
  }
  const json& v = j.at(key);
  const std::string w = where + "/" + key;
  if (v.is_object()) {
    e.value = read_number(member(v, "value", w), w + "/value");
    if (std::isnan(e.value)) e.value = read_json_number(v, "value");  // null with a note: +-inf
    e.sigma = optional(v, "sigma", w);
    if (v.contains("kind")) e.kind = v.at("kind").get<std::string>();
  } else {
    e.value = read_number(v, w);
  }
  if (needed && std::isnan(e.value)) throw InputError(w + ": value is null");
  return e;
}

}  // namespace

std::string parameters_to_json(const ParametersFile& p) {
  json j;
  j["schema"] = kParametersSchema;
  j["version"] = p.version;
  j["fit_mode"] = p.fit_mode;
  j["stress"] = p.stress;
  j["gamma_min"] = number(p.gamma_min);
  json points = json::array();
  for (const auto& q : p.points) {
    json o;
    o["phi"] = number(q.phi);
    o["gamma_dot"] = number(q.gamma_dot);
    o["tau_p"] = estimate(q.tau_p);
    o["tau_p_ended"] = estimate(q.tau_p_ended);
    o["tau_f"] = estimate(q.tau_f);
    put_number(o, "tau_f_model", q.tau_f_model);
    o["tau_f_model_note"] = q.tau_f_model_note;
    for (int i = 0; i < 4; ++i) o["c" + std::to_string(i + 1)] = estimate(q.c[i]);
    o["runs"] = q.runs;
    o["sources"] = q.sources;
    points.push_back(o);
  }
  j["points"] = points;
  json laws = json::array();
  for (const auto& l : p.laws) {
    laws.push_back({{"quantity", l.quantity},
                    {"phi", number(l.phi)},
                    {"form", "sign * prefactor * gamma_eq^exponent"},
                    {"sign", l.sign},
                    {"prefactor", number(l.prefactor)},
                    {"exponent", number(l.exponent)},
                    {"sigma_ln_prefactor", number(l.sigma_ln_prefactor)},
                    {"sigma_exponent", number(l.sigma_exponent)},
                    {"cov_ln_prefactor_exponent", number(l.cov_ln_prefactor_exponent)},
                    {"gamma_range", {number(l.gamma_lo), number(l.gamma_hi)}},
                    {"chi2_per_dof", number(l.chi2_per_dof)},
                    {"points", l.points}});
  }
  j["laws"] = laws;
  j["provenance"] = p.provenance;
  if (!p.interpolation_checks.empty()) {
    json checks = json::array();
    for (const auto& c : p.interpolation_checks)
      checks.push_back({{"kind", c.kind},
                        {"phi", number(c.phi)},
                        {"gamma_dot", number(c.gamma_dot)},
                        {"z_sxy", number(c.z_sxy)},
                        {"z_p", number(c.z_p)},
                        {"rel_sxy", number(c.rel_sxy)},
                        {"rel_p", number(c.rel_p)}});
    j["interpolation_checks"] = checks;
  }
  return j.dump(2) + "\n";
}

void write_parameters_file(const std::string& path, const ParametersFile& p) {
  write_file_atomic(path, parameters_to_json(p));
}

namespace {

ParametersFile parse_parameters(const std::string& text, const std::string& where) {
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    throw InputError(where + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("schema") || j.at("schema") != kParametersSchema)
    throw InputError(where + ": not a grainflow parameters file (\"schema\" must be \"" +
                     std::string(kParametersSchema) + "\")");
  ParametersFile p;
  if (!j.contains("version") || !j.at("version").is_number_integer())
    throw InputError(where + ": missing integer \"version\"");
  p.version = j.at("version").get<int>();
  if (p.version != kParametersVersion)
    throw InputError(where + ": schema version " + std::to_string(p.version) + " is not supported (this build reads version " +
                     std::to_string(kParametersVersion) + ")");
  if (j.contains("fit_mode")) p.fit_mode = j.at("fit_mode").get<std::string>();
  if (j.contains("stress")) p.stress = j.at("stress").get<std::string>();
  p.gamma_min = optional(j, "gamma_min", where);
  const json& points = member(j, "points", where);
  if (!points.is_array() || points.empty()) throw InputError(where + ": \"points\" must be a non-empty array");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const json& o = points[i];
    const std::string w = where + ": points[" + std::to_string(i) + "]";
    CalibrationPoint q;
    q.phi = required(o, "phi", w);
    q.gamma_dot = required(o, "gamma_dot", w);
    if (!(q.gamma_dot > 0)) throw InputError(w + "/gamma_dot must be positive");
    q.tau_p = read_estimate(o, "tau_p", w, true);
    if (!(q.tau_p.value > 0)) throw InputError(w + "/tau_p must be positive");
    q.tau_p_ended = read_estimate(o, "tau_p_ended", w, false);
    q.tau_f = read_estimate(o, "tau_f", w, false);
    q.tau_f_model = o.contains("tau_f_model") ? read_number(o.at("tau_f_model"), w + "/tau_f_model") : q.tau_f.value;
    if (std::isnan(q.tau_f_model)) q.tau_f_model = INFINITY;
    if (!(q.tau_f_model > 0)) throw InputError(w + "/tau_f_model must be positive (or \"inf\")");
    if (o.contains("tau_f_model_note")) q.tau_f_model_note = o.at("tau_f_model_note").get<std::string>();
    for (int k = 0; k < 4; ++k) q.c[k] = read_estimate(o, "c" + std::to_string(k + 1), w, true);
    if (o.contains("runs")) q.runs = o.at("runs").get<int>();
    if (o.contains("sources")) q.sources = o.at("sources").get<std::vector<std::string>>();
    p.points.push_back(q);
  }
  if (j.contains("laws"))
    for (std::size_t i = 0; i < j.at("laws").size(); ++i) {
      const json& o = j.at("laws")[i];
      const std::string w = where + ": laws[" + std::to_string(i) + "]";
      PowerLaw l;
      l.quantity = member(o, "quantity", w).get<std::string>();
      l.phi = optional(o, "phi", w);
      l.sign = optional(o, "sign", w, 1.0);
      l.prefactor = required(o, "prefactor", w);
      l.exponent = required(o, "exponent", w);
      l.sigma_ln_prefactor = optional(o, "sigma_ln_prefactor", w);
      l.sigma_exponent = optional(o, "sigma_exponent", w);
      l.cov_ln_prefactor_exponent = optional(o, "cov_ln_prefactor_exponent", w);
      if (o.contains("gamma_range") && o.at("gamma_range").size() == 2) {
        l.gamma_lo = read_number(o.at("gamma_range")[0], w + "/gamma_range");
        l.gamma_hi = read_number(o.at("gamma_range")[1], w + "/gamma_range");
      }
      l.chi2_per_dof = optional(o, "chi2_per_dof", w);
      if (o.contains("points")) l.points = o.at("points").get<int>();
      p.laws.push_back(l);
    }
  if (j.contains("interpolation_checks"))
    for (std::size_t i = 0; i < j.at("interpolation_checks").size(); ++i) {
      const json& o = j.at("interpolation_checks")[i];
      const std::string w = where + ": interpolation_checks[" + std::to_string(i) + "]";
      InterpolationCheck c;
      c.kind = member(o, "kind", w).get<std::string>();
      c.phi = required(o, "phi", w);
      c.gamma_dot = required(o, "gamma_dot", w);
      c.z_sxy = optional(o, "z_sxy", w), c.z_p = optional(o, "z_p", w);
      c.rel_sxy = optional(o, "rel_sxy", w), c.rel_p = optional(o, "rel_p", w);
      p.interpolation_checks.push_back(c);
    }
  if (j.contains("provenance") && j.at("provenance").is_object())
    for (const auto& [k, v] : j.at("provenance").items()) p.provenance[k] = v.is_string() ? v.get<std::string>() : v.dump();
  if (std::isnan(p.gamma_min)) {
    p.gamma_min = INFINITY;
    for (const auto& q : p.points) p.gamma_min = std::min(p.gamma_min, q.gamma_dot);
  }
  if (!(p.gamma_min > 0)) throw InputError(where + ": gamma_min must be positive");
  return p;
}

}  // namespace

ParametersFile parameters_from_json(const std::string& text, const std::string& where) {
  try {
    return parse_parameters(text, where);
  } catch (const json::exception& e) {
    throw InputError(where + ": malformed parameters file (" + std::string(e.what()) + ")");
  }
}

ParametersFile read_parameters_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read parameters file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parameters_from_json(ss.str(), path);
}

}  // namespace grainflow::constitutive
