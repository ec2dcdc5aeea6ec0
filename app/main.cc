// grainflow <command> [options]: see `grainflow --help`.
#include <iostream>

#include "app/command.h"
#include "common/version.h"

int main(int argc, char** argv) {
  using grainflow::app::commands;
  std::vector<std::string> args(argv + 1, argv + argc);
  auto usage = [] {
    std::cout << "grainflow: dense granular flow from DEM to continuum\n\n"
                 "usage: grainflow <command> [SCENE.prm] [-s Section/Key=value]... [-o DIR] [--dry-run] [--yes]\n"
                 "       grainflow --version\n\n"
                 "commands:\n";
    for (const auto& [name, c] : commands()) std::cout << "  " << name << std::string(12 - name.size(), ' ') << c.summary << "\n";
    std::cout << "\n`grainflow <command> --help` describes one command and its parameters.\n";
  };
  if (!args.empty() && (args[0] == "--version" || args[0] == "version")) {
    std::cout << "grainflow " << grainflow::version() << " (git " << grainflow::git_revision() << ")\n";
    return 0;
  }
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    usage();
    return args.empty() ? 2 : 0;
  }
  const auto it = commands().find(args[0]);
  if (it == commands().end()) {
    std::cerr << "grainflow: unknown command '" << args[0] << "'\n";
    usage();
    return 2;
  }
  return grainflow::app::run_reporting_errors(it->second, std::vector<std::string>(args.begin() + 1, args.end()));
}
