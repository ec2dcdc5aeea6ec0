#include "app/run_budget.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "app/calibrate/sweep.h"
#include "dem/api.h"
#include "dem/scene.h"
#include "dem/threads.h"
#include "fem/common/couette_settings.h"
#include "fem/common/time_stepping.h"
#include "fem/couette.h"

namespace grainflow::app {

namespace {

// Measured speeds of a Release build on the 2-core reference machine (docs/reliability.md,
// "Budgets"), rounded up: estimates should err on the long side.
constexpr double kPointSecondsPerSample = 2e-6;     // one output row (cvode/exact between rows)
constexpr double kPointSecondsPerStep = 2e-6;       // one step of a fixed-step integrator
// 0.10 us per particle-step of a whole seed-003 reversal run (preparation and output included)
// on one thread here, 0.196 us of the stepping loop on the earlier machine at load 7.4: 2e-7.
constexpr double kDemSecondsPerParticleStep = 2e-7;
// Each thread beyond the first adds a synchronisation per step that does not shrink with N:
// 15.5 us per step measured here idle (the seed-003 reversal to t = 20 on 2 threads, 5.28 s,
// against 7.77 s on one), rounded up to 1e-4. On a machine loaded beyond its cores libgomp's
// spinning threads can cost ~1 ms per step (108 particles on 2 threads: 13.3 s for 13471 steps
// against 0.42 s on one), which this does not cover (docs/reliability.md, Budgets).
constexpr double kDemSecondsPerStepPerExtraThread = 1e-4;
// One time step per cell and degree (Newton, SDIRK2 stress, output), measured: the demo's
// fixed-step planar reversal (40 Q2 cells, 1356 steps, VTU frames) 4e-6, the dense planar
// reversal at Tolerance 1e-4 / 1e-6 (16 / 40 Q3 cells, companion included) 1.7e-6; rounded up.
constexpr double kFlowSecondsPerCellStep = 5e-6;
constexpr double kControlledStepsPerJump = 10;       // x Tolerance^(-1/2): error-controlled steps after a jump

// Bytes held per stored row and per object (measured sizes of the structures, rounded up).
constexpr double kPointBytesPerSample = 200;        // t, L, sigma, state header
constexpr double kDemBytesPerParticle = 2000;       // state, neighbour list, contacts, cells
constexpr double kDemColumns = 40;                  // stress.csv columns with every statistic
constexpr double kFlowBytesPerWallRow = 120;        // fem/couette.h WallSample
constexpr double kFlowBytesPerDof = 2000;           // matrices, quadrature-point stresses

std::string g3(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

}  // namespace

RunEstimate estimate_point(double end_time, double interval, double breaks, double fixed_step, std::size_t state_size) {
  RunEstimate e;
  const double samples = end_time / interval + 2 * breaks + 2;
  const double steps = fixed_step > 0 ? std::max(samples, end_time / fixed_step + breaks) : samples;
  e.steps = steps;
  // Samples in memory, the event list (time and flag), and one CSV block.
  e.memory_bytes = samples * (kPointBytesPerSample + 8.0 * double(state_size) + 16) + (1 << 20);
  e.output_files = 3;
  e.seconds = samples * kPointSecondsPerSample + steps * kPointSecondsPerStep;
  e.basis = g3(samples) + " output rows" + (fixed_step > 0 ? ", step " + g3(fixed_step) : "");
  return e;
}

RunEstimate estimate_dem(const dem::SceneConfig& s) {
  RunEstimate e;
  const double n = double(s.particles.number);
  const double dt = dem::time_step(s);
  double steps = s.shear.end_time / dt;
  if (s.preparation.protocol != "lattice") {
    const double tc = dem::shortest_contact_time(s);
    steps += (s.preparation.mixing_time + s.preparation.compression_time + s.preparation.relaxation_time) * tc / dt;
  }
  const double rows = s.shear.end_time / s.run.sample_interval + 1;
  e.steps = steps;
  e.memory_bytes = n * kDemBytesPerParticle + rows * kDemColumns * 8;
  e.output_files = 5;  // stress.csv, ages.csv, summary.json, checkpoint.bin, parameters
  const int threads = s.run.threads > 0 ? s.run.threads : dem::available_threads();
  e.seconds = steps * (n * kDemSecondsPerParticleStep + (threads - 1) * kDemSecondsPerStepPerExtraThread);
  e.basis = g3(n) + " particles, dt = " + g3(dt) + (threads > 1 ? ", " + std::to_string(threads) + " threads" : "");
  return e;
}

RunEstimate estimate_flow(const fem::CouetteSettings& s) {
  RunEstimate e;
  const auto& d = s.discretization;
  double cells = d.cells;
  if (d.cells_from_tolerance) cells = fem::mesh_for_tolerance(d.tolerance, s.geometry.type).cells;
  if (d.refinement == fem::Refinement::adaptive) cells *= std::pow(1.6, d.adaptive_cycles);
  const double dofs = cells * d.degree + 1;
  // Steps: the fixed step, plus the halved steps after each jump of the wall speed. Under error
  // control, per jump (the start from rest is one) about kControlledStepsPerJump / sqrt(Tolerance)
  // (docs/flow.md, Work-precision: 1035, 9884, 29182 steps at 1e-4, 1e-6, 1e-7 on the planar
  // reversal, 1874 and 18491 at 1e-4 and 1e-6 on the start-up + cessation), and the companion
  // run of the estimate about half as many again (a third since it runs at 9 x Tolerance; the
  // half is kept: an estimate for a budget errs on the long side).
  double steps = s.boundary.end_time / d.time_step + 2.0 * (d.switch_substeps + 1);
  if (d.tolerance > 0) {
    const double jumps = std::max<double>(1, double(fem::WallMotion(s.boundary).jumps().size()));
    steps = 1.5 * (s.boundary.end_time / d.time_step + jumps * kControlledStepsPerJump / std::sqrt(d.tolerance));
  }
  const double interval = s.output.interval;
  const double rows = interval > 0 ? s.boundary.end_time / interval + 1 : steps;
  const double frames = interval > 0 && s.output.vtu ? s.boundary.end_time / interval + 1 : 0;
  e.steps = steps;
  e.memory_bytes = rows * kFlowBytesPerWallRow + dofs * kFlowBytesPerDof +
                   double(s.output.profiles_at.size()) * dofs * 2 * 7 * 8;
  e.output_files = 5 + frames;
  e.seconds = steps * cells * d.degree * kFlowSecondsPerCellStep;
  e.basis = g3(cells) + " cells of degree " + std::to_string(d.degree) + ", dt = " + g3(d.time_step);
  return e;
}

RunEstimate estimate_sweep(const dem::SceneConfig& base, const calibration::SweepPlan& plan) {
  RunEstimate total;
  const double runs = double(std::max<std::size_t>(1, plan.volume_fractions.size())) *
                      double(std::max<std::size_t>(1, plan.shear_rates.size())) *
                      double(std::max<std::size_t>(1, plan.protocols.size())) * double(std::max(1, plan.seeds));
  dem::SceneConfig one = base;
  if (plan.end_time > 0) one.shear.end_time = plan.end_time;
  if (!plan.shear_rates.empty()) one.shear.shear_rate = *std::min_element(plan.shear_rates.begin(), plan.shear_rates.end());
  const double jobs = std::max(1, plan.jobs);
  // The sweep shares the cores out as threads of its concurrent runs (app/calibrate/sweep.cc).
  one.run.threads = dem::plan_threads(int(std::min(jobs, runs)), 0).threads;
  const RunEstimate e = estimate_dem(one);
  total.steps = e.steps * runs;
  total.memory_bytes = e.memory_bytes * std::min(jobs, runs);
  total.output_files = e.output_files * runs + 20;
  total.seconds = e.seconds * runs / std::min(jobs, runs);
  total.basis = g3(runs) + " DEM runs of " + e.basis;
  return total;
}

bool guard_run(const RunEstimate& estimate, const Scene& scene, const CommandLine& cl) {
  const BudgetLimits limits = budget_limits(scene.section("Budget"));
  const bool go = check_budget(estimate, limits, cl.yes, cl.dry_run, std::cout);
  if (go && cl.yes && !exceeded(estimate, limits).empty())
    std::cerr << "over the budget (--yes): " << exceeded(estimate, limits) << "\nestimate: " << describe(estimate) << "\n";
  return go;
}

}  // namespace grainflow::app
