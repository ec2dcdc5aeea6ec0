// Budgets of a run: before a command starts it estimates the steps, memory, output files and
// wall time of what it was asked to do; a run over any limit of the scene's Budget section
// stops before it starts, saying which limit and by how much, unless the limit is raised or
// --yes is given. --dry-run prints the estimate and stops (docs/reliability.md, "Budgets").
#pragma once

#include <ostream>
#include <string>

#include "common/parameters.h"

namespace grainflow {

struct RunEstimate {
  double steps = 0;         // time steps (DEM, flow, fixed-step point integrators; cvode: outputs)
  double memory_bytes = 0;  // what the run holds in memory at its largest
  double output_files = 0;
  double seconds = 0;       // wall time at the measured speed of this build (docs/reliability.md)
  std::string basis;        // how the numbers were obtained, e.g. "864 particles, dt = 1.2e-3"
};

struct BudgetLimits {
  double steps = 1e9;
  double memory_bytes = 4e9;
  double output_files = 10000;
  double seconds = 7200;
};

/// subsection Budget: Max steps, Max memory [GB], Max output files, Max time [s].
SectionSpec budget_section();
BudgetLimits budget_limits(const ParameterValues& budget);

/// "1.2e+06 steps, 35 MB, 4 output files, about 3 min (basis)".
std::string describe(const RunEstimate& e);

/// What the estimate exceeds, one clause per limit ("" if within the budget).
std::string exceeded(const RunEstimate& e, const BudgetLimits& limits);

/// The guard every command calls before it starts. dry_run: prints the estimate on `out`
/// and returns false (the command stops with exit 0). Over the budget without `yes`: throws
/// InputError naming the limits and the estimate. Otherwise returns true.
bool check_budget(const RunEstimate& e, const BudgetLimits& limits, bool yes, bool dry_run, std::ostream& out);

}  // namespace grainflow
