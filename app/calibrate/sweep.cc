#include "app/calibrate/sweep.h"

#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/io.h"

namespace grainflow::calibration {

SweepPlan sweep_plan(const ParameterValues& s) {
  SweepPlan p;
  p.volume_fractions = s.reals("Volume fractions");
  p.shear_rates = s.reals("Shear rates");
  p.protocols = s.texts("Protocols");
  p.seeds = int(s.integer("Seeds"));
  p.jobs = int(s.integer("Jobs"));
  p.switch_time = s.real("Switch time");
  p.end_time = s.real("End time");
  for (const auto& k : p.protocols)
    if (k != "steady" && k != "cessation" && k != "reversal" && k != "startup" && k != "rate_step" && k != "rotation")
      throw InputError("Sweep/Protocols: '" + k + "' is not steady, startup, cessation, reversal, rate_step or rotation");
  if (p.shear_rates.empty()) throw InputError("Sweep/Shear rates: empty (give at least one rate, or Runs = ...)");
  if (p.protocols.empty()) throw InputError("Sweep/Protocols: empty");
  return p;
}

#ifdef GRAINFLOW_CALIBRATION_HAS_DEM

namespace {

std::string key_of(const dem::SceneConfig& c) {
  std::ostringstream k;
  k << std::setprecision(17) << "N " << c.particles.number << " a " << c.particles.radius << " m " << c.particles.mass
    << " poly " << c.particles.polydispersity << " phi " << c.particles.volume_fraction << "\nlaw " << c.contact.law
    << " kn " << c.contact.normal_stiffness << " e " << c.contact.restitution << " kt " << c.contact.tangential_ratio
    << " mu " << c.contact.friction << "\nprotocol " << c.shear.protocol << " rate " << c.shear.shear_rate << " switch "
    << c.shear.switch_time << " end " << c.shear.end_time << "\ndt " << c.run.time_step << " seed " << c.run.seed
    << " sample " << c.run.sample_interval << " window " << c.run.average_start << " " << c.run.average_end << "\n";
  return k.str();
}

}  // namespace

std::vector<std::string> run_sweep(const dem::SceneConfig& base, const SweepPlan& plan, const std::string& dir,
                                   bool progress) {
  struct Job {
    dem::SceneConfig scene;
    std::string dir, key;
  };
  std::vector<Job> jobs;
  const std::vector<double> phis = plan.volume_fractions.empty() ? std::vector<double>{base.particles.volume_fraction}
                                                                 : plan.volume_fractions;
  for (double phi : phis)
    for (double g : plan.shear_rates)
      for (const auto& proto : plan.protocols)
        for (int s = 0; s < plan.seeds; ++s) {
          Job j;
          j.scene = base;
          j.scene.particles.volume_fraction = phi;
          j.scene.shear.protocol = proto == "startup" ? "steady" : proto;
          j.scene.shear.shear_rate = g;
          if (plan.switch_time > 0) j.scene.shear.switch_time = plan.switch_time;
          if (plan.end_time > 0) j.scene.shear.end_time = plan.end_time;
          j.scene.run.seed = base.run.seed + s;
          // The steady window of a switching run is before the switch.
          if (proto != "steady" && proto != "startup") {
            j.scene.run.average_start = 0.5 * j.scene.shear.switch_time;
            j.scene.run.average_end = j.scene.shear.switch_time;
          }
          dem::validate(j.scene);
          std::ostringstream name;
          name << "phi" << phi << "_g" << g << "_" << j.scene.shear.protocol << "_s" << j.scene.run.seed;
          j.dir = dir + "/runs/" + name.str();
          j.key = key_of(j.scene);
          jobs.push_back(j);
        }
  std::vector<std::string> dirs;
  for (const auto& j : jobs) dirs.push_back(j.dir);
  std::vector<const Job*> pending;
  for (const auto& j : jobs) {
    const bool done = std::filesystem::exists(j.dir + "/summary.json") && std::filesystem::exists(j.dir + "/run.key") &&
                      read_text_file(j.dir + "/run.key") == j.key;
    if (done) {
      if (progress) std::cerr << "sweep: reusing " << j.dir << "\n";
    } else {
      pending.push_back(&j);
    }
  }
  // Runs x threads fill the cores without oversubscribing them (dem::plan_threads): Jobs
  // runs at once, the cores left over shared out as threads of each run. The threads follow
  // from the whole sweep, not from what is pending: a run repeats bit for bit only at the
  // same thread count, so a restarted sweep must give its runs the threads of the first.
  const int workers = std::max(1, std::min<int>(plan.jobs, int(pending.size())));
  const int threads = dem::plan_threads(std::max(1, std::min<int>(plan.jobs, int(jobs.size()))), 0).threads;
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::string error;
  std::exception_ptr failure;  // the first run's exception, rethrown with its kind (exit code)
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next++;
      if (i >= pending.size()) return;
      const Job& j = *pending[i];
      try {
        make_directories(j.dir);
        std::filesystem::remove(j.dir + "/summary.json");
        write_file_atomic(j.dir + "/run.key", j.key);
        dem::RunOptions o;
        o.resume = true;
        o.progress = false;
        o.quiet = true;
        const double t0 = wall_seconds();
        dem::SceneConfig sc = j.scene;
        sc.run.threads = threads;
        dem::run(sc, j.dir, o);
        if (progress) {
          std::lock_guard<std::mutex> lock(mu);
          std::cerr << "sweep: " << j.dir << " done in " << std::fixed << std::setprecision(1) << wall_seconds() - t0
                    << " s (" << i + 1 << "/" << pending.size() << ")\n";
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        if (error.empty()) error = j.dir + ": " + e.what(), failure = std::current_exception();
        next = pending.size();
      }
    }
  };
  std::vector<std::thread> pool;
  const int n = workers;
  for (int k = 0; k < n; ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!error.empty()) {
    const std::string what = "DEM sweep failed: " + error;
    try {
      std::rethrow_exception(failure);
    } catch (const OutputError&) {
      throw OutputError(what);  // a full disk is not bad input
    } catch (const InputError&) {
      throw InputError(what);
    } catch (...) {
      throw std::runtime_error(what);
    }
  }
  return dirs;
}

#endif

}  // namespace grainflow::calibration
