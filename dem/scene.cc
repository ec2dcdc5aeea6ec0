#include "dem/scene.h"

#include <cmath>
#include <sstream>

#include "dem/contact/law.h"
#include "dem/protocols.h"

namespace grainflow::dem {

namespace {
std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace

const std::vector<std::string>& known_statistics() {
  static const std::vector<std::string> k = {"stress", "pressure", "fabric", "groups", "ages", "energy"};
  return k;
}

bool wants(const RunConfig& r, const std::string& statistic) {
  for (const auto& s : r.statistics)
    if (s == statistic) return true;
  return false;
}

std::vector<SectionSpec> declare_scene_sections() {
  using K = PatternKind;
  std::vector<SectionSpec> s;
  s.push_back({"Particles",
               {{"Number", "864", K::Integer, 2, 1e8, "", "number of spheres (FCC start: 4 n^3 fills the lattice exactly)"},
                {"Radius", "1", K::Double, 1e-12, 1e300, "", "mean radius a (length unit)"},
                {"Mass", "1", K::Double, 1e-300, 1e300, "", "mass of a sphere of radius Radius (masses scale with volume)"},
                {"Polydispersity", "0", K::Double, 0, 0.5, "",
                 "half-width of the uniform diameter distribution, relative: d in d (1 +- p)"},
                {"Volume fraction", "0.6", K::Double, 1e-6, 1, "", "solid volume fraction phi of the periodic box"}}});
  s.push_back({"Contact",
               {{"Law", "parallel", K::Selection, 0, 0, contact::LawRegistry::instance().names("|"),
                 "parallel: dry (spring + dashpot, Coulomb tangential spring); serial: lubricated Maxwell element"},
                {"Normal stiffness", "40000", K::Double, 1e-300, 1e300, "", "K_n (force/length)"},
                {"Restitution", "0.8", K::Double, 0, 1, "",
                 "binary-collision restitution e of two reference spheres; sets the dashpot (parallel) or tau_f = R/K (serial)"},
                {"Tangential stiffness ratio", "0.285714285714", K::Double, 0, 1e6, "", "K_t / K_n (parallel)"},
                {"Friction", "0.3", K::Double, 0, 1e6, "", "Coulomb friction coefficient mu (parallel; 0: no rotations)"}}});
  s.push_back({"Shear", shear_history_parameters(shear_keys())});
  s.push_back({"Run",
               {{"Time step", "auto", K::Text, 0, 0, "", "auto (= t_c/50 of the smallest pair) or a number <= t_c/10"},
                {"Seed", "1", K::Integer, 0, 2147483647, "", "random seed of the initial state"},
                {"Sample interval", "0.1", K::Double, 1e-300, 1e300, "", "time between rows of stress.csv"},
                {"Statistics", "stress, pressure, ages", K::TextList, 0, 0, "",
                 "what to measure: stress (always), pressure, fabric, groups, ages, energy"},
                {"Checkpoint interval", "0", K::Double, 0, 1e300, "", "simulated time between checkpoints (0: none)"},
                {"Average start", "auto", K::Text, 0, 0, "",
                 "start of the steady window for the averages in summary.json (auto: see docs/dem.md)"},
                {"Average end", "auto", K::Text, 0, 0, "", "end of the steady window (auto)"},
                {"Initial fluctuation", "auto", K::Text, 0, 0, "",
                 "rms of the random part of the initial velocities per component (auto: 0.1 |gamma_dot| d)"},
                {"Skin", "0.3", K::Double, 0.01, 10, "", "Verlet-list skin in mean diameters"},
                {"Contact shell", "0.05", K::Double, 0, 10, "",
                 "the force loop visits only the list's pairs closer than a_i + a_j + this (mean diameters, at most the skin; 0: every pair); the same forces bit for bit, fewer distance tests"},
                {"Engine", "grainflow", K::Selection, 0, 0, "grainflow|lammps",
                 "grainflow: the embedded engine; lammps: the same scene through LAMMPS (serial or under mpirun; "
                 "docs/lammps.md says what it cannot run)"},
                {"Seeds", "", K::Text, 0, 0, "",
                 "an ensemble: seeds as a range (1..12) or a list (1, 4, 9); one output folder DIR/seed<S> each and "
                 "DIR/ensemble.csv, DIR/ensemble_steady.csv (mean and standard error over the seeds); empty: the one Seed"},
                {"Sort", "true", K::Bool, 0, 0, "",
                 "re-sort the particles in space at neighbour-list rebuilds (memory locality; ids and outputs unaffected "
                 "but for round-off)"},
                {"Threads", "0", K::Integer, 0, 256, "",
                 "threads of every O(N) phase (forces, neighbour list, integration); 0: all the process may use "
                 "(OMP_NUM_THREADS, else its cores). A run repeats bit for bit for a given count; counts differ by round-off"}}});
  s.push_back({"Preparation",
               {{"Protocol", "lattice", K::Selection, 0, 0, "lattice|unjammed|jammed",
                 "packing the shear starts from: lattice (FCC at the target, perturbed); unjammed (random gas "
                 "compressed without friction, then friction switched on); jammed (compressed with the scene's friction)"},
                {"Start volume fraction", "0.3", K::Double, 1e-6, kFccPacking, "",
                 "unjammed/jammed: volume fraction of the loose random gas, below Particles/Volume fraction"},
                {"Mixing time", "250", K::Double, 0, 1e300, "",
                 "unjammed/jammed: gas phase at the start volume fraction that melts the start lattice, in contact times t_c"},
                {"Compression time", "200", K::Double, 1, 1e300, "",
                 "unjammed/jammed: duration of the isotropic compression to the target, in contact times t_c"},
                {"Relaxation time", "2000", K::Double, 0, 1e300, "",
                 "unjammed/jammed: longest damped relaxation at the target, in contact times t_c (ends earlier at rest)"},
                {"Kinetic energy threshold", "1e-20", K::Double, 0, 1e300, "",
                 "unjammed/jammed: at rest when the mean kinetic energy per particle, plus the energy the unbalanced force gives a particle in one t_c (|F|^2 t_c^2 / 2m), is below this times K_n d^2"}}});
  return s;
}

namespace {
double auto_or_real(const ParameterValues& v, const std::string& key, double auto_value) {
  const std::string t = trim(v.text(key));
  if (t == "auto") return auto_value;
  return v.real(key);
}
}  // namespace

std::vector<unsigned long> parse_seeds(const std::string& text) {
  std::vector<unsigned long> out;
  const std::string t = trim(text);
  if (t.empty()) return out;
  auto number = [&](const std::string& w) {
    const std::string v = trim(w);
    std::size_t used = 0;
    long x = -1;
    try {
      x = std::stol(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (v.empty() || used != v.size() || x < 0 || x > 2147483647)
      throw InputError("Run/Seeds = '" + text + "': '" + v + "' is not a seed (0 ... 2147483647); give a range 1..12 or a list 1, 4, 9");
    return (unsigned long)x;
  };
  const auto dots = t.find("..");
  if (dots != std::string::npos) {
    const unsigned long a = number(t.substr(0, dots)), b = number(t.substr(dots + 2));
    if (b < a) throw InputError("Run/Seeds = '" + text + "': the range is empty");
    for (unsigned long s = a; s <= b; ++s) out.push_back(s);
    return out;
  }
  std::stringstream ls(t);
  std::string w;
  while (std::getline(ls, w, ',')) out.push_back(number(w));
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = i + 1; j < out.size(); ++j)
      if (out[i] == out[j]) throw InputError("Run/Seeds = '" + text + "': seed " + std::to_string(out[i]) + " twice");
  return out;
}

SceneConfig parse_scene(const std::function<ParameterValues(const std::string&)>& section) {
  SceneConfig c;
  const auto p = section("Particles");
  c.particles.number = p.integer("Number");
  c.particles.radius = p.real("Radius");
  c.particles.mass = p.real("Mass");
  c.particles.polydispersity = p.real("Polydispersity");
  c.particles.volume_fraction = p.real("Volume fraction");
  const auto k = section("Contact");
  c.contact.law = trim(k.text("Law"));
  c.contact.normal_stiffness = k.real("Normal stiffness");
  c.contact.restitution = k.real("Restitution");
  c.contact.tangential_ratio = k.real("Tangential stiffness ratio");
  c.contact.friction = k.real("Friction");
  const ShearHistory h = parse_shear_history(section("Shear"), shear_keys());
  c.shear.protocol = h.kind;
  c.shear.shear_rate = h.shear_rate;
  c.shear.switch_time = h.switch_time;
  c.shear.end_time = h.end_time;
  c.shear.amplitude = h.amplitude;
  c.shear.frequency = h.frequency;
  c.shear.rotation_angle = h.rotation_angle;
  c.shear.rate_factor = h.rate_factor;
  c.shear.history_file = h.history_file;
  const auto r = section("Run");
  c.run.time_step = auto_or_real(r, "Time step", 0.0);
  if (trim(r.text("Time step")) != "auto" && !(c.run.time_step > 0))
    throw InputError("Run/Time step = " + r.text("Time step") + " must be auto or positive");
  c.run.seed = (unsigned long)r.integer("Seed");
  c.run.sample_interval = r.real("Sample interval");
  c.run.statistics.clear();
  for (const auto& name : r.texts("Statistics"))
    if (!name.empty()) c.run.statistics.push_back(name);
  c.run.checkpoint_interval = r.real("Checkpoint interval");
  c.run.average_start = auto_or_real(r, "Average start", -1.0);
  c.run.average_end = auto_or_real(r, "Average end", -1.0);
  c.run.skin = r.real("Skin");
  c.run.contact_shell = r.real("Contact shell");
  c.run.initial_fluctuation = auto_or_real(r, "Initial fluctuation", -1.0);
  c.run.threads = int(r.integer("Threads"));
  c.run.sort = r.boolean("Sort");
  c.run.seeds = parse_seeds(r.text("Seeds"));
  c.run.engine = trim(r.text("Engine"));
  const auto q = section("Preparation");
  c.preparation.protocol = trim(q.text("Protocol"));
  c.preparation.start_volume_fraction = q.real("Start volume fraction");
  c.preparation.mixing_time = q.real("Mixing time");
  c.preparation.compression_time = q.real("Compression time");
  c.preparation.relaxation_time = q.real("Relaxation time");
  c.preparation.kinetic_energy_threshold = q.real("Kinetic energy threshold");
  validate(c);
  return c;
}

ParameterValues contact_values(const ContactConfig& c) {
  ParameterValues v("Contact");
  v.set("Law", c.law);
  v.set("Normal stiffness", num(c.normal_stiffness));
  v.set("Restitution", num(c.restitution));
  v.set("Tangential stiffness ratio", num(c.tangential_ratio));
  v.set("Friction", num(c.friction));
  return v;
}

ShearHistory shear_history(const ShearConfig& s) {
  ShearHistory h;
  h.kind = s.protocol;
  h.shear_rate = s.shear_rate;
  h.switch_time = s.switch_time;
  h.end_time = s.end_time;
  h.amplitude = s.amplitude;
  h.frequency = s.frequency;
  h.rotation_angle = s.rotation_angle;
  h.rate_factor = s.rate_factor;
  h.history_file = s.history_file;
  return h;
}

ParameterValues shear_values(const ShearConfig& s) { return shear_history_values(shear_history(s), shear_keys()); }

double min_diameter(const ParticlesConfig& p) { return 2 * p.radius * (1 - p.polydispersity); }
double max_diameter(const ParticlesConfig& p) { return 2 * p.radius * (1 + p.polydispersity); }
double mass_of(const ParticlesConfig& p, double a) { return p.mass * std::pow(a / p.radius, 3); }

double shortest_contact_time(const SceneConfig& s) {
  auto law = contact::make_law(contact_values(s.contact));
  contact::LawSetup setup;
  setup.reference_reduced_mass = 0.5 * s.particles.mass;
  law->setup(setup);
  const double m_small = mass_of(s.particles, 0.5 * min_diameter(s.particles));
  return law->contact_time(0.5 * m_small);
}

double time_step(const SceneConfig& s) {
  return s.run.time_step > 0 ? s.run.time_step : shortest_contact_time(s) / 50;
}

void validate(const SceneConfig& s) {
  const auto& p = s.particles;
  if (p.number < 2) throw InputError("Particles/Number = " + std::to_string(p.number) + " must be at least 2");
  if (!(p.radius > 0) || !(p.mass > 0)) throw InputError("Particles/Radius and Particles/Mass must be positive");
  if (!(p.polydispersity >= 0 && p.polydispersity < 1))
    throw InputError("Particles/Polydispersity = " + fmt(p.polydispersity) + " must be in [0, 1)");
  const double phi = p.volume_fraction;
  if (!(phi > 0)) throw InputError("Particles/Volume fraction = " + fmt(phi) + " must be positive");
  if (phi > kFccPacking)
    throw InputError("Particles/Volume fraction = " + fmt(phi) + " is above the densest packing of spheres (FCC, " +
                     fmt(kFccPacking) + "): it cannot be packed");
  // The start lattice holds spheres of the largest diameter without overlap only up to
  // phi_FCC * <d^3> / d_max^3; beyond that a looser lattice is compressed, which cannot go
  // past random close packing.
  const double q = p.polydispersity;
  const double mean_d3 = (std::pow(1 + q, 4) - std::pow(1 - q, 4)) / (8 * q > 0 ? 8 * q : 1);  // <(d/d0)^3>
  const double d3 = q > 0 ? mean_d3 : 1.0;
  const double phi_lattice = kFccPacking * d3 / std::pow(1 + q, 3);
  if (q > 0 && phi > phi_lattice && phi > kRandomClosePacking)
    throw InputError("Particles/Polydispersity = " + fmt(q) + " at Particles/Volume fraction = " + fmt(phi) +
                     ": the largest spheres (diameter " + fmt(max_diameter(p)) +
                     ") overlap on the FCC start lattice (it holds this spread only up to phi = " + fmt(phi_lattice) +
                     ") and compression beyond random close packing (" + fmt(kRandomClosePacking) +
                     ") is not possible; lower the spread or the volume fraction");
  // Contact law (unknown names are reported by the registry naming the law).
  const auto& c = s.contact;
  if (!(c.normal_stiffness > 0)) throw InputError("Contact/Normal stiffness must be positive");
  if (!(c.restitution > 0 && c.restitution <= 1))
    throw InputError("Contact/Restitution = " + fmt(c.restitution) + " must be in (0, 1]");
  if (c.law != "parallel" && c.law != "serial" && !contact::LawRegistry::instance().entries().count(c.law))
    throw InputError("Contact/Law = '" + c.law + "' is not one of " + contact::LawRegistry::instance().names("|"));
  // Shear.
  if (!ProtocolRegistry::instance().entries().count(s.shear.protocol))
    throw InputError("Shear/Protocol = '" + s.shear.protocol + "' is not one of " + ProtocolRegistry::instance().names("|"));
  if (!(s.shear.end_time > 0)) throw InputError("Shear/End time must be positive");
  if (s.shear.protocol == "file" && s.shear.history_file.empty())
    throw InputError("Shear/History file must name a file for Protocol = file");
  // The kinds added with the shared definition are checked by it (switch inside the run,
  // Rate factor and Rotation angle admissible); the older ones keep their looser checks.
  if (s.shear.protocol == "rate_step" || s.shear.protocol == "rotation") check_shear_history(shear_history(s.shear), "Shear");
  // Run.
  for (const auto& st : s.run.statistics) {
    bool ok = false;
    for (const auto& k : known_statistics()) ok = ok || k == st;
    if (!ok) {
      std::string list;
      for (const auto& k : known_statistics()) list += (list.empty() ? "" : ", ") + k;
      throw InputError("Run/Statistics: unknown statistic '" + st + "' (known: " + list + ")");
    }
  }
  const double tc = shortest_contact_time(s);
  if (s.run.time_step > 0 && s.run.time_step > tc / 10)
    throw InputError("Run/Time step = " + fmt(s.run.time_step) + " cannot resolve a contact: the shortest binary contact time is t_c = " +
                     fmt(tc) + " and the step must be at most t_c/10 = " + fmt(tc / 10) + " (auto uses t_c/50)");
  const double dt = time_step(s);
  if (!(s.run.sample_interval >= dt))
    throw InputError("Run/Sample interval = " + fmt(s.run.sample_interval) + " is shorter than the time step " + fmt(dt));
  if (s.run.checkpoint_interval < 0) throw InputError("Run/Checkpoint interval must be >= 0");
  if (!(s.run.skin > 0)) throw InputError("Run/Skin must be positive");
  if (s.run.threads < 0 || s.run.threads > 256)
    throw InputError("Run/Threads = " + std::to_string(s.run.threads) + " must be 0 (all available) or 1 ... 256");
  // Preparation.
  const auto& pr = s.preparation;
  if (pr.protocol != "lattice" && pr.protocol != "unjammed" && pr.protocol != "jammed")
    throw InputError("Preparation/Protocol = '" + pr.protocol + "' is not one of lattice|unjammed|jammed");
  if (pr.protocol != "lattice") {
    if (!(pr.start_volume_fraction > 0 && pr.start_volume_fraction < phi))
      throw InputError("Preparation/Start volume fraction = " + fmt(pr.start_volume_fraction) +
                       " must be positive and below Particles/Volume fraction = " + fmt(phi) +
                       " (the packing is compressed from it)");
    if (pr.start_volume_fraction > phi_lattice)
      throw InputError("Preparation/Start volume fraction = " + fmt(pr.start_volume_fraction) +
                       ": the largest spheres overlap on the FCC start lattice above phi = " + fmt(phi_lattice));
    // An isotropic compression cannot pass random close packing without crystallising.
    if (phi > kRandomClosePacking)
      throw InputError("Particles/Volume fraction = " + fmt(phi) + " is above random close packing (" +
                       fmt(kRandomClosePacking) + "): Preparation/Protocol = " + pr.protocol +
                       " compresses a random packing, which jams before; use Protocol = lattice");
    if (!(pr.mixing_time >= 0) || !std::isfinite(pr.mixing_time))
      throw InputError("Preparation/Mixing time = " + fmt(pr.mixing_time) + " must be finite and >= 0");
    if (!(pr.compression_time >= 1) || !std::isfinite(pr.compression_time))
      throw InputError("Preparation/Compression time = " + fmt(pr.compression_time) +
                       " must be finite and at least 1 contact time (a faster compression cannot be resolved)");
    if (!(pr.relaxation_time >= 0) || !std::isfinite(pr.relaxation_time))
      throw InputError("Preparation/Relaxation time = " + fmt(pr.relaxation_time) + " must be finite and >= 0");
    if (!(pr.kinetic_energy_threshold >= 0))
      throw InputError("Preparation/Kinetic energy threshold = " + fmt(pr.kinetic_energy_threshold) + " must be >= 0");
  }
}

}  // namespace grainflow::dem
