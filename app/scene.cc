#include "app/scene.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <mutex>
#include <set>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "common/budget.h"
#include "common/messages.h"
#include "common/prm_scan.h"
#include "app/scene_subsections.h"

namespace grainflow::app {

namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '/') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

std::string bound_text(double v) {
  if (v >= 1e299) return "inf";
  if (v <= -1e299) return "-inf";
  std::ostringstream s;
  s << v;
  return s.str();
}

std::unique_ptr<dealii::Patterns::PatternBase> make_pattern(const ParameterSpec& p) {
  using namespace dealii::Patterns;
  switch (p.kind) {
    case PatternKind::Double:
      if (p.allow_inf) return std::make_unique<Anything>();
      return std::make_unique<Double>(p.lower <= -1e299 ? Double::min_double_value : p.lower,
                                      p.upper >= 1e299 ? Double::max_double_value : p.upper);
    case PatternKind::Integer:
      return std::make_unique<Integer>(p.lower <= -1e299 ? Integer::min_int_value : int(p.lower),
                                       p.upper >= 1e299 ? Integer::max_int_value : int(p.upper));
    case PatternKind::Bool:
      return std::make_unique<Bool>();
    case PatternKind::Selection:
      return std::make_unique<Selection>(p.choices);
    case PatternKind::DoubleList:
      return std::make_unique<List>(Double(p.lower <= -1e299 ? Double::min_double_value : p.lower,
                                           p.upper >= 1e299 ? Double::max_double_value : p.upper),
                                    0, List::max_int_value, ",");
    case PatternKind::TextList:
    case PatternKind::Text:
      return std::make_unique<Anything>();
  }
  return std::make_unique<Anything>();
}

// Our own check of a value against its spec, so every error names the key the same way
// (ParameterHandler's messages are long and do not accept "inf").
void validate(const ParameterSpec& p, const std::string& where, const std::string& value) {
  auto check_range = [&](double v) {
    if (v >= p.lower && v <= p.upper) return;
    // The rule of the bound that was broken, the bound written as the number it is: beyond
    // +-1e299 it means "none" (inf in the help), but a value such as 1e308 still breaks it.
    std::ostringstream lo, hi;
    lo << p.lower, hi << p.upper;
    std::string rule;
    if (p.lower > -1e299 && p.upper < 1e299)
      rule = "must be in [" + lo.str() + ", " + hi.str() + "]";
    else if (v > p.upper)
      rule = "must be <= " + hi.str();
    else if (p.lower > 0 && p.lower <= 1e-299)
      rule = "must be > 0";
    else
      rule = "must be >= " + lo.str();
    throw InputError(where + " = " + elide(trim(value)) + ": " + rule);
  };
  switch (p.kind) {
    case PatternKind::Double: {
      const double v = parse_real(value, where);
      if (std::isinf(v) && !p.allow_inf) throw InputError(where + " = " + trim(value) + ": must be finite");
      if (!std::isinf(v)) check_range(v);
      break;
    }
    case PatternKind::Integer: {
      const std::string s = trim(value);
      char* end = nullptr;
      const long v = std::strtol(s.c_str(), &end, 10);
      if (s.empty() || end != s.c_str() + s.size()) throw InputError(where + " = " + elide(s) + ": not an integer");
      check_range(double(v));
      break;
    }
    case PatternKind::Bool: {
      const std::string s = trim(value);
      if (s != "true" && s != "false") throw InputError(where + " = " + elide(s) + ": must be true or false");
      break;
    }
    case PatternKind::Selection: {
      bool ok = false;
      for (const auto& c : split_list(p.choices, '|')) ok = ok || c == trim(value);
      if (!ok) throw InputError(where + " = " + elide(trim(value)) + ": must be one of " + p.choices);
      break;
    }
    case PatternKind::DoubleList:
      for (const auto& item : split_list(value))
        if (!item.empty()) check_range(parse_real(item, where));
      break;
    case PatternKind::Text:
    case PatternKind::TextList:
      break;
  }
}

// ParameterHandler's exception texts are verbose; pull out the gist for the user.
std::string gist(const std::exception& e) {
  std::string w = e.what();
  const auto pos = w.find("Additional information:");
  if (pos != std::string::npos) w = w.substr(pos + 23);
  const auto st = w.find("Stacktrace:");
  if (st != std::string::npos) w = w.substr(0, st);
  return trim(w);
}

}  // namespace

struct Scene::Impl {
  dealii::ParameterHandler prm;
};

// Each law's keys are declared in the subsection named after it (app/scene_subsections.h).
Scene::Scene(std::vector<SectionSpec> specs)
    : impl_(std::make_unique<Impl>()), specs_(split_subsections(specs)) {
  if (std::none_of(specs_.begin(), specs_.end(), [](const SectionSpec& s) { return s.path == "Budget"; }))
    specs_.push_back(budget_section());
  for (const auto& s : specs_) {
    const auto parts = split_path(s.path);
    for (const auto& p : parts) impl_->prm.enter_subsection(p);
    for (const auto& e : s.entries) {
      std::string doc = e.doc;
      if (e.kind == PatternKind::Double && e.allow_inf)
        doc += " (a number in [" + bound_text(e.lower) + ", " + bound_text(e.upper) + "] or inf)";
      impl_->prm.declare_entry(e.name, e.default_value, *make_pattern(e), doc);
    }
    for (std::size_t i = 0; i < parts.size(); ++i) impl_->prm.leave_subsection();
  }
  finish_loading();
}

Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;

