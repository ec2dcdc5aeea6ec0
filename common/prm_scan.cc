#include "common/prm_scan.h"

#include <map>

#include "common/messages.h"
#include "common/parameters.h"

namespace grainflow {

namespace {

// Text before an unescaped '#'; "\#" stands for '#'.
std::string strip_comment(const std::string& line) {
  std::string out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '#') {
      out += '#';
      ++i;
    } else if (line[i] == '#') {
      break;
    } else {
      out += line[i];
    }
  }
  return out;
}

bool starts_with_word(const std::string& s, const std::string& word) {
  return s.compare(0, word.size(), word) == 0 && (s.size() == word.size() || s[word.size()] == ' ' || s[word.size()] == '\t');
}

std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "/") + p;
  return out;
}

}  // namespace

PrmScan scan_prm(const std::string& text, const std::string& where) {
  PrmScan scan;
  std::vector<std::string> stack;
  std::vector<int> opened;
  std::map<std::string, int> seen;  // path -> line of its first set
  auto at = [&](int line) { return where + ":" + std::to_string(line) + ": "; };

  std::size_t pos = 0;
  int line_no = 0;
  while (pos <= text.size()) {
    // One statement: a physical line, continued by a trailing backslash.
    const int first = line_no + 1;
    std::string stmt;
    bool more = true;
    while (more && pos <= text.size()) {
      const std::size_t nl = text.find('\n', pos);
      std::string raw = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
      pos = nl == std::string::npos ? text.size() + 1 : nl + 1;
      ++line_no;
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();
      raw = strip_comment(raw);
      const std::string t = trim(raw);
      more = !t.empty() && t.back() == '\\';
      stmt += more ? t.substr(0, t.size() - 1) + " " : raw;
    }
    const std::string s = trim(stmt);
    if (s.empty()) continue;
    if (starts_with_word(s, "subsection")) {
      const std::string name = trim(s.substr(10));
      if (name.empty()) throw InputError(at(first) + "subsection without a name");
      stack.push_back(name);
      opened.push_back(first);
      scan.sections.push_back({join(stack), first});
    } else if (s == "end") {
      if (stack.empty()) throw InputError(at(first) + "'end' without an open subsection");
      stack.pop_back();
      opened.pop_back();
    } else if (starts_with_word(s, "set")) {
      const std::string rest = s.substr(3);
      const auto eq = rest.find('=');
      if (eq == std::string::npos)
        throw InputError(at(first) + "'" + elide(s) + "': expected set Key = value");
      PrmAssignment a;
      a.section = join(stack);
      a.key = trim(rest.substr(0, eq));
      a.value = trim(rest.substr(eq + 1));
      a.line = first;
      if (a.key.empty()) throw InputError(at(first) + "'" + elide(s) + "': no key before '='");
      const auto [it, fresh] = seen.emplace(a.path(), first);
      if (!fresh)
        throw InputError(at(first) + a.path() + " is set twice (first on line " + std::to_string(it->second) +
                         "); remove one of the two");
      scan.assignments.push_back(a);
    } else {
      throw InputError(at(first) + "'" + elide(s) + "' is not a statement (subsection NAME, set KEY = VALUE or end)");
    }
  }
  if (!stack.empty())
    throw InputError(at(opened.back()) + "subsection " + stack.back() +
                     " is not closed by 'end' (is the file complete?)");
  return scan;
}

}  // namespace grainflow
