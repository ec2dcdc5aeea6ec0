#include "dem/lammps/import.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_set>

#include "common/run_format.h"
#include "dem/contact/law.h"
#include "dem/lammps/contact_ages.h"
#include "dem/protocols.h"
#include "dem/scene.h"

namespace grainflow::dem::lammps {

namespace {

std::string where(const std::string& path, int line) { return path + ":" + std::to_string(line); }

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

double number(const std::string& token, const std::string& at) {
  try {
    std::size_t used = 0;
    const double v = std::stod(token, &used);
    if (used == token.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(at + ": '" + token + "' is not a finite number");
}

/// Where our column `name` is in `columns`: the map's column (sign -1 for a leading '-'), else
/// `name`, else `v_name`; -1 if absent.
int find_column(const std::vector<std::string>& columns, const std::map<std::string, std::string>& map,
                const std::string& name, double* sign, const std::string& file) {
  *sign = 1.0;
  std::vector<std::string> wanted = {name, "v_" + name};
  const auto m = map.find(name);
  if (m != map.end()) {
    std::string c = m->second;
    if (!c.empty() && c[0] == '-') *sign = -1.0, c = c.substr(1);
    wanted = {c};
  }
  for (const auto& w : wanted)
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == w) return int(k);
  if (m != map.end()) throw InputError(file + ": no column '" + m->second + "' (mapped to " + name + " by --map)");
  return -1;
}

struct Series {
  std::vector<double> t;
  std::vector<std::vector<double>> values;  // by our column
  bool has_gamma_dot = false, has_fabric = false;
};

const std::vector<std::string>& stress_names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (const auto& c : run_format::voigt_suffixes()) v.push_back("s" + c);
    for (const auto& c : run_format::voigt_suffixes()) v.push_back("k" + c);
    v.push_back("Z");
    return v;
  }();
  return n;
}

/// Our quantities from one fix ave/time file: the stress and Z (required), t or TimeStep x dt,
/// gamma_dot and the fabric if present.
Series read_series(const AveTimeTable& tab, const std::map<std::string, std::string>& map, double dt) {
  Series s;
  std::vector<std::string> names = stress_names();
  std::vector<int> idx;
  std::vector<double> sign(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    idx.push_back(find_column(tab.columns, map, names[k], &sign[k], tab.path));
    if (idx.back() < 0)
      throw InputError(tab.path + ": no column for " + names[k] + " (looked for '" + names[k] + "' and 'v_" + names[k] +
                       "'; name the column with --map " + names[k] + "=COLUMN, '-COLUMN' for a LAMMPS pressure)");
  }
  double sg = 1, st = 1;
  const int ig = find_column(tab.columns, map, "gamma_dot", &sg, tab.path);
  const int it = find_column(tab.columns, map, "t", &st, tab.path);
  const char* fab[6] = {"Axx", "Ayy", "Azz", "Axy", "Axz", "Ayz"};
  std::vector<int> ifab;
  std::vector<double> sfab(6);
  for (int a = 0; a < 6; ++a) ifab.push_back(find_column(tab.columns, map, fab[a], &sfab[std::size_t(a)], tab.path));
  const int nfab = int(std::count_if(ifab.begin(), ifab.end(), [](int i) { return i >= 0; }));
  if (nfab != 0 && nfab != 6) throw InputError(tab.path + ": the fabric needs all of Axx, Ayy, Azz, Axy, Axz, Ayz or none");
  s.has_fabric = nfab == 6;
  s.has_gamma_dot = ig >= 0;
  if (it < 0 && !(dt > 0))
    throw InputError(tab.path + ": no time column (t or v_t): Run/Time step must give the LAMMPS time step (not auto) to "
                     "turn TimeStep into time");
  for (const auto& r : tab.rows) {
    s.t.push_back(it >= 0 ? st * r[std::size_t(it)] : r[0] * dt);
    std::vector<double> v;
    for (std::size_t k = 0; k < names.size(); ++k) v.push_back(sign[k] * r[std::size_t(idx[k])]);
    v.push_back(ig >= 0 ? sg * r[std::size_t(ig)] : NAN);
    if (s.has_fabric)
      for (int a = 0; a < 6; ++a) v.push_back(sfab[std::size_t(a)] * r[std::size_t(ifab[std::size_t(a)])]);
    s.values.push_back(v);
  }
  for (std::size_t k = 1; k < s.t.size(); ++k)
    if (!(s.t[k] > s.t[k - 1]))
      throw InputError(tab.path + ": times must increase (row " + std::to_string(k + 1) + ", t = " + std::to_string(s.t[k]) + ")");
  return s;
}

/// The record of one run from its time series (rows of `s` with t <= t_end, then `tail`).
RunRecord make_record(const SceneConfig& scene, const std::vector<std::pair<double, std::vector<double>>>& rows,
                      bool has_gamma_dot, bool fabric, const std::string& sources) {
  RunRecord rec;
  rec.scene = scene;
  rec.scene.run.statistics = {"stress", "pressure"};
  if (fabric) rec.scene.run.statistics.push_back("fabric");
  const auto protocol = make_protocol(shear_values(scene.shear));
  rec.switch_time = protocol->switch_time();
  std::tie(rec.average_start, rec.average_end) = steady_window(scene, rec.switch_time);
  // LAMMPS's pair virial holds r_x f_y only, so the skew part of the contact stress is not
  // known: the import writes no sxy_skew column.
  rec.columns = stress_columns(rec.scene.run);
  rec.columns.erase(std::find(rec.columns.begin(), rec.columns.end(), "sxy_skew"));
  const auto& p = scene.particles;
  const double v_grains = double(p.number) * 4.0 / 3.0 * M_PI * std::pow(p.radius, 3);
  const double L = std::cbrt(v_grains / p.volume_fraction);
  rec.box = {L, L, L};
  rec.time_step = scene.run.time_step > 0 ? scene.run.time_step : time_step(scene);
  auto law = contact::make_law(contact_values(scene.contact));
  contact::LawSetup setup;
  setup.reference_reduced_mass = 0.5 * p.mass;
  setup.time_step = rec.time_step;
  law->setup(setup);
  rec.contact_time = law->contact_time(setup.reference_reduced_mass);
  rec.law_name = law->name();
  rec.law_parameters = law->parameters();
  rec.tau_f = law->tau_f();
  double strain = 0, t_prev = 0, g_prev = NAN;
  for (const auto& [t, v] : rows) {
    // gamma_dot from the file, else the scene's protocol; strain by the trapezoidal rule from
    // t = 0 (the rate before the first row taken as the first row's).
    const double g = has_gamma_dot ? v[13] : protocol->shear_rate(t);
    if (std::isnan(g_prev)) g_prev = g;
    strain += has_gamma_dot ? 0.5 * (g + g_prev) * (t - t_prev) : 0.0;
    if (!has_gamma_dot) {
      // The protocol's rate integrated exactly over (t_prev, t] (piecewise constant).
      const double ts = rec.switch_time;
      if (ts > t_prev && ts < t)
        strain += protocol->shear_rate(t_prev) * (ts - t_prev) + protocol->shear_rate(ts) * (t - ts);
      else
        strain += protocol->shear_rate(t_prev) * (t - t_prev);
    }
    std::vector<double> row = {t, g};
    row.insert(row.end(), v.begin(), v.begin() + 13);  // s.., k.., Z
    row.push_back(strain);
    const double pc = -(v[0] + v[1] + v[2]) / 3, pk = -(v[6] + v[7] + v[8]) / 3;
    row.insert(row.end(), {pc + pk, pc, pk});
    if (fabric) {
      const double A[6] = {v[14], v[15], v[16], v[17], v[18], v[19]};
      const auto inv = fabric_invariants(A);
      row.insert(row.end(), {A[0], A[1], A[2], A[3], A[4], A[5], inv[0], inv[1]});
    }
    rec.rows.push_back(row);
    t_prev = t, g_prev = g;
  }
  rec.performance = {{"engine", "lammps (imported)"}, {"sources", sources}};
  // The scene describes how the LAMMPS run was prepared (what makes runs replicas).
  rec.preparation = {{"protocol", scene.preparation.protocol}};
  return rec;
}

/// Contact ages over the snapshots of a dump local (first two entries of a row: the atom ids
/// of a touching pair; a column mapped as `force`: its normal force).
void add_ages(RunRecord& rec, const std::string& path, const std::map<std::string, std::string>& map) {
  const auto snaps = read_dump_local(path);
  const auto edges = AgeStatistics::default_edges(rec.contact_time, std::max(rec.average_end, 10 * rec.contact_time));
  rec.live_ages = AgeStatistics(edges);
  rec.lifetimes = AgeStatistics(edges);
  ContactAges tracker;
  auto in_window = [&](double t) { return t >= rec.average_start - 1e-12 && t <= rec.average_end + 1e-12; };
  for (const auto& s : snaps) {
    const double t = double(s.step) * rec.time_step;
    double sign = 1;
    const int ifo = find_column(s.columns, map, "force", &sign, path);
    if (s.columns.size() < 2) throw InputError(path + ": a dump local row needs the two atom ids first");
    std::vector<SeenContact> now;
    std::unordered_set<std::uint64_t> seen;
    for (const auto& e : s.entries) {
      const auto key = pair_key(e[0], e[1]);
      if (seen.insert(key).second) now.push_back({key, ifo >= 0 ? sign * e[std::size_t(ifo)] : 0.0});
    }
    tracker.check(t, now, in_window(t), &rec.lifetimes);
    if (in_window(t)) tracker.sample(t, now, rec.live_ages);
  }
  rec.scene.run.statistics.push_back("ages");
  rec.performance["ages_from"] = path;
  rec.performance["ages_snapshot_interval"] =
      snaps.size() > 1 ? double(snaps[1].step - snaps[0].step) * rec.time_step : 0.0;
}

}  // namespace

