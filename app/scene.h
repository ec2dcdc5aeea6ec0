// A scene: the parameter file of one subcommand, read with deal.II's ParameterHandler from
// the plain SectionSpecs the libraries declare, with `-s Section/Key=value` overrides.
// Unknown sections or keys, malformed numbers and out-of-range values are errors naming the key.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/parameters.h"

namespace grainflow::app {

/// Options every subcommand accepts.
struct CommandLine {
  std::string scene_file;               // first positional argument ending in .prm (may be empty)
  std::vector<std::string> positional;  // other positional arguments
  std::vector<std::string> overrides;   // -s "Section/Key=value"
  std::string output_dir;               // -o DIR
  bool help = false;                    // --help / -h
  bool print_parameters = false;        // --print-parameters
  bool yes = false;                     // --yes: run even if over the budget (common/budget.h)
  bool dry_run = false;                 // --dry-run: print the run's estimate and stop
  std::map<std::string, std::string> flags;  // other --name[=value] flags the command allows
};

/// Parses `args`; `allowed_flags` are the extra --flags (with "=" if they take a value).
CommandLine parse_command_line(const std::vector<std::string>& args, const std::vector<std::string>& allowed_flags = {});

class Scene {
 public:
  /// Every scene also has subsection Budget (common/budget.h), unless `specs` declare it.
  explicit Scene(std::vector<SectionSpec> specs);
  ~Scene();
  Scene(Scene&&) noexcept;

  /// Reads `file` (empty: defaults only) then applies the overrides in order.
  void load(const std::string& file, const std::vector<std::string>& overrides);
  /// Reads PRM text (for embedded defaults and tests).
  void load_text(const std::string& prm_text, const std::vector<std::string>& overrides);

  /// The validated values of one section ("Material", "Material/Dense").
  ParameterValues section(const std::string& path) const;

  /// "file:line" where `Section/Key` was set (or "-s Section/Key"), empty if it has its default.
  std::string locate(const std::string& key_path) const;

  /// Every parameter with its default, pattern and documentation, as a .prm file.
  std::string reference() const;
  /// The parameters in force (after file and overrides), as a .prm file.
  std::string used_parameters() const;

 private:
  void finish_loading();
  void load_from(const std::string& text, const std::string& where, const std::vector<std::string>& overrides);
  const SectionSpec* find_section(const std::string& path) const;
  void check_and_set(const std::string& section, const std::string& key, const std::string& value,
                     const std::string& at);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<SectionSpec> specs_;
  std::map<std::string, ParameterValues> values_;
  std::map<std::string, std::string> locations_;
};

/// The places of the keys of the scenes loaded so far in this process (Scene::load records
/// them), so that an error raised later by a module, naming `Section/Key`, is reported at
/// `file:line` (app/command.cc).
void remember_locations(const std::map<std::string, std::string>& locations);
/// "file:line" of the first key path named in `message` that was set in a scene file, or "".
std::string locate_in_message(const std::string& message);

/// A file named in a scene is relative to the scene file's directory (absolute paths and
/// scenes given only by overrides are left as they are).
std::string resolve_relative_to(const std::string& scene_file, const std::string& path);

/// Help text of a command: usage line, description and the parameter reference.
std::string command_help(const std::string& usage, const std::string& description, const Scene& scene);

}  // namespace grainflow::app
