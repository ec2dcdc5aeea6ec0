#include "app/command.h"

namespace grainflow::app {

std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> c;
  return c;
}

bool register_command(Command c) {
  commands()[c.name] = std::move(c);
  return true;
}

}  // namespace grainflow::app
