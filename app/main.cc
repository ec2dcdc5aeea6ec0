// grainflow <command> [options]: see `grainflow --help`.
#include <exception>
#include <iostream>

#include "app/command.h"
#include "common/parameters.h"
#include "constitutive/model.h"

int main(int argc, char** argv) {
  using grainflow::app::commands;
  std::vector<std::string> args(argv + 1, argv + argc);
  auto usage = [] {
    std::cout << "grainflow: dense granular flow from DEM to continuum\n\n"
                 "usage: grainflow <command> [SCENE.prm] [-s Section/Key=value]... [-o DIR]\n\n"
                 "commands:\n";
    for (const auto& [name, c] : commands()) std::cout << "  " << name << std::string(12 - name.size(), ' ') << c.summary << "\n";
    std::cout << "\n`grainflow <command> --help` describes one command and its parameters.\n";
  };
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
  try {
    return it->second.run(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const grainflow::InputError& e) {
    std::cerr << "grainflow " << args[0] << ": input error: " << e.what() << "\n";
    return 2;
  } catch (const grainflow::constitutive::NumericalError& e) {
    std::cerr << "grainflow " << args[0] << ": numerical failure: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "grainflow " << args[0] << ": error: " << e.what() << "\n";
    return 1;
  }
}