void Scene::load(const std::string& file, const std::vector<std::string>& overrides) {
  std::string text;
  if (!file.empty()) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError("cannot read scene file " + file);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  load_from(text, file, overrides);
}

void Scene::load_text(const std::string& prm_text, const std::vector<std::string>& overrides) {
  load_from(prm_text, "scene", overrides);
}

namespace {

// Edit distance, for "did you mean" (keys are short).
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, diag + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1)});
      diag = up;
    }
  }
  return d[b.size()];
}

std::string suggestion(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t dd = distance(name, c);
    if (dd < best_d) best_d = dd, best = c;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

void warn_moved_key(const std::string& at, const std::string& path, const std::vector<std::string>& homes) {
  static std::mutex m;
  static std::set<std::string> warned;
  std::lock_guard<std::mutex> lock(m);
  if (!warned.insert(path).second) return;
  std::string to;
  for (const auto& h : homes) to += (to.empty() ? "" : " and ") + h + path.substr(path.rfind('/'));
  std::cerr << "grainflow: warning: " << at << path << " is now " << to << " (the flat spelling is deprecated)\n";
}

}  // namespace

const SectionSpec* Scene::find_section(const std::string& path) const {
  for (const auto& s : specs_)
    if (s.path == path) return &s;
  return nullptr;
}

void Scene::check_and_set(const std::string& section, const std::string& key, const std::string& value,
                          const std::string& at) {
  const std::string path = section.empty() ? key : section + "/" + key;
  const SectionSpec* sec = find_section(section);
  const ParameterSpec* entry = nullptr;
  if (sec)
    for (const auto& e : sec->entries)
      if (e.name == key) entry = &e;
  if (!entry && sec) {
    // A law's key written flat in its section, as before the split (deprecated): checked
    // under the name the scene wrote, then set in every law that declares it.
    const auto homes = moved_key_homes(specs_, section, key);
    if (!homes.empty()) {
      for (const auto& e : find_section(homes.front())->entries)
        if (e.name == key) entry = &e;
      try {
        validate(*entry, path, value);
      } catch (const InputError& e) {
        throw InputError(at + e.what());
      }
      for (const auto& h : homes) check_and_set(h, key, value, at);
      warn_moved_key(at, path, homes);
      return;
    }
  }
  if (!entry) {
    std::vector<std::string> names;
    if (sec)
      for (const auto& e : sec->entries) names.push_back(e.name);
    for (const auto& k : moved_keys(specs_, section)) names.push_back(k);
    throw InputError(at + path + " is not a parameter" +
                     (sec ? suggestion(key, names) : std::string(" (no section ") + elide(section) + ")"));
  }
  try {
    validate(*entry, path, value);
  } catch (const InputError& e) {
    throw InputError(at + e.what());
  }
  const auto parts = split_path(section);
  int entered = 0;
  try {
    for (const auto& p : parts) {
      impl_->prm.enter_subsection(p);
      ++entered;
    }
    impl_->prm.set(key, value);
  } catch (const std::exception& e) {
    for (int i = 0; i < entered; ++i) impl_->prm.leave_subsection();
    throw InputError(at + path + " = " + elide(value) + ": " + elide(gist(e), 200));
  }
  for (int i = 0; i < entered; ++i) impl_->prm.leave_subsection();
}

void Scene::load_from(const std::string& prm_text, const std::string& where,
                      const std::vector<std::string>& overrides) {
  locations_.clear();
  const std::string name = where.empty() ? "scene" : where;
  const PrmScan scan = scan_prm(prm_text, name);
  auto at = [&](int line) { return name + ":" + std::to_string(line) + ": "; };
  std::vector<std::string> known;
  for (const auto& s : specs_) known.push_back(s.path);
  for (const auto& sec : scan.sections) {
    bool ok = false;
    for (const auto& k : known) ok = ok || k == sec.path || k.compare(0, sec.path.size() + 1, sec.path + "/") == 0;
    if (!ok)
      throw InputError(at(sec.line) + "unknown subsection " + elide(sec.path) + suggestion(sec.path, known));
  }
  for (const auto& a : scan.assignments) {
    check_and_set(a.section, a.key, a.value, at(a.line));
    locations_[a.path()] = name + ":" + std::to_string(a.line);
  }
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos)
      throw InputError("-s " + elide(o) + ": not of the form Section/Key=value");
    const std::string path = trim(o.substr(0, eq)), value = trim(o.substr(eq + 1));
    auto parts = split_path(path);
    if (parts.empty()) throw InputError("-s " + elide(o) + ": names no key");
    const std::string key = parts.back();
    parts.pop_back();
    std::string section;
    for (const auto& p : parts) section += (section.empty() ? "" : "/") + p;
    check_and_set(section, key, value, "-s ");
    locations_[path] = "-s " + path;
  }
  finish_loading();
  remember_locations(locations_);
}

