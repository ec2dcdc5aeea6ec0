// Synthetic data of the structured_zr law for the calibration tests: a dense coefficient law
// with rate-independent steady stress (times are strains at g = 1), known structure
// parameters, and series of stress, Z and fabric with Gaussian noise of known level.
#pragma once

#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <string>

#include "calibration/structure_fit.h"

namespace grainflow::calibration {

inline ParameterValues truth_material() {
  ParameterValues m("Material");
  // Dense law with rate-independent steady stress (times are strains at g = 1).
  const std::map<std::string, std::string> kv = {
      {"Coefficient law", "dense"}, {"kappa", "0.5"}, {"gamma_min", "1e-6"}, {"tau_f", "inf"},
      {"c1", "-2"}, {"n1", "1"}, {"c2", "1"}, {"n2", "0"}, {"c3", "-1"}, {"n3", "-1"}, {"c4", "0.05"},
      {"n4", "-1"}, {"fabric_rate", "15"}, {"fabric_amplitude", "0.2"}, {"network_build", "1.5"},
      {"network_break", "12"}, {"network_exponent", "1"}, {"network_rest", "0.6"}};
  for (const auto& [k, v] : kv) m.set(k, v);
  return m;
}

inline StructureRun synthetic(const constitutive::Model& model, const std::string& kind, double switch_time, double end,
                       double Z_ss, double noise_s, double noise_z, double noise_a, unsigned seed) {
  StructureRun r;
  r.label = kind;
  r.protocol.kind = kind;
  r.protocol.shear_rate = 1.0;
  r.protocol.switch_time = switch_time;
  r.protocol.t0 = 0;
  r.protocol.end_time = end;
  r.phi = 0.6;
  for (int k = 0; k <= int(end / 0.05 + 0.5); ++k) r.t.push_back(k * 0.05);
  r.switch_index = r.t.size();
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= switch_time - 1e-12) {
      r.switch_index = i;
      break;
    }
  const StructureSeries s = structure_series(model, r);
  // GRAINFLOW_TEST_SEED shifts the noise (coverage checks over realisations, as round_trip_test).
  const char* env = std::getenv("GRAINFLOW_TEST_SEED");
  std::mt19937 rng(seed + 1000 * (env ? unsigned(std::strtoul(env, nullptr, 10)) : 0u));
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    Vec6 sig = s.stress[i], a = s.fabric[i];
    for (int k = 0; k < 6; ++k) sig[k] += noise_s * n01(rng), a[k] += noise_a * n01(rng);
    r.stress.push_back(sig);
    r.fabric.push_back(a);
    r.Z.push_back(Z_ss * s.zeta[i] + noise_z * n01(rng));
  }
  return r;
}

}  // namespace grainflow::calibration
