// The demo's report: DIR/report.md with the calibrated parameters, the held-out comparison
// with the DEM, and PNG plots (the calibration's DEM-vs-model plots and the Couette flows).
#pragma once

#include <string>

#include "calibration/steady_window.h"

namespace grainflow::app {

struct DemoInputs {
  std::string dir, title, reductions, stress_part, scene_file;
  double shear_rate = 0, switch_time = 0, end_time = 0, phi = 0, run_seconds = 0;
  bool structured = false;  // the structured_zr study ran (calibration/structure.md)
  double metric_strain = 3;  // Structure/Metric strain: the window of the two-law table
  calibration::SteadySettings steady;  // Fit/Steady start strain, Blocks, Drift tolerance
};

struct DemoReport {
  std::string terminal_table;  // printed at the end of the demo
};

DemoReport write_demo_report(const DemoInputs& in);

}  // namespace grainflow::app
