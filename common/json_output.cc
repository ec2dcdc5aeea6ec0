#include "common/json_output.h"

#include <cmath>
#include <limits>

namespace grainflow {

nlohmann::json json_number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

void put_number(nlohmann::json& obj, const std::string& key, double v) {
  obj[key] = json_number(v);
  if (std::isinf(v)) obj[key + "_nonfinite"] = v > 0 ? "+inf" : "-inf";
}

double read_json_number(const nlohmann::json& obj, const std::string& key) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!obj.is_object() || !obj.contains(key)) return NAN;
  const auto& v = obj.at(key);
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "inf" || s == "+inf") return inf;
    if (s == "-inf") return -inf;
    return NAN;
  }
  const auto note = obj.find(key + "_nonfinite");
  if (v.is_null() && note != obj.end() && note->is_string()) {
    if (*note == "+inf") return inf;
    if (*note == "-inf") return -inf;
  }
  return NAN;
}

bool json_all_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_array() || j.is_object()) {
    for (const auto& e : j)
      if (!json_all_finite(e)) return false;
  }
  return true;
}

}  // namespace grainflow
