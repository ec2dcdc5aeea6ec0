// `grainflow dem import lammps`: run folders (stress.csv, summary.json, ages.csv) from the
// files a LAMMPS user writes (docs/lammps.md, "Import"):
//   - the `fix ave/time` file of the stress: columns named sxx..syz, kxx..kyz, Z (as they are,
//     or as v_<name> of equal-style variables), optionally t and gamma_dot; or any names
//     through a map (our_name=their_column, a leading '-' negates: sxy=-c_vir[4]);
//   - restart branches: the steady file up to the restart, then one file per branch
//     (reversal, cessation, ...) that continues the step count from the restart;
//   - `dump local` snapshots of the contacts (atom ids per touching pair) for contact ages.
// The scene (same keys as `grainflow dem`) gives what the files do not: particles, contact
// law, shear rate, time step.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dem/api.h"
#include "dem/lammps/run_folder.h"

namespace grainflow::dem::lammps {

/// A `fix ave/time` file (mode scalar): the names of its columns (TimeStep first) and rows.
struct AveTimeTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};
AveTimeTable read_ave_time(const std::string& path);

/// One `dump local` snapshot: the time step and the entries by column name.
struct LocalSnapshot {
  long step = 0;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> entries;
};
std::vector<LocalSnapshot> read_dump_local(const std::string& path);

struct ImportOptions {
  std::string stress_file;                      // the steady (or only) run
  std::map<std::string, std::string> branches;  // protocol kind -> file continuing from the restart
  std::string contacts_file;                    // dump local of the steady run (ages), optional
  std::map<std::string, std::string> map;       // our column -> their column ('-' prefix: negated)
  /// < 0: branch folders hold the steady rows from t = 0 (complete histories, initial_state
  /// rest); >= 0: only the steady rows of the last `branch_lead` time units before the
  /// restart, and the folder says initial_state = steady (the run starts sheared).
  double branch_lead = -1;
  std::string replica_of;  // written as replica_of in every folder ("" : not written)
};

/// The run records: "steady" (the stress file alone; its scene's protocol unless branches are
/// given, then steady) and one per branch (the steady rows up to the restart, or of the last
/// branch_lead before it, then the branch, protocol = the branch's kind with switch_time = the
/// restart time). Every record states the scene's Preparation/Protocol. Throws InputError naming
/// the file, line, column or key for anything that does not fit.
std::map<std::string, RunRecord> import_runs(const SceneConfig& scene, const ImportOptions& options);

}  // namespace grainflow::dem::lammps
