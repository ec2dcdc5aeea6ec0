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

/// Runs `c`, turning every exception into one message on stderr (common/messages.h) and an
/// exit code: 2 input error, 3 numerical failure, 4 output could not be written, 1 other.
int run_reporting_errors(const Command& c, const std::vector<std::string>& args);

}  // namespace grainflow::app

#define GRAINFLOW_COMMAND(NAME, SUMMARY, FN) \
  namespace {                               \
  const bool registered_command = ::grainflow::app::register_command({NAME, SUMMARY, FN}); \
  }
