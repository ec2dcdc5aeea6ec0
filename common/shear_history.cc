#include "common/shear_history.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace grainflow {

namespace {

// Shortest text that reads back as v (defaults print as written: 0.1, not 0.10000000000000001).
std::string num(double v) {
  for (int digits : {6, 15, 17}) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    if (std::strtod(s.str().c_str(), nullptr) == v || digits == 17) return s.str();
  }
  return "";
}

bool offers(const ShearHistoryKeys& k, const std::string& kind) {
  for (const auto& n : k.kinds)
    if (n == kind) return true;
  return false;
}

std::string joined(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

}  // namespace

const std::vector<std::string>& shear_history_kinds() {
  static const std::vector<std::string> k = {"startup",   "steady",    "reversal",    "cessation",
                                             "rate_step", "rotation", "oscillatory", "file"};
  return k;
}

bool is_shear_history_kind(const std::string& kind) {
  for (const auto& k : shear_history_kinds())
    if (k == kind) return true;
  return false;
}

bool same_shear_history_kind(const std::string& a, const std::string& b) {
  auto constant = [](const std::string& k) { return k == "startup" || k == "steady"; };
  return a == b || (constant(a) && constant(b));
}

bool has_switch(const ShearHistory& h) {
  return h.kind == "reversal" || h.kind == "cessation" || h.kind == "rate_step" || h.kind == "rotation";
}

double switch_time_of(const ShearHistory& h) { return has_switch(h) ? h.switch_time : -1.0; }

double shear_rate_at(const ShearHistory& h, double t) {
  const double g = h.shear_rate;
  const bool after = t >= h.switch_time;
  if (h.kind == "startup" || h.kind == "steady" || h.kind == "rotation") return g;
  if (h.kind == "reversal") return after ? -g : g;
  if (h.kind == "cessation") return after ? 0.0 : g;
  if (h.kind == "rate_step") return after ? h.rate_factor * g : g;
  if (h.kind == "oscillatory") return h.amplitude * std::sin(2 * M_PI * h.frequency * t);
  if (h.kind == "file") throw InputError("protocol file: the rate comes from the History file table, not from the keys");
  throw InputError("unknown protocol '" + h.kind + "' (" + joined(shear_history_kinds(), "|") + ")");
}

double shear_rate_before(const ShearHistory& h, double t) {
  if (has_switch(h) && t == h.switch_time) return h.shear_rate;
  return shear_rate_at(h, t);
}

double shear_rate_derivative(const ShearHistory& h, double t) {
  if (h.kind != "oscillatory") return 0.0;
  const double w = 2 * M_PI * h.frequency;
  return h.amplitude * w * std::cos(w * t);
}

double shear_angle_at(const ShearHistory& h, double t) {
  if (h.kind != "rotation" || t < h.switch_time) return 0.0;
  return h.rotation_angle * M_PI / 180.0;
}

double shear_angle_before(const ShearHistory& h, double t) {
  if (h.kind == "rotation" && t == h.switch_time) return 0.0;
  return shear_angle_at(h, t);
}

void direction_of(double degrees, double& c, double& s) {
  const double quarter = degrees / 90.0;
  if (quarter == std::round(quarter)) {
    // Exact at multiples of 90 degrees (cos(pi) is -1 in floating point, but sin(pi) is not 0).
    const long q = ((long(std::round(quarter)) % 4) + 4) % 4;
    const double cs[4] = {1, 0, -1, 0}, sn[4] = {0, 1, 0, -1};
    c = cs[q];
    s = sn[q];
    return;
  }
  const double r = degrees * M_PI / 180.0;
  c = std::cos(r);
  s = std::sin(r);
}

