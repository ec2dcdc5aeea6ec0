// report.md, validation.csv and the PNG plots of a calibration (gnuplot, pngcairo or png
// terminal; without gnuplot the plots are skipped and the report says so).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace grainflow::calibration {

struct CalibrationResult;

/// Runs gnuplot on `script` in `dir`; returns false (and a reason) when gnuplot is absent
/// or fails.
bool run_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                 std::string& reason);
/// The PNG terminal line gnuplot supports here ("" if none).
std::string png_terminal();

/// Writes DIR/validation.csv.
void write_validation_csv(const CalibrationResult& result, const std::string& path);
/// Writes the plot data and PNGs into DIR; returns the PNG names written (empty + note if none).
std::vector<std::string> write_plots(const CalibrationResult& result, const std::string& dir, std::string& note);
/// The Markdown report.
std::string report_markdown(const CalibrationResult& result, const std::vector<std::string>& plots,
                            const std::string& plot_note, const std::map<std::string, std::string>& provenance);

}  // namespace grainflow::calibration
