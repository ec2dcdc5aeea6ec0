// PNG plots with gnuplot, the one plotting home of every report (calibration, structure
// study, demo): the terminal (pngcairo, else png), the script preamble, running gnuplot in the
// plot directory and what the report says when gnuplot is absent or fails. Header-only.
#pragma once

#include <cstdlib>
#include <string>
#include <vector>

#include "common/io.h"

namespace grainflow {

/// The PNG terminal line gnuplot supports here ("" without gnuplot or a PNG terminal).
std::string png_terminal();

/// Writes DIR/SCRIPT_NAME (terminal line, plain text labels, CSV separator, then `script`)
/// and runs gnuplot on it in DIR; false with a reason when gnuplot is absent or fails (its
/// messages are in SCRIPT_NAME.log).
bool run_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                 std::string& reason);

/// The PNGs of one report, written into `dir` and linked from the report as `link_prefix` +
/// name (e.g. "plots/").
class PlotSet {
 public:
  PlotSet(std::string dir, std::string link_prefix);
  /// Writes NAME.gp (output NAME.png, then `script`) and runs it; keeps the PNG's link, or
  /// the reason it is missing in note(). Returns whether the PNG was written.
  bool plot(const std::string& name, const std::string& script);
  const std::vector<std::string>& pngs() const { return pngs_; }
  /// Why plots are missing ("" when every plot was written).
  const std::string& note() const { return note_; }
  /// Markdown: one image line per PNG, then the note (if any) prefixed by `note_prefix`.
  std::string markdown(const std::string& note_prefix = "Plots: ") const;

 private:
  std::string dir_, link_prefix_;
  std::vector<std::string> pngs_;
  std::string note_;
};

namespace plot_detail {

inline std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

}  // namespace plot_detail

inline std::string png_terminal() {
  static const std::string term = [] {
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return std::string();
    if (std::system("gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1") == 0)
      return std::string("set terminal pngcairo size 900,900 font ',10'");
    if (std::system("gnuplot -e 'set terminal png' >/dev/null 2>&1") == 0) return std::string("set terminal png size 900,900");
    return std::string();
  }();
  return term;
}

inline bool run_gnuplot(const std::string& dir, const std::string& name, const std::string& script, std::string& reason) {
  const std::string term = png_terminal();
  if (term.empty()) {
    reason = "gnuplot with a PNG terminal was not found: no plots";
    return false;
  }
  make_directories(dir);
  write_file_atomic(dir + "/" + name, term + "\nset termoption noenhanced\nset datafile separator ','\n" + script);
  const std::string cmd = "cd " + plot_detail::shell_quote(dir) + " && gnuplot " + plot_detail::shell_quote(name) + " >/dev/null 2>" + plot_detail::shell_quote(name + ".log");
  if (std::system(cmd.c_str()) != 0) {
    reason = "gnuplot failed on " + dir + "/" + name + " (see " + name + ".log)";
    return false;
  }
  return true;
}

inline PlotSet::PlotSet(std::string dir, std::string link_prefix) : dir_(std::move(dir)), link_prefix_(std::move(link_prefix)) {}

inline bool PlotSet::plot(const std::string& name, const std::string& script) {
  std::string reason;
  if (run_gnuplot(dir_, name + ".gp", "set output '" + name + ".png'\n" + script, reason)) {
    pngs_.push_back(link_prefix_ + name + ".png");
    return true;
  }
  // One reason per kind: "gnuplot not found" once, each failing script by name.
  if (note_.find(reason) == std::string::npos) note_ += (note_.empty() ? "" : "; ") + reason;
  return false;
}

inline std::string PlotSet::markdown(const std::string& note_prefix) const {
  std::string md;
  for (const auto& p : pngs_) md += "![" + p + "](" + p + ")\n\n";
  if (!note_.empty()) md += note_prefix + note_ + "\n\n";
  return md;
}

}  // namespace grainflow
