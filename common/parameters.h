// Plain-C++ description of a module's parameters. Libraries declare what they read
// (name, default, pattern, documentation with units) without including deal.II; the
// command-line layer turns these specs into ParameterHandler declarations and hands back
// the parsed values. One description serves the parser, the checker and --print-parameters.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace grainflow {

/// Error in user input (scene file, override, data file): the message names the culprit.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PatternKind { Double, Integer, Bool, Selection, Text, DoubleList, TextList };

struct ParameterSpec {
  std::string name;
  std::string default_value;
  PatternKind kind = PatternKind::Double;
  double lower = -1e300;  // bounds for Double / Integer (inclusive); "inf" allowed when upper is inf
  double upper = 1e300;
  std::string choices;  // "a|b|c" for Selection
  std::string doc;      // meaning and units
  bool allow_inf = false;  // Double accepts "inf"
  /// Non-empty for the keys of one implementation chosen by name (a law): scenes declare the
  /// key in subsection <section>/<subsection>, named after the choice (app/scene_subsections.h);
  /// the section's values hold it flat, as the implementation reads it.
  std::string subsection = "";
};

struct SectionSpec {
  std::string path;  // "Material" or "Material/Dense" (subsections separated by '/')
  std::vector<ParameterSpec> entries;
};

/// Values of one section after parsing: every key present, validated by its pattern.
class ParameterValues {
 public:
  ParameterValues() = default;
  explicit ParameterValues(std::string section) : section_(std::move(section)) {}

  void set(const std::string& key, const std::string& value) { values_[key] = value; }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::string& text(const std::string& key) const;
  double real(const std::string& key) const;      // accepts "inf"
  long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  std::vector<double> reals(const std::string& key) const;       // comma separated
  std::vector<std::string> texts(const std::string& key) const;  // comma separated
  const std::string& section() const { return section_; }
  const std::map<std::string, std::string>& all() const { return values_; }

 private:
  std::string where(const std::string& key) const;
  std::string section_;
  std::map<std::string, std::string> values_;
};

/// Parses a real number strictly (the whole string, "inf"/"-inf" accepted); throws InputError
/// naming `what` otherwise.
double parse_real(const std::string& s, const std::string& what);

std::vector<std::string> split_list(const std::string& s, char sep = ',');
std::string trim(const std::string& s);

}  // namespace grainflow
