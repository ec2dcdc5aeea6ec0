// dem::run_ensemble: the seeds of one scene, each in DIR/seed<S>/ (the outputs of dem::run),
// run several at once with threads each so that runs x threads fill the cores without
// oversubscribing them; then DIR/ensemble.csv (the mean over seeds of every stress.csv
// column at every sample time, with its standard error) and DIR/ensemble_steady.csv (the
// mean of the seeds' steady averages with the standard error between seeds).
#include <atomic>
#include <cmath>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/io.h"
#include "dem/api.h"
#include "dem/threads.h"

namespace grainflow::dem {

ThreadPlan plan_threads(int runs, int threads, int cores) {
  if (cores <= 0) cores = available_threads();
  runs = std::max(1, runs);
  ThreadPlan p;
  if (threads > 0) {
    p.threads = threads;
    p.concurrent = std::max(1, std::min(runs, cores / threads));
  } else {
    p.concurrent = std::min(runs, cores);
    p.threads = std::max(1, cores / p.concurrent);
  }
  return p;
}

namespace {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

Table read_numeric_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("ensemble: cannot read " + path);
  Table t;
  std::string line;
  if (std::getline(in, line)) {
    std::stringstream h(line);
    std::string c;
    while (std::getline(h, c, ',')) t.columns.push_back(trim(c));
  }
  while (std::getline(in, line)) {
    if (trim(line).empty()) continue;
    std::vector<double> r;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) r.push_back(std::stod(c));
    t.rows.push_back(std::move(r));
  }
  return t;
}

/// Mean and standard error of the mean over the values (0 for one value).
std::pair<double, double> mean_se(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  if (v.size() < 2) return {m, 0.0};
  double s2 = 0;
  for (double x : v) s2 += (x - m) * (x - m);
  return {m, std::sqrt(s2 / double(v.size() - 1) / double(v.size()))};
}

}  // namespace

EnsembleResult run_ensemble(const SceneConfig& scene, const std::vector<unsigned long>& seeds, const std::string& dir,
                            const RunOptions& options) {
  if (seeds.empty()) throw InputError("Run/Seeds: no seed given");
  make_directories(dir);
  const ThreadPlan plan = plan_threads(int(seeds.size()), scene.run.threads);
  EnsembleResult res;
  res.plan = plan;
  for (auto s : seeds) res.dirs.push_back(dir + "/seed" + std::to_string(s));
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mu;
  std::string error;
  const double w0 = wall_seconds();
  long particle_steps = 0;
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next++;
      if (k >= seeds.size()) return;
      try {
        SceneConfig sc = scene;
        sc.run.seed = seeds[k];
        sc.run.threads = plan.threads;
        RunOptions o = options;
        o.progress = false;
        o.quiet = true;
        const RunResult r = run(sc, res.dirs[k], o);
        std::lock_guard<std::mutex> lock(mu);
        particle_steps += r.steps * r.particles;
        const double el = wall_seconds() - w0;
        const std::size_t d = ++done;
        if (options.progress)
          std::cerr << "dem ensemble: seed " << seeds[k] << " done (" << d << "/" << seeds.size() << "), elapsed "
                    << std::lround(el) << " s, ETA " << std::lround(el * double(seeds.size() - d) / double(d)) << " s, "
                    << double(particle_steps) / el << " particle-steps/s\n";
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        if (error.empty()) error = res.dirs[k] + ": " + e.what();
        next = seeds.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < plan.concurrent; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!error.empty()) throw InputError("DEM ensemble failed: " + error);
  res.wall_seconds = wall_seconds() - w0;

  // Mean over seeds at every sample time (the runs share the time grid).
  std::vector<Table> tables;
  for (const auto& d : res.dirs) tables.push_back(read_numeric_csv(d + "/stress.csv"));
  const auto& cols = tables[0].columns;
  std::size_t nrows = tables[0].rows.size();
  for (const auto& t : tables) nrows = std::min(nrows, t.rows.size());
  std::vector<std::string> out_cols = {"t"};
  for (std::size_t c = 1; c < cols.size(); ++c) out_cols.insert(out_cols.end(), {cols[c], cols[c] + "_se"});
  {
    CsvWriter csv(dir + "/ensemble.csv", out_cols, 12);
    for (std::size_t r = 0; r < nrows; ++r) {
      std::vector<double> row = {tables[0].rows[r][0]};
      for (std::size_t c = 1; c < cols.size(); ++c) {
        std::vector<double> v;
        for (const auto& t : tables) v.push_back(t.rows[r][c]);
        const auto [m, se] = mean_se(v);
        row.insert(row.end(), {m, se});
      }
      csv.row(row);
    }
    csv.close();
  }
  // Steady averages of the seeds: mean and the standard error between seeds.
  std::vector<nlohmann::json> sums;
  for (const auto& d : res.dirs) sums.push_back(nlohmann::json::parse(read_text_file(d + "/summary.json")));
  std::ostringstream steady;
  steady.precision(12);
  steady << "quantity,mean,stderr,seeds\n";
  for (const auto& [key, value] : sums[0]["steady"]["mean"].items()) {
    std::vector<double> v;
    for (const auto& j : sums)
      if (j["steady"]["mean"][key].is_number()) v.push_back(j["steady"]["mean"][key].get<double>());
    if (v.size() != sums.size()) continue;
    const auto [m, se] = mean_se(v);
    steady << key << ',' << m << ',' << se << ',' << v.size() << '\n';
  }
  write_file_atomic(dir + "/ensemble_steady.csv", steady.str());
  res.particle_steps = particle_steps;
  return res;
}

}  // namespace grainflow::dem
