// Estimates of what a command's run will cost (steps, memory, output files, wall time) from
// its parsed settings, and the guard each command calls before it starts (common/budget.h,
// docs/reliability.md "Budgets"). The speeds are measured on this build (docs/reliability.md).
#pragma once

#include <string>

#include "app/scene.h"
#include "common/budget.h"

namespace grainflow {
namespace dem {
struct SceneConfig;
}
namespace fem {
struct CouetteSettings;
}
namespace calibration {
struct SweepPlan;
}
}  // namespace grainflow

namespace grainflow::app {

/// The material-point driver: `samples` output rows (outputs, jumps), `steps` of a fixed-step
/// method (0 for adaptive ones), a state of `state_size` numbers.
RunEstimate estimate_point(double end_time, double output_interval, double breaks, double fixed_step,
                           std::size_t state_size);
RunEstimate estimate_dem(const dem::SceneConfig& scene);
RunEstimate estimate_flow(const fem::CouetteSettings& settings);
/// Every run of a calibration sweep on `base` (reused runs are counted too: an upper bound).
RunEstimate estimate_sweep(const dem::SceneConfig& base, const calibration::SweepPlan& plan);

/// The scene's Budget section, --yes and --dry-run applied to `estimate` (common/budget.h):
/// false if the command should stop now (dry run); throws InputError if over the budget.
bool guard_run(const RunEstimate& estimate, const Scene& scene, const CommandLine& cl);

}  // namespace grainflow::app
