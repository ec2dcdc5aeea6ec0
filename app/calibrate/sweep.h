// The embedded DEM sweep: every (volume fraction, shear rate, protocol, seed) of
// subsection Sweep run in-process with dem::run, `Jobs` at a time, each in its own
// directory DIR/runs/phi<phi>_g<rate>_<protocol>_s<seed>. A run whose directory holds a
// summary.json written for the same scene (DIR/.../run.key equal) is reused, so an
// interrupted sweep restarted with the same scene only runs what is missing; an
// interrupted run resumes from its checkpoint when the scene asks for checkpoints.
#pragma once

#include <string>
#include <vector>

#include "common/parameters.h"

// GRAINFLOW_HAVE_DEM_API is set by app/CMakeLists.txt when grainflow_dem is linked.
#ifdef GRAINFLOW_HAVE_DEM_API
#include "dem/api.h"
#define GRAINFLOW_CALIBRATION_HAS_DEM 1
#endif

namespace grainflow::calibration {

struct SweepPlan {
  std::vector<double> volume_fractions, shear_rates;
  std::vector<std::string> protocols;  // steady | cessation | reversal
  int seeds = 1;
  int jobs = 1;
  double switch_time = 0;  // 0: the scene's
  double end_time = 0;     // 0: the scene's
};

SweepPlan sweep_plan(const ParameterValues& sweep);

#ifdef GRAINFLOW_CALIBRATION_HAS_DEM
/// Runs (or reuses) every run of the plan under `dir`/runs; returns the run directories.
std::vector<std::string> run_sweep(const dem::SceneConfig& base, const SweepPlan& plan, const std::string& dir,
                                   bool progress);
#endif

}  // namespace grainflow::calibration