AveTimeTable read_ave_time(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read '" + path + "' (the fix ave/time file)");
  AveTimeTable t;
  t.path = path;
  std::string line, last_comment;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto w = words(line);
    if (w.empty()) continue;
    if (w[0][0] == '#') {
      last_comment = line;
      continue;
    }
    if (t.columns.empty()) {
      auto h = words(last_comment.substr(last_comment.find('#') + 1));
      if (h.empty() || h[0] != "TimeStep")
        throw InputError(where(path, n) + ": no '# TimeStep ...' header before the data (a fix ave/time file of mode scalar)");
      for (const auto& c : h)
        if (c == "Number-of-rows")
          throw InputError(where(path, n) + ": a fix ave/time file of mode vector; write the scalars (mode scalar)");
      t.columns = h;
    }
    if (w.size() != t.columns.size())
      throw InputError(where(path, n) + ": " + std::to_string(w.size()) + " values, the header names " +
                       std::to_string(t.columns.size()));
    std::vector<double> r;
    for (const auto& x : w) r.push_back(number(x, where(path, n)));
    t.rows.push_back(r);
  }
  if (t.rows.empty()) throw InputError(path + ": no data rows");
  return t;
}

std::vector<LocalSnapshot> read_dump_local(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read '" + path + "' (the dump local file)");
  std::vector<LocalSnapshot> out;
  std::string line;
  int n = 0;
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) throw InputError(path + ": ends inside a snapshot (expected " + what + ")");
    ++n;
  };
  while (std::getline(in, line)) {
    ++n;
    if (words(line).empty()) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) throw InputError(where(path, n) + ": expected 'ITEM: TIMESTEP'");
    LocalSnapshot s;
    next("the time step");
    s.step = long(number(words(line).at(0), where(path, n)));
    next("ITEM: NUMBER OF ENTRIES");
    if (line.rfind("ITEM: NUMBER OF ENTRIES", 0) != 0) throw InputError(where(path, n) + ": expected 'ITEM: NUMBER OF ENTRIES'");
    next("the number of entries");
    const long count = long(number(words(line).at(0), where(path, n)));
    next("ITEM: BOX BOUNDS");
    if (line.rfind("ITEM: BOX BOUNDS", 0) != 0) throw InputError(where(path, n) + ": expected 'ITEM: BOX BOUNDS'");
    for (int k = 0; k < 3; ++k) next("a box bound");
    next("ITEM: ENTRIES");
    if (line.rfind("ITEM: ENTRIES", 0) != 0) throw InputError(where(path, n) + ": expected 'ITEM: ENTRIES'");
    s.columns = words(line.substr(13));
    for (long e = 0; e < count; ++e) {
      next("an entry");
      const auto w = words(line);
      if (w.size() != s.columns.size())
        throw InputError(where(path, n) + ": " + std::to_string(w.size()) + " values, ITEM: ENTRIES names " +
                         std::to_string(s.columns.size()));
      std::vector<double> r;
      for (const auto& x : w) r.push_back(number(x, where(path, n)));
      s.entries.push_back(r);
    }
    if (!out.empty() && s.step <= out.back().step)
      throw InputError(where(path, n) + ": time steps must increase (" + std::to_string(s.step) + " after " +
                       std::to_string(out.back().step) + ")");
    out.push_back(std::move(s));
  }
  if (out.empty()) throw InputError(path + ": no snapshots");
  return out;
}

