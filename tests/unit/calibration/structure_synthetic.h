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
                       double Z_ss, double noise_s, double noise_z, double noise_a, unsigned seed,
                       double correlation = 0) {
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
  // correlation c > 0: AR(1) noise of unit variance from sample to sample, e_i = c e_{i-1} +
  // sqrt(1 - c^2) xi_i (statistical inefficiency (1 + c)/(1 - c)), like the DEM's; c = 0 draws
  // the same white noise as before.
  const double w = std::sqrt(1 - correlation * correlation);
  Vec6 es = Vec6::Zero(), ea = Vec6::Zero();
  double ez = 0;
  auto ar = [&](double& e, bool first) { return e = first ? n01(rng) : correlation * e + w * n01(rng); };
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    Vec6 sig = s.stress[i], a = s.fabric[i];
    for (int k = 0; k < 6; ++k) sig[k] += noise_s * ar(es[k], i == 0), a[k] += noise_a * ar(ea[k], i == 0);
    r.stress.push_back(sig);
    r.fabric.push_back(a);
    r.Z.push_back(Z_ss * s.zeta[i] + noise_z * ar(ez, i == 0));
  }
  return r;
}

}  // namespace grainflow::calibration
