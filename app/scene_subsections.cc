#include "app/scene_subsections.h"

namespace grainflow::app {
namespace {

bool is_child(const std::string& path, const std::string& parent) {
  return path.size() > parent.size() + 1 && path.compare(0, parent.size() + 1, parent + "/") == 0 &&
         path.find('/', parent.size() + 1) == std::string::npos;
}

/// Whether `sub` is a subsection of `parent` named after a choice of one of its Selection keys.
bool is_choice_subsection(const SectionSpec& parent, const std::string& sub) {
  if (!is_child(sub, parent.path)) return false;
  const std::string name = sub.substr(parent.path.size() + 1);
  for (const auto& e : parent.entries)
    if (e.kind == PatternKind::Selection)
      for (const auto& c : split_list(e.choices, '|'))
        if (c == name) return true;
  return false;
}

}  // namespace

std::vector<SectionSpec> split_subsections(const std::vector<SectionSpec>& specs) {
  std::vector<SectionSpec> out;
  for (const auto& s : specs) {
    SectionSpec top{s.path, {}};
    std::vector<SectionSpec> subs;  // in order of first appearance
    for (const auto& e : s.entries) {
      if (e.subsection.empty()) {
        top.entries.push_back(e);
        continue;
      }
      const std::string path = s.path + "/" + e.subsection;
      auto it = subs.begin();
      while (it != subs.end() && it->path != path) ++it;
      if (it == subs.end()) it = subs.insert(subs.end(), SectionSpec{path, {}});
      ParameterSpec f = e;
      f.subsection.clear();
      it->entries.push_back(f);
    }
    out.push_back(top);
    out.insert(out.end(), subs.begin(), subs.end());
  }
  return out;
}

void merge_selected_subsections(const std::vector<SectionSpec>& specs, std::map<std::string, ParameterValues>& values) {
  for (const auto& s : specs) {
    auto top = values.find(s.path);
    if (top == values.end()) continue;
    std::vector<std::string> selected;
    for (const auto& e : s.entries)
      if (e.kind == PatternKind::Selection && top->second.has(e.name))
        selected.push_back(s.path + "/" + top->second.text(e.name));
    auto merge = [&](bool want_selected) {
      for (const auto& sub : specs) {
        if (!is_choice_subsection(s, sub.path)) continue;
        bool is_selected = false;
        for (const auto& p : selected) is_selected = is_selected || p == sub.path;
        if (is_selected != want_selected) continue;
        const auto v = values.find(sub.path);
        if (v == values.end()) continue;
        for (const auto& [k, value] : v->second.all())
          if (!top->second.has(k)) top->second.set(k, value);
      }
    };
    merge(true);
    merge(false);
  }
}

std::vector<std::string> moved_key_homes(const std::vector<SectionSpec>& specs, const std::string& section,
                                         const std::string& key) {
  std::vector<std::string> homes;
  const SectionSpec* parent = nullptr;
  for (const auto& s : specs)
    if (s.path == section) parent = &s;
  if (!parent) return homes;
  for (const auto& sub : specs)
    if (is_choice_subsection(*parent, sub.path))
      for (const auto& e : sub.entries)
        if (e.name == key) homes.push_back(sub.path);
  return homes;
}

std::vector<std::string> moved_keys(const std::vector<SectionSpec>& specs, const std::string& section) {
  std::vector<std::string> keys;
  for (const auto& parent : specs)
    if (parent.path == section)
      for (const auto& sub : specs)
        if (is_choice_subsection(parent, sub.path))
          for (const auto& e : sub.entries) keys.push_back(e.name);
  return keys;
}

}  // namespace grainflow::app
