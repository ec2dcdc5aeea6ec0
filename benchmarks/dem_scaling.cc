// Cost per particle-step of the DEM engine against system size: the seed-003 dry case
// (phi = 0.6, mu = 0.3, e = 0.8, gamma_dot = 0.1) at N = 4 m^3 for m = 6, 12, 24, 48
// (864 ... 110592), a fixed simulated time each (the default 10 shears to strain 1), on
// THREADS threads (default 1). Prints wall and CPU microseconds per particle-step and the
// ratio to N = 864 (aim: within 1.3).
// usage: dem_scaling [END_TIME=10] [MAX_CELLS=48] [THREADS=1] [N,N,...] [interleaved|threads]
//   the optional list replaces the sizes 4 m^3 (e.g. 110592, which the lattice start fills
//   from 4 x 31^3 sites at random); the ratio is then to the first size of the list.
//   `interleaved`: all sizes at once in one process, stepped in turns of about 0.2 s of CPU
//   each until every one has reached END_TIME, so that a machine whose speed drifts (a
//   virtual one) slows every size alike; the CPU time of each size's steps only.
//   `threads` (THREADS a list, e.g. 1,2): interleaved, each size at every thread count; the
//   wall time of each one's turns and the speed-up over the first thread count.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "dem/api.h"
#include "dem/simulation.h"

int main(int argc, char** argv) {
  using namespace grainflow::dem;
  const double end = argc > 1 ? std::atof(argv[1]) : 10.0;
  const int max_cells = argc > 2 ? std::atoi(argv[2]) : 48;
  std::vector<int> thread_counts;
  if (argc > 3) {
    std::stringstream list(argv[3]);
    for (std::string item; std::getline(list, item, ',');) thread_counts.push_back(std::atoi(item.c_str()));
  }
  if (thread_counts.empty()) thread_counts.push_back(1);
  int threads = thread_counts[0];
  std::vector<long> sizes;
  if (argc > 4) {
    std::stringstream list(argv[4]);
    for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::atol(item.c_str()));
  } else {
    for (int m = 6; m <= max_cells; m *= 2) sizes.push_back(4L * m * m * m);
  }
  const std::string mode = argc > 5 ? argv[5] : "";
  const bool by_threads = mode == "threads", interleaved = mode == "interleaved" || by_threads;
  if (!by_threads) thread_counts.resize(1);
  auto scene_of = [&](long n) {
    SceneConfig s;
    s.particles.number = n;
    s.shear.end_time = end;
    s.run.statistics = {"stress"};
    s.run.sample_interval = 0.1;
    s.run.threads = threads;
    return s;
  };
  if (interleaved) {
    // Simulation k: size k % sizes, thread count k / sizes.
    std::vector<std::unique_ptr<Simulation>> sims;
    for (const int t : thread_counts)
      for (const long n : sizes) {
        threads = t;
        sims.push_back(std::make_unique<Simulation>(scene_of(n)));
        sims.back()->initialise();
      }
    std::vector<double> cpu(sims.size(), 0.0), wall(sims.size(), 0.0);
    std::vector<long> steps(sims.size(), 0);
    for (bool left = true; left;) {
      left = false;
      for (std::size_t k = 0; k < sims.size(); ++k) {
        Simulation& sim = *sims[k];
        if (sim.step_count() >= sim.total_steps()) continue;
        left = true;
        const std::clock_t c0 = std::clock();
        const auto w0 = std::chrono::steady_clock::now();
        // About 0.2 s of stepping: 2e6 particle-steps at ~0.1 us each.
        const long chunk = std::max(1L, long(2e6 / double(sim.particles().size())));
        for (long s = 0; s < chunk && sim.step_count() < sim.total_steps(); ++s, ++steps[k]) sim.step();
        cpu[k] += double(std::clock() - c0) / CLOCKS_PER_SEC;
        wall[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      }
    }
    // Microseconds per particle-step of simulation k from its seconds t[k].
    auto per_particle_step = [&](const std::vector<double>& t, std::size_t k) {
      return 1e6 * t[k] / (double(steps[k]) * double(sims[k]->particles().size()));
    };
    if (by_threads) {
      auto wall_us = [&](std::size_t k) { return per_particle_step(wall, k); };
      std::printf("%8s %8s %8s %14s %10s   (interleaved)\n", "N", "threads", "steps", "us/pstep wall", "speed-up");
      const std::size_t m = sizes.size();
      for (std::size_t k = 0; k < sims.size(); ++k)
        std::printf("%8zu %8d %8ld %14.4f %10.2f\n", sims[k]->particles().size(), sims[k]->threads(), steps[k], wall_us(k),
                    wall_us(k % m) / wall_us(k));
      return 0;
    }
    std::printf("%8s %8s %14s %10s   (interleaved)\n", "N", "steps", "us/pstep cpu", "cpu/first");
    auto cost = [&](std::size_t k) { return per_particle_step(cpu, k); };
    for (std::size_t k = 0; k < sims.size(); ++k) {
      const double c = cost(k), c_first = cost(0);
      std::printf("%8zu %8ld %14.4f %10.2f\n", sims[k]->particles().size(), steps[k], c, c / c_first);
    }
    return 0;
  }
  std::printf("%8s %8s %14s %14s %10s\n", "N", "steps", "us/pstep wall", "us/pstep cpu", "cpu/first");
  double ref = 0;
  for (const long n : sizes) {
    const SceneConfig s = scene_of(n);
    RunOptions o;
    o.progress = false;
    const auto dir = (std::filesystem::temp_directory_path() / ("dem_scaling_" + std::to_string(n))).string();
    const std::clock_t c0 = std::clock();
    const auto r = run(s, dir, o);
    const double cpu = 1e6 * double(std::clock() - c0) / CLOCKS_PER_SEC / (double(r.steps) * double(r.particles));
    if (ref == 0) ref = cpu;
    std::printf("%8ld %8ld %14.4f %14.4f %10.2f\n", r.particles, r.steps, r.us_per_particle_step, cpu, cpu / ref);
    std::fflush(stdout);
  }
}
