// The files of one run in its output folder, replaced as a set by the next run there.
// A run lists every file it writes under its folder in DIR/.grainflow_outputs (line by line
// while it runs, marked complete at the end). The next run into that folder first removes
// the files of that list (except those it reuses: a DEM checkpoint it resumes from, the
// finished sweep runs calibrate picks up), so an earlier run's files never mix with the new
// ones, even when the new run is killed half way (docs/reliability.md).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace grainflow {

class OutputSet {
 public:
  /// Starts a run in `dir` (created). `keep`: paths relative to dir, or prefixes ending in
  /// '/', of the previous run's files that stay; "*" keeps all (a resumed run).
  explicit OutputSet(const std::string& dir, const std::vector<std::string>& keep = {});
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  /// The run is complete: the list is rewritten, sorted, and marked complete.
  void finish();
  /// Files (relative to dir) written so far by this run.
  std::vector<std::string> files() const;
  /// Name of the list in the folder.
  static const char* list_name() { return ".grainflow_outputs"; }
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Called by every atomic writer after a file has been renamed into place.
void note_written(const std::string& path);

/// Files listed in DIR/.grainflow_outputs (empty if there is no list) and whether the list is
/// marked complete.
std::vector<std::string> listed_outputs(const std::string& dir, bool* complete = nullptr);

}  // namespace grainflow
