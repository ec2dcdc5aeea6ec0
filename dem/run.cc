// dem::run: drives a Simulation to the end time, writes checkpoints (DIR/checkpoint.bin)
// and the outputs (DIR/stress.csv, DIR/ages.csv, DIR/summary.json; docs/dem.md), all
// through temporary files and renames.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/io.h"
#include "common/json_output.h"
#include "common/run_format.h"
#include "dem/api.h"
#include "dem/measure/block_average.h"
#include "dem/measure/dimensionless.h"
#include "dem/progress.h"
#include "dem/scene.h"
#include "dem/simulation.h"
#ifdef GRAINFLOW_HAVE_LAMMPS
#include "dem/lammps/engine.h"
#endif

namespace grainflow::dem {

namespace {

using nlohmann::json;

// Non-finite values (K* at rest, unbounded tau_f) in the standard form (common/json_output.h).
json finite_or_string(double v) { return json_number(v); }

void write_stress(const Simulation& sim, const std::string& dir) {
  CsvWriter csv(dir + "/" + run_format::kStressFile, sim.columns(), 15);
  for (const auto& r : sim.rows()) csv.row(r);
  csv.close();
}

void write_ages(const Simulation& sim, const std::string& dir) {
  const auto& live = sim.live_ages();
  const auto& ended = sim.lifetimes();
  CsvWriter csv(dir + "/" + run_format::kAgesFile, run_format::ages_columns(), 15);
  csv.allow_infinite("age_hi");  // the overflow bin has no upper edge
  const auto& e = live.edges();
  const double nl = live.total(), ne = ended.total();
  for (std::size_t b = 0; b < e.size(); ++b) {
    const double lo = e[b], hi = b + 1 < e.size() ? e[b + 1] : INFINITY;
    const double w = hi - lo;
    const double cl = live.counts()[b], ce = ended.counts()[b];
    csv.row({lo, hi, cl, ce, nl > 0 && std::isfinite(w) ? cl / (nl * w) : 0.0, ne > 0 && std::isfinite(w) ? ce / (ne * w) : 0.0,
             cl > 0 ? live.force_sums()[b] / cl : 0.0});
  }
  csv.close();
}

void write_checkpoint(const Simulation& sim, const std::string& dir) {
  std::ostringstream out(std::ios::binary);  // checked, atomic write (common/io.h)
  sim.save(out);
  write_file_atomic(dir + "/checkpoint.bin", out.str());
}

std::string make_summary(const Simulation& sim, const RunResult& perf) {
  const auto& sc = sim.scene();
  const auto& cols = sim.columns();
  json j;
  j["schema"] = "grainflow.dem.summary";
  j["version"] = 1;
  j[run_format::kVersionKey] = run_format::kVersion;
  j["shear_rate"] = sc.shear.protocol == "oscillatory" ? sc.shear.amplitude : sc.shear.shear_rate;
  j["volume_fraction"] = sc.particles.volume_fraction;
  j["seed"] = sc.run.seed;
  json prot = {{"kind", sc.shear.protocol}, {"end_time", sc.shear.end_time}};
  if (sim.protocol().switch_time() >= 0) prot["switch_time"] = sim.protocol().switch_time();
  if (sc.shear.protocol == "oscillatory") prot["amplitude"] = sc.shear.amplitude, prot["frequency"] = sc.shear.frequency;
  if (sc.shear.protocol == "file") prot["history_file"] = sc.shear.history_file;
  if (sc.shear.protocol == "rotation") prot["rotation_angle"] = sc.shear.rotation_angle;  // degrees
  if (sc.shear.protocol == "rate_step") prot["rate_factor"] = sc.shear.rate_factor;
  j["protocol"] = prot;
  json params = json::object();
  for (const auto& [k, v] : sim.law().parameters()) params[k] = finite_or_string(v);
  j["contact_law"] = {{"name", sim.law().name()}, {"parameters", params}};
  const double a = sc.particles.radius, m = sc.particles.mass, d = 2 * a;
  const double rho = m / (4.0 / 3.0 * M_PI * a * a * a);
  j["particles"] = {{"number", sc.particles.number}, {"radius", a}, {"mass", m}, {"polydispersity", sc.particles.polydispersity},
                    {"density", rho}};
  j["box"] = {sim.box().L.x(), sim.box().L.y(), sim.box().L.z()};
  j["time_step"] = sim.dt();
  j["contact_time"] = sim.contact_time();
  put_number(j, "tau_f", sim.law().tau_f());
  j["statistics"] = sc.run.statistics;

  // Steady averages over the window, block averaging.
  const double t0 = sim.average_start(), t1 = sim.average_end();
  std::vector<std::vector<double>> series(cols.size());
  for (const auto& r : sim.rows())
    if (r[0] >= t0 - 1e-12 && r[0] <= t1 + 1e-12)
      for (std::size_t c = 0; c < cols.size(); ++c) series[c].push_back(r[c]);
  json mean = json::object(), se = json::object();
  std::map<std::string, double> mv;
  int blocks = 0;
  for (std::size_t c = 1; c < cols.size(); ++c) {
    const auto b = block_average(series[c]);
    mean[cols[c]] = finite_or_string(b.mean);
    se[cols[c]] = finite_or_string(b.stderr_);
    mv[cols[c]] = b.mean;
    blocks = b.blocks;
  }
  // Total stress = contact + kinetic.
  const char* comp[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
  for (const char* cpt : comp) {
    std::vector<double> tot(series[0].size());
    const auto is = std::find(cols.begin(), cols.end(), std::string("s") + cpt) - cols.begin();
    const auto ik = std::find(cols.begin(), cols.end(), std::string("k") + cpt) - cols.begin();
    for (std::size_t r = 0; r < tot.size(); ++r) tot[r] = series[is][r] + series[ik][r];
    const auto b = block_average(tot);
    mean[std::string("t") + cpt] = finite_or_string(b.mean);
    se[std::string("t") + cpt] = finite_or_string(b.stderr_);
    mv[std::string("t") + cpt] = b.mean;
  }
  j["steady"] = {{"window", {t0, t1}}, {"samples", series[0].size()}, {"blocks", blocks}, {"mean", mean}, {"stderr", se},
                 {"note", "t* = contact + kinetic (total) stress"}};

  // Dimensionless groups (docs/model.md section 3), from the steady total stress.
  const double p = -(mv["txx"] + mv["tyy"] + mv["tzz"]) / 3;
  j["dimensionless"] = dimensionless_groups(
      {std::abs(j["shear_rate"].get<double>()), sc.contact.normal_stiffness, m, rho, d, mv["txy"], mv["tyy"], p, sim.law().tau_f()});

  // tau_p is fitted to ages.csv by the calibration (calibration/tail_fit.h), the one tail fit.
  if (!sim.live_ages().edges().empty()) j["contacts_ended_in_window"] = sim.lifetimes().total();
  if (sim.prepared() && !sim.rows().empty()) {
    // The prepared packing as the shear finds it: the row at t = 0 (columns as in stress.csv).
    const auto& q = sc.preparation;
    const auto& rep = sim.preparation();
    const auto& r0 = sim.rows().front();
    double vol = 0.0;
    for (double a : sim.particles().radius) vol += 4.0 / 3.0 * M_PI * a * a * a;
    const double tc = sim.contact_time();
    j["preparation"] = {
        {"protocol", q.protocol},
        {"Z0", r0[14]},
        {"p0", -(r0[2] + r0[3] + r0[4] + r0[8] + r0[9] + r0[10]) / 3},
        {"p0_contact", -(r0[2] + r0[3] + r0[4]) / 3},
        {"Z_at_rest", rep.z_at_rest},
        {"p_at_rest", rep.p_at_rest},
        {"volume_fraction", vol / sim.box().volume()},
        {"start_volume_fraction", q.start_volume_fraction},
        {"friction_during_compression", q.protocol == "jammed" ? sc.contact.friction : 0.0},
        {"mixing_time", q.mixing_time * tc},
        {"compression_time", q.compression_time * tc},
        {"relaxation_time_limit", q.relaxation_time * tc},
        {"relaxation_time_used", double(rep.relaxation_steps) * sim.dt()},
        {"time_unit_note", "times in simulation time units; the keys give them in contact times t_c"},
        {"kinetic_energy_threshold", q.kinetic_energy_threshold},
        {"rest_energy_at_end", rep.rest_energy / (sc.contact.normal_stiffness * 4 * sc.particles.radius * sc.particles.radius)},
        {"at_rest", rep.at_rest},
        {"mixing_rms_displacement", rep.mixing_rms_displacement},
        {"start_box", rep.start_box},
        {"steps", rep.mixing_steps + rep.compression_steps + rep.relaxation_steps}};
  }
  return j.dump(2) + "\n";
}

// Wall-clock figures of this invocation (a resumed run counts only its own steps): their own
// file, so that summary.json does not depend on when or how often the run was started
// (docs/reliability.md, "Kill and rerun").
std::string make_performance(const Simulation& sim, const RunResult& perf) {
  nlohmann::json j = {{"steps", perf.steps}, {"particles", perf.particles}, {"wall_seconds", perf.wall_seconds},
                      {"us_per_particle_step", perf.us_per_particle_step},
                      {"neighbour_builds", sim.neighbours().builds},
                      {"contact_shell_refreshes", sim.shell().refreshes}};
  if (sim.prepared()) j["preparation_wall_seconds"] = sim.preparation().wall_seconds;
  return j.dump(2) + "\n";
}

}  // namespace

RunResult run(const SceneConfig& scene, const std::string& out_dir, const RunOptions& options) {
  if (scene.run.engine == "lammps") {  // docs/lammps.md
#ifdef GRAINFLOW_HAVE_LAMMPS
    return lammps::run(scene, out_dir, options);
#else
    throw InputError("Run/Engine = lammps: this grainflow was built without LAMMPS (liblammps-dev was not found at "
                     "configure time)");
#endif
  }
  make_directories(out_dir);
  Simulation sim(scene);
  const std::string ck = out_dir + "/checkpoint.bin";
  bool resumed = false;
  if (options.resume && std::filesystem::exists(ck)) {
    std::ifstream in(ck, std::ios::binary);
    sim.load(in);
    resumed = true;
  } else if (!options.branch_from.empty()) {
    // A branch (docs/dem.md): the parent's state and rows up to its checkpoint, then this
    // scene's protocol. Its own checkpoints resume it like any run.
    const std::string parent = options.branch_from + "/checkpoint.bin";
    std::ifstream in(parent, std::ios::binary);
    if (!in) throw InputError("--branch-from " + options.branch_from + ": cannot read " + parent);
    sim.load_branch(in, parent);
    resumed = true;
  } else {
    sim.initialise();
  }
  RunResult res;
  res.particles = long(sim.particles().size());
  res.time_step = sim.dt();
  const long n_total = sim.total_steps();
  const long ck_every = scene.run.checkpoint_interval > 0
                            ? std::max(1L, long(std::llround(scene.run.checkpoint_interval / sim.dt())))
                            : 0;
  Progress progress("dem " + scene.shear.protocol + (resumed ? " (resumed)" : ""), double(n_total), options.progress);
  ThroughputLine throughput("dem", long(sim.particles().size()), n_total, sim.dt(), options.progress);
  const long first = sim.step_count();
  const double w0 = wall_seconds();
  long done = 0;
  try {
    while (sim.step_count() < n_total) {
      sim.step();
      ++done;
      if (options.stop_after_steps >= 0 && done >= options.stop_after_steps) {
        res.steps = done;
        res.wall_seconds = wall_seconds() - w0;
        return res;  // as if killed: no final outputs
      }
      if (ck_every > 0 && sim.step_count() % ck_every == 0 && sim.step_count() < n_total) {
        write_stress(sim, out_dir);
        write_checkpoint(sim, out_dir);
      }
      if ((done & 255) == 0) {
        progress.update(double(sim.step_count()));
        throughput.update(done, sim.step_count());
      }
    }
  } catch (const SimulationError&) {
    write_stress(sim, out_dir);  // keep what was measured up to the failure
    throw;
  }
  progress.finish();
  res.steps = sim.step_count() - first;
  res.wall_seconds = wall_seconds() - w0;
  res.us_per_particle_step = res.steps > 0 ? 1e6 * res.wall_seconds / (double(res.steps) * double(res.particles)) : 0.0;
  res.completed = true;
  write_stress(sim, out_dir);
  // The state at the end as well, when checkpoints were asked for: a run can then be extended
  // or branched from its end (docs/dem.md, "Branches").
  if (ck_every > 0) write_checkpoint(sim, out_dir);
  if (!sim.live_ages().edges().empty()) write_ages(sim, out_dir);
  res.summary_json = make_summary(sim, res);
  write_file_atomic(out_dir + "/" + run_format::kSummaryFile, res.summary_json);
  write_file_atomic(out_dir + "/performance.json", make_performance(sim, res));
  return res;
}

}  // namespace grainflow::dem
