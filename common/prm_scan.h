// A line-exact reading of deal.II PRM text (subsection / set / end, # comments, a trailing
// backslash continues a line), so that every error in a scene names its file and line
// (docs/reliability.md, "Errors"). The scene layer (app/scene.*) checks the keys and values
// against the declared sections and hands them to ParameterHandler.
#pragma once

#include <string>
#include <vector>

namespace grainflow {

struct PrmAssignment {
  std::string section;  // "Material" or "Material/Dense"; empty at the top level
  std::string key;
  std::string value;
  int line = 0;         // first line of the statement (1-based)

  std::string path() const { return section.empty() ? key : section + "/" + key; }
};

struct PrmSection {
  std::string path;
  int line = 0;  // line of its `subsection`
};

struct PrmScan {
  std::vector<PrmAssignment> assignments;  // in file order
  std::vector<PrmSection> sections;        // every subsection opened, in file order
};

/// Scans `text`; `where` is the file name for messages ("scene.prm"). Throws InputError
/// "where:LINE: ..." for a line that is not a statement, an `end` without subsection, a
/// subsection left open at the end (a truncated file; the line that opened it is named) and
/// a key set twice in the same section (both lines are named).
PrmScan scan_prm(const std::string& text, const std::string& where);

}  // namespace grainflow
