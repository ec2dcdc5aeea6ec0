// Shared set-up of the structured_zr tests: a dense coefficient law with rate-independent
// steady stress (tau_p = kappa/g, c1 ~ g, c2 ~ 1, c3, c4 ~ 1/g) and synthetic structure
// parameters, and the diagnostics the reversal tests read (pressure, fabric angle).
#pragma once

#include <cmath>
#include <map>
#include <string>

#include "constitutive/structure/structured_zr.h"
#include "helpers.h"

namespace grainflow::testing {

inline std::map<std::string, std::string> dense_keys() {
  return {{"Coefficient law", "dense"}, {"kappa", "0.5"}, {"gamma_min", "1e-6"}, {"tau_f", "inf"},
          {"c1", "-2"}, {"n1", "1"}, {"c2", "1"}, {"n2", "0"}, {"c3", "-1"}, {"n3", "-1"},
          {"c4", "0.05"}, {"n4", "-1"}};
}

inline std::map<std::string, std::string> structure_keys() {
  return {{"fabric_rate", "20"}, {"fabric_amplitude", "0.2"}, {"network_build", "2"},
          {"network_break", "20"}, {"network_exponent", "1"}, {"network_rest", "1"}};
}

inline std::unique_ptr<Model> structured(std::map<std::string, std::string> extra = {}) {
  auto kv = dense_keys();
  for (const auto& [k, v] : structure_keys()) kv[k] = v;
  for (const auto& [k, v] : extra) kv[k] = v;
  kv["Model"] = "structured_zr";
  return create_model(material(kv));
}

/// structured_zr on the constant coefficient law with c4 = 0.3 (the jump tests: sigma moves
/// by exactly v c4 (D+ - D-)), plus `extra` keys.
inline std::unique_ptr<Model> structured_constant_c4(std::map<std::string, std::string> extra = {}) {
  auto kv = structure_keys();
  kv["Model"] = "structured_zr";
  kv["Coefficient law"] = "constant";
  kv["c4"] = "0.3";
  for (const auto& [k, v] : extra) kv[k] = v;
  return create_model(material(kv));
}

inline std::unique_ptr<Model> zr_dense(std::map<std::string, std::string> extra = {}) {
  auto kv = dense_keys();
  for (const auto& [k, v] : extra) kv[k] = v;
  kv["Model"] = "zhang_rauenzahn";
  return create_model(material(kv));
}

inline double pressure(const Mat3& s) { return -s.trace() / 3.0; }

inline Mat3 fabric(const State& y) { return from_voigt(y.segment<6>(StructuredZR::kFabric)); }

/// Angle in degrees of the major principal axis of the fabric deviator in the shear plane,
/// in (-90, 90]: about -45 for contacts along the compression axis of u_x = g y with g > 0.
inline double fabric_angle_deg(const State& y) {
  const Mat3 a = fabric(y);
  return 0.5 * std::atan2(2 * a(0, 1), a(0, 0) - a(1, 1)) * 180.0 / M_PI;
}

}  // namespace grainflow::testing
