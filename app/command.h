// Subcommands of the grainflow executable, registered by name from their own cmd_*.cc.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace grainflow::app {

struct Command {
  std::string name;
  std::string summary;
  std::function<int(const std::vector<std::string>& args)> run;  // args exclude the command name
};

std::map<std::string, Command>& commands();
bool register_command(Command c);

}  // namespace grainflow::app

#define GRAINFLOW_COMMAND(NAME, SUMMARY, FN) \
  namespace {                               \
  const bool registered_command = ::grainflow::app::register_command({NAME, SUMMARY, FN}); \
  }
