#include "common/parameters.h"

#include "common/messages.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace grainflow {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_list(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!trim(cur).empty() || !out.empty()) out.push_back(trim(cur));
  return out;
}

double parse_real(const std::string& raw, const std::string& what) {
  const std::string s = trim(raw);
  if (s == "inf" || s == "+inf" || s == "infinity") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  if (s.empty()) throw InputError(what + " is empty: expected a number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  const bool range = errno == ERANGE;
  // strtod also reads hexadecimal (0x1p3), which deal.II's pattern refuses: decimal only.
  const bool hex = s.find_first_of("xX") != std::string::npos;
  if (end != s.c_str() + s.size() || std::isnan(v) || hex) throw InputError(what + " = " + elide(s) + ": not a number");
  // strtod flags both ends of the range: beyond +-1.8e308 (returned as +-HUGE_VAL) and so close
  // to zero that the digits would be lost (below the smallest normal double, 2.2e-308).
  if (range)
    throw InputError(what + " = " + elide(s) +
                     (std::abs(v) >= 1 ? ": too large for a double (the largest is 1.8e308)"
                                       : ": too close to zero for a double (the smallest normal one is 2.2e-308; use 0 for zero)"));
  return v;
}

std::string ParameterValues::where(const std::string& key) const {
  return section_.empty() ? key : section_ + "/" + key;
}

const std::string& ParameterValues::text(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw InputError("parameter " + where(key) + " is not declared");
  return it->second;
}

double ParameterValues::real(const std::string& key) const { return parse_real(text(key), where(key)); }

long ParameterValues::integer(const std::string& key) const {
  const std::string s = trim(text(key));
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size())
    throw InputError(where(key) + " = " + elide(s) + ": not an integer");
  return v;
}

bool ParameterValues::boolean(const std::string& key) const {
  const std::string s = trim(text(key));
  if (s == "true" || s == "yes" || s == "1") return true;
  if (s == "false" || s == "no" || s == "0") return false;
  throw InputError(where(key) + " = " + elide(s) + ": must be true or false");
}

std::vector<double> ParameterValues::reals(const std::string& key) const {
  std::vector<double> out;
  for (const auto& item : split_list(text(key)))
    if (!item.empty()) out.push_back(parse_real(item, where(key)));
  return out;
}

std::vector<std::string> ParameterValues::texts(const std::string& key) const {
  std::vector<std::string> out;
  for (const auto& item : split_list(text(key)))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace grainflow
