#include "dem/lammps/run_folder.h"

#include <algorithm>
#include <cmath>

#include "common/io.h"
#include "common/json_output.h"
#include "common/run_format.h"
#include "dem/measure/block_average.h"
#include "dem/measure/dimensionless.h"
#include "dem/scene.h"

namespace grainflow::dem::lammps {

namespace {
using nlohmann::json;

// JSON has no NaN or infinity: the standard form of common/json_output.h.
json number(double v) { return json_number(v); }

std::size_t index_of(const std::vector<std::string>& cols, const std::string& name) {
  const auto it = std::find(cols.begin(), cols.end(), name);
  if (it == cols.end()) throw InputError("run folder: no stress column '" + name + "'");
  return std::size_t(it - cols.begin());
}
}  // namespace

std::vector<std::string> stress_columns(const RunConfig& r) {
  return run_format::stress_columns(wants(r, "pressure"), wants(r, "fabric"), false, false);
}

std::array<double, 2> fabric_invariants(const double A[6]) {
  const double tr = (A[0] + A[1] + A[2]) / 3;
  const double dev = std::sqrt((A[0] - tr) * (A[0] - tr) + (A[1] - tr) * (A[1] - tr) + (A[2] - tr) * (A[2] - tr) +
                               2 * (A[3] * A[3] + A[4] * A[4] + A[5] * A[5]));
  return {dev, 0.5 * std::atan2(2 * A[3], A[0] - A[1]) * 180.0 / M_PI};
}

std::pair<double, double> steady_window(const SceneConfig& s, double ts) {
  const double t_end = ts > 0 && ts < s.shear.end_time ? ts : s.shear.end_time;
  const double t1 = s.run.average_end >= 0 ? s.run.average_end : t_end;
  const double t0 = s.run.average_start >= 0 ? s.run.average_start : 0.5 * t_end;
  if (!(t1 > t0))
    throw InputError("Run/Average start and Run/Average end: the steady window [" + std::to_string(t0) + ", " +
                     std::to_string(t1) + "] is empty");
  return {t0, t1};
}

std::string summary_json(const RunRecord& rec) {
  const auto& sc = rec.scene;
  const auto& cols = rec.columns;
  json j;
  j["schema"] = "grainflow.dem.summary";
  j["version"] = 1;
  j[run_format::kVersionKey] = run_format::kVersion;
  j["shear_rate"] = sc.shear.shear_rate;
  j["volume_fraction"] = sc.particles.volume_fraction;
  j["seed"] = sc.run.seed;
  json prot = {{"kind", sc.shear.protocol}, {"end_time", sc.shear.end_time}};
  if (rec.switch_time >= 0) prot["switch_time"] = rec.switch_time;
  j["protocol"] = prot;
  json params = json::object();
  for (const auto& [k, v] : rec.law_parameters) params[k] = number(v);
  j["contact_law"] = {{"name", rec.law_name}, {"parameters", params}};
  const double a = sc.particles.radius, m = sc.particles.mass, d = 2 * a;
  const double rho = m / (4.0 / 3.0 * M_PI * a * a * a);
  j["particles"] = {{"number", sc.particles.number}, {"radius", a}, {"mass", m},
                    {"polydispersity", sc.particles.polydispersity}, {"density", rho}};
  j["box"] = {rec.box[0], rec.box[1], rec.box[2]};
  j["time_step"] = rec.time_step;
  j["contact_time"] = rec.contact_time;
  j["tau_f"] = number(rec.tau_f);
  j["statistics"] = sc.run.statistics;

  // Steady averages over the window, 10 blocks (dem/measure/block_average.h).
  const double t0 = rec.average_start, t1 = rec.average_end;
  std::vector<std::vector<double>> series(cols.size());
  for (const auto& r : rec.rows)
    if (r[0] >= t0 - 1e-12 && r[0] <= t1 + 1e-12)
      for (std::size_t c = 0; c < cols.size(); ++c) series[c].push_back(r[c]);
  json mean = json::object(), se = json::object();
  std::map<std::string, double> mv;
  int blocks = 0;
  auto put = [&](const std::string& name, const std::vector<double>& x) {
    const auto b = block_average(x);
    mean[name] = number(b.mean);
    se[name] = number(b.stderr_);
    mv[name] = b.mean;
    blocks = b.blocks;
  };
  for (std::size_t c = 1; c < cols.size(); ++c) put(cols[c], series[c]);
  for (const auto& cpt : run_format::voigt_suffixes()) {
    const auto is = index_of(cols, "s" + cpt), ik = index_of(cols, "k" + cpt);
    std::vector<double> tot(series[0].size());
    for (std::size_t r = 0; r < tot.size(); ++r) tot[r] = series[is][r] + series[ik][r];
    put("t" + cpt, tot);
  }
  j["steady"] = {{"window", {t0, t1}}, {"samples", series[0].size()}, {"blocks", blocks}, {"mean", mean},
                 {"stderr", se}, {"note", "t* = contact + kinetic (total) stress"}};

  // Dimensionless groups (docs/model.md section 3) from the steady total stress.
  const double p = -(mv["txx"] + mv["tyy"] + mv["tzz"]) / 3;
  j["dimensionless"] = dimensionless_groups(
      {std::abs(sc.shear.shear_rate), sc.contact.normal_stiffness, m, rho, d, mv["txy"], mv["tyy"], p, rec.tau_f});
  if (!rec.live_ages.edges().empty()) j["contacts_ended_in_window"] = rec.lifetimes.total();
  if (!rec.preparation.is_null()) j["preparation"] = rec.preparation;
  if (rec.initial_state != "rest") j[run_format::kInitialStateKey] = rec.initial_state;
  if (!rec.replica_of.empty()) j[run_format::kReplicaKey] = rec.replica_of;
  j["performance"] = rec.performance;
  return j.dump(2) + "\n";
}

void write_run_folder(const RunRecord& rec, const std::string& dir) {
  make_directories(dir);
  {
    CsvWriter csv(dir + "/" + run_format::kStressFile, rec.columns, 15);
    for (const auto& r : rec.rows) csv.row(r);
    csv.close();
  }
  if (!rec.live_ages.edges().empty()) {
    const auto& live = rec.live_ages;
    const auto& ended = rec.lifetimes;
    CsvWriter csv(dir + "/" + run_format::kAgesFile, run_format::ages_columns(), 15);
    const auto& e = live.edges();
    const double nl = live.total(), ne = ended.total();
    csv.allow_infinite("age_hi");  // the overflow bin [a_max, inf)
    for (std::size_t b = 0; b < e.size(); ++b) {
      const double lo = e[b], hi = b + 1 < e.size() ? e[b + 1] : INFINITY;
      const double w = hi - lo;
      const double cl = live.counts()[b], ce = ended.counts()[b];
      csv.row({lo, hi, cl, ce, nl > 0 && std::isfinite(w) ? cl / (nl * w) : 0.0,
               ne > 0 && std::isfinite(w) ? ce / (ne * w) : 0.0, cl > 0 ? live.force_sums()[b] / cl : 0.0});
    }
    csv.close();
  }
  write_file_atomic(dir + "/" + run_format::kSummaryFile, summary_json(rec));
}

}  // namespace grainflow::dem::lammps
