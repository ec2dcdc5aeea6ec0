// Run-time selection by name (as ASPECT's material models): each implementation registers
// itself from its own .cc with a name, a one-line description, the parameters it reads and a
// factory. The parameter file says `set <selector> = <name>`; the allowed names come from here.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/parameters.h"

namespace grainflow {

template <typename Base>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Base>(const ParameterValues&)>;
  struct Entry {
    std::string name;
    std::string description;
    std::vector<ParameterSpec> parameters;
    Factory create;
  };

  static Registry& instance() {
    static Registry registry;
    return registry;
  }

  bool add(Entry entry) {
    const std::string key = entry.name;
    entries_[key] = std::move(entry);
    return true;
  }

  std::unique_ptr<Base> create(const std::string& name, const ParameterValues& values) const {
    const auto it = entries_.find(name);
    if (it == entries_.end())
      throw InputError("unknown " + std::string(Base::kind()) + " '" + name + "'; known: " + names("|"));
    return it->second.create(values);
  }

  const Entry& entry(const std::string& name) const {
    const auto it = entries_.find(name);
    if (it == entries_.end())
      throw InputError("unknown " + std::string(Base::kind()) + " '" + name + "'; known: " + names("|"));
    return it->second;
  }

  std::string names(const std::string& sep = "|") const {
    std::string out;
    for (const auto& [name, e] : entries_) out += (out.empty() ? "" : sep) + name;
    return out;
  }

  /// Union of every entry's parameters (first declaration of a key wins).
  std::vector<ParameterSpec> all_parameters() const {
    std::vector<ParameterSpec> out;
    for (const auto& [name, e] : entries_)
      for (const auto& p : e.parameters) {
        bool seen = false;
        for (const auto& q : out) seen = seen || q.name == p.name;
        if (!seen) out.push_back(p);
      }
    return out;
  }

  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::map<std::string, Entry> entries_;
};

}  // namespace grainflow

#define GRAINFLOW_CONCAT_INNER(a, b) a##b
#define GRAINFLOW_CONCAT(a, b) GRAINFLOW_CONCAT_INNER(a, b)
/// Registers an implementation from its .cc (the libraries are shared, so every object file's
/// static initialisers run).
#define GRAINFLOW_REGISTER(Base, ...)                                          \
  namespace {                                                                  \
  const bool GRAINFLOW_CONCAT(registered_, __LINE__) =                          \
      ::grainflow::Registry<Base>::instance().add(typename ::grainflow::Registry<Base>::Entry{__VA_ARGS__}); \
  }