void check_shear_history(const ShearHistory& h, const std::string& section) {
  if (!is_shear_history_kind(h.kind))
    throw InputError(section + "/Protocol = '" + h.kind + "' is not one of " + joined(shear_history_kinds(), "|"));
  if (!(h.end_time > 0)) throw InputError(section + "/End time must be positive");
  if (!std::isfinite(h.shear_rate)) throw InputError(section + "/Shear rate must be finite");
  if (has_switch(h) && !(h.switch_time > 0 && h.switch_time < h.end_time))
    throw InputError(section + "/Switch time = " + num(h.switch_time) + " must lie inside (0, End time = " +
                     num(h.end_time) + ") for " + h.kind);
  if (h.kind == "rate_step" && !(h.rate_factor >= 0 && std::isfinite(h.rate_factor)))
    throw InputError(section + "/Rate factor = " + num(h.rate_factor) +
                     " must be finite and >= 0 (a rate step keeps the direction; a sign change is Protocol = reversal "
                     "or rotation)");
  if (h.kind == "rotation" && !(std::isfinite(h.rotation_angle) && std::abs(h.rotation_angle) <= 360))
    throw InputError(section + "/Rotation angle = " + num(h.rotation_angle) + " must be in [-360, 360] degrees");
  if (h.kind == "file" && trim(h.history_file).empty())
    throw InputError(section + "/History file must name a file for Protocol = file");
}

std::vector<ParameterSpec> shear_history_parameters(const ShearHistoryKeys& k) {
  using K = PatternKind;
  const auto& d = k.defaults;
  std::string doc = k.protocol_doc;
  if (doc.empty()) doc = "shear history (docs/layout.md): " + joined(k.kinds, " | ");
  std::vector<ParameterSpec> out = {
      {"Protocol", d.kind, K::Selection, 0, 0, joined(k.kinds, "|"), doc},
      {k.rate_key, num(d.shear_rate), K::Double, -1e300, 1e300, "", k.rate_doc},
      {"Switch time", num(d.switch_time), K::Double, 0, 1e300, "", k.switch_doc},
      {"End time", num(d.end_time), K::Double, k.end_time_lower, 1e300, "", "end of the run [time]"}};
  if (offers(k, "oscillatory")) {
    out.push_back({"Amplitude", num(d.amplitude), K::Double, -1e300, 1e300, "",
                   "oscillatory: gamma_dot = Amplitude sin(2 pi Frequency t) [1/time]"});
    out.push_back({"Frequency", num(d.frequency), K::Double, 0, 1e300, "", "oscillatory frequency [1/time]"});
  }
  if (offers(k, "rotation"))
    out.push_back({"Rotation angle", num(d.rotation_angle), K::Double, -360, 360, "",
                   "rotation: the shear direction turns by this angle in the flow-vorticity plane at Switch time, "
                   "u = gamma_dot y (cos theta e_x + sin theta e_z); 180 is the reversal [degrees]"});
  if (offers(k, "rate_step"))
    out.push_back({"Rate factor", num(d.rate_factor), K::Double, 0, 1e300, "",
                   "rate_step: gamma_dot = Rate factor * Shear rate from Switch time, same direction (> 1 up, < 1 down) [-]"});
  if (offers(k, "file")) out.push_back({"History file", d.history_file, K::Text, 0, 0, "", k.file_doc});
  return out;
}

ShearHistory parse_shear_history(const ParameterValues& v, const ShearHistoryKeys& k) {
  ShearHistory h = k.defaults;
  h.kind = trim(v.text("Protocol"));
  if (!offers(k, h.kind))
    throw InputError(k.section + "/Protocol = '" + h.kind + "' is not one of " + joined(k.kinds, "|"));
  h.shear_rate = v.real(k.rate_key);
  h.switch_time = v.real("Switch time");
  h.end_time = v.real("End time");
  if (v.has("Amplitude")) h.amplitude = v.real("Amplitude");
  if (v.has("Frequency")) h.frequency = v.real("Frequency");
  if (v.has("Rotation angle")) h.rotation_angle = v.real("Rotation angle");
  if (v.has("Rate factor")) h.rate_factor = v.real("Rate factor");
  if (v.has("History file")) h.history_file = trim(v.text("History file"));
  return h;
}

ParameterValues shear_history_values(const ShearHistory& h, const ShearHistoryKeys& k) {
  ParameterValues v(k.section);
  v.set("Protocol", h.kind);
  v.set(k.rate_key, num(h.shear_rate));
  v.set("Switch time", num(h.switch_time));
  v.set("End time", num(h.end_time));
  if (offers(k, "oscillatory")) v.set("Amplitude", num(h.amplitude)), v.set("Frequency", num(h.frequency));
  if (offers(k, "rotation")) v.set("Rotation angle", num(h.rotation_angle));
  if (offers(k, "rate_step")) v.set("Rate factor", num(h.rate_factor));
  if (offers(k, "file")) v.set("History file", h.history_file);
  return v;
}

}  // namespace grainflow
