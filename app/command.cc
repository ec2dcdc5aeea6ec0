#include "app/command.h"

#include "app/scene.h"

#include <iostream>
#include <new>

#include "common/io.h"
#include "common/messages.h"
#include "common/parameters.h"
#include "constitutive/model.h"

namespace grainflow::app {

std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> c;
  return c;
}

bool register_command(Command c) {
  commands()[c.name] = std::move(c);
  return true;
}

int run_reporting_errors(const Command& c, const std::vector<std::string>& args) {
  const std::string prefix = "grainflow " + c.name;
  auto report = [&](const std::string& what, int code) {
    std::cerr << format_error(prefix, what) << "\n";
    return code;
  };
  try {
    return c.run(args);
  } catch (const InputError& e) {
    // A module's check names the key; say where the scene set it.
    std::string what = e.what();
    const std::string where = locate_in_message(what);
    if (!where.empty() && what.find(where + ":") == std::string::npos) what = where + ": " + what;
    return report(what, 2);
  } catch (const constitutive::NumericalError& e) {
    return report(std::string("numerical failure: ") + e.what(), 3);
  } catch (const OutputError& e) {
    return report(e.what(), 4);
  } catch (const std::bad_alloc&) {
    return report("out of memory (see --dry-run for the run's estimate)", 1);
  } catch (const std::exception& e) {
    return report(e.what(), 1);
  }
}

}  // namespace grainflow::app
