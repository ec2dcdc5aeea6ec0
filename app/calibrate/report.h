// report.md, validation.csv and the PNG plots of a calibration (common/plot.h; without
// gnuplot the plots are skipped and the report says so).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/plot.h"  // png_terminal, run_gnuplot, PlotSet: the plots of every report

namespace grainflow::calibration {

struct CalibrationResult;

/// Writes DIR/validation.csv.
void write_validation_csv(const CalibrationResult& result, const std::string& path);
/// Writes the plot data and PNGs into DIR; returns the PNG names written (empty + note if none).
std::vector<std::string> write_plots(const CalibrationResult& result, const std::string& dir, std::string& note);
/// The Markdown report.
std::string report_markdown(const CalibrationResult& result, const std::vector<std::string>& plots,
                            const std::string& plot_note, const std::map<std::string, std::string>& provenance);

}  // namespace grainflow::calibration
