#include "app/scene.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <fstream>
#include <sstream>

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
    if (v < p.lower || v > p.upper)
      throw InputError(where + " = " + value + " is out of range [" + bound_text(p.lower) + ", " +
                       bound_text(p.upper) + "]");
  };
  switch (p.kind) {
    case PatternKind::Double: {
      const double v = parse_real(value, where);
      if (std::isinf(v) && !p.allow_inf) throw InputError(where + " does not accept inf");
      if (!std::isinf(v)) check_range(v);
      break;
    }
    case PatternKind::Integer: {
      const std::string s = trim(value);
      char* end = nullptr;
      const long v = std::strtol(s.c_str(), &end, 10);
      if (s.empty() || end != s.c_str() + s.size()) throw InputError(where + ": '" + s + "' is not an integer");
      check_range(double(v));
      break;
    }
    case PatternKind::Bool: {
      const std::string s = trim(value);
      if (s != "true" && s != "false") throw InputError(where + ": '" + s + "' is not true or false");
      break;
    }
    case PatternKind::Selection: {
      bool ok = false;
      for (const auto& c : split_list(p.choices, '|')) ok = ok || c == trim(value);
      if (!ok) throw InputError(where + ": '" + trim(value) + "' is not one of " + p.choices);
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

Scene::Scene(std::vector<SectionSpec> specs) : impl_(std::make_unique<Impl>()), specs_(std::move(specs)) {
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
    std::ifstream in(file);
    if (!in) throw InputError("cannot read scene file " + file);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  try {
    load_text(text, overrides);
  } catch (const InputError& e) {
    throw InputError((file.empty() ? std::string() : file + ": ") + e.what());
  }
}

void Scene::load_text(const std::string& prm_text, const std::vector<std::string>& overrides) {
  if (!trim(prm_text).empty()) {
    try {
      impl_->prm.parse_input_from_string(prm_text, "scene", false);
    } catch (const std::exception& e) {
      throw InputError(gist(e));
    }
  }
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos) throw InputError("override '" + o + "' is not of the form Section/Key=value");
    const std::string path = trim(o.substr(0, eq)), value = trim(o.substr(eq + 1));
    auto parts = split_path(path);
    if (parts.empty()) throw InputError("override '" + o + "' names no key");
    const std::string key = parts.back();
    parts.pop_back();
    int entered = 0;
    try {
      for (const auto& p : parts) {
        impl_->prm.enter_subsection(p);
        ++entered;
      }
      impl_->prm.set(key, value);
    } catch (const std::exception& e) {
      for (int i = 0; i < entered; ++i) impl_->prm.leave_subsection();
      throw InputError("override " + path + ": unknown key or invalid value '" + value + "' (" + gist(e) + ")");
    }
    for (int i = 0; i < entered; ++i) impl_->prm.leave_subsection();
  }
  finish_loading();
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
      if (!known) throw InputError("unknown option " + a);
      if (takes_value)
        c.flags[name] = eq == std::string::npos ? next("a value") : a.substr(eq + 1);
      else
        c.flags[name] = "true";
    } else if (a.size() > 1 && a[0] == '-') {
      throw InputError("unknown option " + a);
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
         "  -h, --help                    this text\n\n"
         "parameters (defaults):\n" +
         scene.reference();
}

}  // namespace grainflow::app