std::map<std::string, RunRecord> import_runs(const SceneConfig& scene, const ImportOptions& o) {
  if (o.stress_file.empty()) throw InputError("import lammps: --stress FILE (the fix ave/time file) is required");
  const double dt = scene.run.time_step;
  const Series steady = read_series(read_ave_time(o.stress_file), o.map, dt);
  std::map<std::string, RunRecord> out;
  auto rows_of = [](const Series& s, double t_from, double t_to) {
    std::vector<std::pair<double, std::vector<double>>> r;
    for (std::size_t k = 0; k < s.t.size(); ++k)
      if (s.t[k] > t_from && s.t[k] <= t_to) r.push_back({s.t[k], s.values[k]});
    return r;
  };
  SceneConfig steady_scene = scene;
  if (!o.branches.empty()) steady_scene.shear.protocol = "steady";
  steady_scene.shear.end_time = steady.t.back();
  auto& st = out["steady"] = make_record(steady_scene, rows_of(steady, -1.0, INFINITY), steady.has_gamma_dot,
                                         steady.has_fabric, o.stress_file);
  if (!o.contacts_file.empty()) add_ages(st, o.contacts_file, o.map);
  const double ts = scene.shear.switch_time;
  for (const auto& [kind, file] : o.branches) {
    if (kind == "steady") throw InputError("--branch steady=...: a branch is what follows the restart (reversal, cessation, ...)");
    const Series b = read_series(read_ave_time(file), o.map, dt);
    if (steady.t.back() < ts - 1e-9 * std::max(1.0, ts) - (steady.t.size() > 1 ? steady.t[1] - steady.t[0] : 0.0))
      throw InputError(o.stress_file + " ends at t = " + std::to_string(steady.t.back()) + ", before the restart at Shear/Switch time = " +
                       std::to_string(ts));
    // The branch continues the step count of the restart: its first row may be the restart
    // step itself (fix ave/time writes it again), which the steady file already has.
    const double spacing = b.t.size() > 1 ? b.t[1] - b.t[0] : 0.0;
    if (b.t.front() < ts - 0.5 * spacing - 1e-9 * std::max(1.0, ts))
      throw InputError(file + ": the branch starts at t = " + std::to_string(b.t.front()) +
                       ", not at or after the restart at Shear/Switch time = " + std::to_string(ts) +
                       " (the branch continues the step count of the restart file)");
    if (b.has_fabric != steady.has_fabric || b.has_gamma_dot != steady.has_gamma_dot)
      throw InputError(file + ": the branch file has other columns than " + o.stress_file);
    SceneConfig bs = scene;
    bs.shear.protocol = kind;
    bs.shear.end_time = b.t.back();
    const double from = o.branch_lead >= 0 ? ts - o.branch_lead - 1e-9 * std::max(1.0, ts) : -1.0;
    auto rows = rows_of(steady, from, ts);
    const auto tail = rows_of(b, ts, INFINITY);
    rows.insert(rows.end(), tail.begin(), tail.end());
    if (rows.empty()) throw InputError(file + ": no rows after the restart at Shear/Switch time = " + std::to_string(ts));
    auto& rec = out[kind] = make_record(bs, rows, steady.has_gamma_dot, steady.has_fabric, o.stress_file + " + " + file);
    if (o.branch_lead >= 0) {
      rec.initial_state = "steady";
      // The steady window inside the lead (all of it unless Run/Average start says more).
      rec.average_start = std::max(rec.average_start, rows.front().first);
      if (!(rec.average_end > rec.average_start)) rec.average_start = rows.front().first;
    }
  }
  for (auto& [name, rec] : out) rec.replica_of = o.replica_of.empty() ? "" : o.replica_of;
  return out;
}

}  // namespace grainflow::dem::lammps