std::string Scene::locate(const std::string& key_path) const {
  const auto it = locations_.find(key_path);
  return it == locations_.end() ? std::string() : it->second;
}

namespace {
std::mutex& locations_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, std::string>& last_locations() {
  static std::map<std::string, std::string> l;
  return l;
}
}  // namespace

void remember_locations(const std::map<std::string, std::string>& locations) {
  std::lock_guard<std::mutex> lock(locations_mutex());
  for (const auto& [k, v] : locations) last_locations()[k] = v;
}

std::string locate_in_message(const std::string& message) {
  std::lock_guard<std::mutex> lock(locations_mutex());
  // The earliest (longest at a tie) key path the message names, if it was set in a file.
  std::size_t best = std::string::npos, best_len = 0;
  std::string where;
  for (const auto& [path, loc] : last_locations()) {
    if (loc.rfind("-s ", 0) == 0) continue;
    const auto pos = message.find(path);
    if (pos == std::string::npos) continue;
    if (pos < best || (pos == best && path.size() > best_len)) best = pos, best_len = path.size(), where = loc;
  }
  return where;
}

void Scene::finish_loading() {
  values_.clear();
  for (const auto& s : specs_) {
    const auto parts = split_path(s.path);
    for (const auto& p : parts) impl_->prm.enter_subsection(p);
    ParameterValues v(s.path);
    for (const auto& e : s.entries) {
      const std::string value = impl_->prm.get(e.name);
      validate(e, s.path + "/" + e.name, value);
      v.set(e.name, value);
    }
    for (std::size_t i = 0; i < parts.size(); ++i) impl_->prm.leave_subsection();
    values_[s.path] = v;
  }
  // Material holds the keys of the selected laws flat, as the laws read them.
  merge_selected_subsections(specs_, values_);
}

ParameterValues Scene::section(const std::string& path) const {
  const auto it = values_.find(path);
  if (it == values_.end()) throw InputError("scene has no subsection " + path);
  return it->second;
}

std::string Scene::reference() const {
  std::ostringstream out;
  impl_->prm.print_parameters(out, dealii::ParameterHandler::PRM);
  return out.str();
}

std::string Scene::used_parameters() const {
  std::ostringstream out;
  impl_->prm.print_parameters(out, dealii::ParameterHandler::ShortPRM);
  return out.str();
}

CommandLine parse_command_line(const std::vector<std::string>& args, const std::vector<std::string>& allowed_flags) {
  CommandLine c;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&](const std::string& what) -> std::string {
      if (i + 1 >= args.size()) throw InputError(a + " needs " + what);
      return args[++i];
    };
    if (a == "-h" || a == "--help") {
      c.help = true;
    } else if (a == "--print-parameters") {
      c.print_parameters = true;
    } else if (a == "--yes") {
      c.yes = true;
    } else if (a == "--dry-run") {
      c.dry_run = true;
    } else if (a == "-s" || a == "--set") {
      c.overrides.push_back(next("Section/Key=value"));
    } else if (a == "-o" || a == "--output") {
      c.output_dir = next("a directory");
    } else if (a.rfind("--", 0) == 0) {
      const auto eq = a.find('=');
      const std::string name = a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
      bool takes_value = false, known = false;
      for (const auto& f : allowed_flags) {
        if (f == name) known = true;
        if (f == name + "=") known = takes_value = true;
      }
      if (!known) throw InputError("unknown option " + elide(a));
      if (takes_value)
        c.flags[name] = eq == std::string::npos ? next("a value") : a.substr(eq + 1);
      else
        c.flags[name] = "true";
    } else if (a.size() > 1 && a[0] == '-') {
      throw InputError("unknown option " + elide(a));
    } else if (c.scene_file.empty() && a.size() > 4 && a.substr(a.size() - 4) == ".prm") {
      c.scene_file = a;
    } else {
      c.positional.push_back(a);
    }
  }
  return c;
}

std::string resolve_relative_to(const std::string& scene_file, const std::string& path) {
  if (path.empty() || path[0] == '/' || scene_file.empty()) return path;
  const auto slash = scene_file.find_last_of('/');
  if (slash == std::string::npos) return path;
  return scene_file.substr(0, slash + 1) + path;
}

std::string command_help(const std::string& usage, const std::string& description, const Scene& scene) {
  return "usage: " + usage + "\n\n" + description +
         "\n\noptions:\n"
         "  -s, --set Section/Key=value   override one parameter (repeatable)\n"
         "  -o, --output DIR              output directory\n"
         "  --print-parameters            print every parameter with its default and meaning\n"
         "  --dry-run                     print the run's estimate (steps, memory, files, time) and stop\n"
         "  --yes                         run even if the estimate exceeds subsection Budget\n"
         "  -h, --help                    this text\n\n"
         "parameters (defaults):\n" +
         scene.reference();
}

}  // namespace grainflow::app
