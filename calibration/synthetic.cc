#include "calibration/synthetic.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "calibration/dem_run.h"
#include "calibration/model_series.h"
#include "common/io.h"
#include "common/run_format.h"
#include "common/shear_history.h"

namespace grainflow::calibration {

void write_synthetic_run(const std::string& dir, const constitutive::Model& model, const SyntheticRun& spec) {
  make_directories(dir);
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> t = spec.times;
  if (t.empty()) {
    const long count = long(std::floor((spec.end_time - spec.start_time) / spec.dt + 1e-9)) + 1;
    for (long i = 0; i < count; ++i) t.push_back(spec.start_time + double(i) * spec.dt);
  }
  const long n = long(t.size());
  std::size_t switch_index = n;
  for (long i = 0; i < n; ++i)
    if (spec.protocol != "steady" && switch_index == std::size_t(n) && t[i] > spec.switch_time + 1e-9 * spec.dt) switch_index = i;
  ProtocolSpec p;
  p.kind = spec.protocol;
  p.shear_rate = spec.gamma_dot;
  p.switch_time = spec.protocol == "steady" ? INFINITY : spec.switch_time;
  p.t0 = t.front();
  p.end_time = t.back();
  p.steady_start = spec.initial_state == "steady";
  start_before_switch(p);
  p.rotation_angle = spec.rotation_angle;
  p.rate_factor = spec.rate_factor;
  const auto sigma = model_series(model, p, spec.phi, t, switch_index);
  // The history's own gamma_dot column: the rate along the current direction (a rotation
  // keeps it; the direction is in summary.json).
  const ShearHistory history = point_history(p);
  {
    std::vector<std::string> columns = run_format::stress_required_columns();
    columns.push_back("p");
    CsvWriter csv(dir + "/" + run_format::kStressFile, columns, 15);
    for (long i = 0; i < n; ++i) {
      const double g = std::size_t(i) < switch_index ? spec.gamma_dot : shear_rate_at(history, history.end_time);
      Vec6 k = spec.kinetic_fraction * sigma[i];
      Vec6 c = sigma[i] - k;
      for (int j = 0; j < 6; ++j) c[j] += spec.noise * normal(rng);
      const double Z = 4.5 + 0.05 * normal(rng);
      csv.row({t[i], g, c[0], c[1], c[2], c[3], c[4], c[5], k[0], k[1], k[2], k[3], k[4], k[5], Z,
               -(c[0] + c[1] + c[2] + k[0] + k[1] + k[2]) / 3});
    }
    csv.close();
  }
  if (spec.ages) {
    // Live-contact ages: expected counts of a two-exponential mixture, Poisson sampled;
    // ended lifetimes the same shape with independent counts.
    const auto& ac = run_format::ages_columns();
    CsvWriter csv(dir + "/" + run_format::kAgesFile, {ac[0], ac[1], ac[2], ac[3]}, 15);
    for (int b = 0; b < spec.bins; ++b) {
      const double lo = b * spec.bin_width, hi = (b + 1) * spec.bin_width;
      auto mass = [&](double tau) { return std::exp(-lo / tau) - std::exp(-hi / tau); };
      const double mu = spec.contacts * (spec.head_fraction * mass(spec.tau_head) + (1 - spec.head_fraction) * mass(spec.tau_p));
      std::poisson_distribution<long> pl(std::max(mu, 1e-300)), pe(std::max(mu, 1e-300));
      csv.row({lo, hi, double(mu > 0 ? pl(rng) : 0), double(mu > 0 ? pe(rng) : 0)});
    }
    csv.close();
  }
  nlohmann::json j;
  j[run_format::kVersionKey] = run_format::kVersion;
  j["shear_rate"] = spec.gamma_dot;
  j["volume_fraction"] = spec.phi;
  j["protocol"] = {{"kind", spec.protocol}, {"switch_time", spec.protocol == "steady" ? nlohmann::json(nullptr) : nlohmann::json(spec.switch_time)}};
  if (spec.protocol == "rotation") j["protocol"]["rotation_angle"] = spec.rotation_angle;
  if (spec.protocol == "rate_step") j["protocol"]["rate_factor"] = spec.rate_factor;
  nlohmann::json cl = {{"name", spec.contact_law}};
  for (const auto& [k, v] : spec.contact_parameters) cl[k] = v;
  j["contact_law"] = cl;
  j["seed"] = spec.seed;
  j["synthetic"] = true;
  if (!spec.preparation.empty()) j["preparation"] = {{"protocol", spec.preparation}};
  if (spec.initial_state != "rest") j[run_format::kInitialStateKey] = spec.initial_state;
  if (!spec.replica_of.empty()) j[run_format::kReplicaKey] = spec.replica_of;
  if (spec.ensemble_size > 1) j[run_format::kEnsembleSizeKey] = spec.ensemble_size;
  write_file_atomic(dir + "/" + run_format::kSummaryFile, j.dump(2) + "\n");
}

}  // namespace grainflow::calibration
