// grainflow dem import lammps: run folders from a LAMMPS user's files (dem/lammps/import.h,
// docs/lammps.md "Import"). Called from cmd_dem.cc.
#include <iostream>

#include "app/scene.h"
#include "common/output_set.h"
#include "dem/api.h"
#include "dem/lammps/import.h"

namespace grainflow::app {

namespace {
/// "a=b,c=d" -> {a: b, c: d}; `flag` names the option in errors.
std::map<std::string, std::string> pairs(const std::string& text, const std::string& flag) {
  std::map<std::string, std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find(',', start), text.size());
    const std::string item = trim(text.substr(start, end - start));
    if (!item.empty()) {
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
        throw InputError("--" + flag + ": '" + item + "' is not NAME=VALUE");
      out[trim(item.substr(0, eq))] = trim(item.substr(eq + 1));
    }
    start = end + 1;
  }
  return out;
}
}  // namespace

int run_dem_import(const std::vector<std::string>& args) {
  const std::string usage =
      "grainflow dem import lammps [SCENE.prm] [-s Section/Key=value]... --stress FILE\n"
      "       [--branches KIND=FILE,...] [--branch-lead T] [--replica-of NAME] [--contacts DUMP]\n"
      "       [--map OURS=THEIRS,...] -o DIR";
  if (args.empty() || args[0] != "lammps") {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
      std::cout << usage << "\n";
      return 0;
    }
    throw InputError("grainflow dem import: the source must be 'lammps' (" + usage + ")");
  }
  const CommandLine cl =
      parse_command_line(std::vector<std::string>(args.begin() + 1, args.end()), {"stress=", "branches=", "contacts=", "map=", "branch-lead=", "replica-of="});
  Scene scene(dem::declare_scene_sections());
  if (cl.help || cl.print_parameters) {
    std::cout << (cl.help ? command_help(usage,
                                         "Run folders (stress.csv, summary.json, ages.csv) from LAMMPS output: a fix "
                                         "ave/time file of the stress and contact number, restart branches, dump local "
                                         "contact snapshots (docs/lammps.md). The scene gives what the files do not. --branch-lead T: "
                                         "branch folders start T before the restart in the sheared steady state "
                                         "(initial_state steady) instead of from t = 0; --replica-of NAME: the "
                                         "folders say they are replicas of the scene NAME (other seeds, same name).",
                                         scene)
                          : scene.reference());
    return 0;
  }
  if (!cl.positional.empty()) throw InputError("unexpected argument '" + cl.positional[0] + "'");
  scene.load(cl.scene_file, cl.overrides);
  const auto config = dem::parse_scene([&](const std::string& s) { return scene.section(s); });
  dem::lammps::ImportOptions o;
  auto flag = [&](const char* name) { return cl.flags.count(name) ? cl.flags.at(name) : std::string(); };
  o.stress_file = flag("stress");
  o.contacts_file = flag("contacts");
  o.branches = pairs(flag("branches"), "branches");
  o.map = pairs(flag("map"), "map");
  // --branch-lead T: branch folders start T before the restart, in the sheared steady state.
  if (!flag("branch-lead").empty()) o.branch_lead = parse_real(flag("branch-lead"), "--branch-lead");
  if (cl.flags.count("branch-lead") && !(o.branch_lead >= 0))
    throw InputError("--branch-lead: '" + flag("branch-lead") + "' is not a time >= 0");
  o.replica_of = flag("replica-of");
  if (cl.flags.count("replica-of") && o.replica_of.empty()) throw InputError("--replica-of: give a name");
  const std::string dir = cl.output_dir.empty() ? "out/lammps_import" : cl.output_dir;
  OutputSet outputs(dir);
  for (const auto& [name, record] : dem::lammps::import_runs(config, o)) {
    dem::lammps::write_run_folder(record, dir + "/" + name);
    std::cout << "grainflow dem import lammps: " << record.rows.size() << " rows -> " << dir << "/" << name << "\n";
  }
  outputs.finish();
  return 0;
}

}  // namespace grainflow::app
