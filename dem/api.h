// The DEM engine as a library: a scene is a plain struct; run() writes DIR/stress.csv,
// DIR/ages.csv and DIR/summary.json (formats in docs/dem.md); collide() runs a head-on or
// oblique binary collision through the same contact code. Callers (the `grainflow dem`
// command, the calibration module) need nothing else from dem/.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/parameters.h"

namespace grainflow::dem {

/// subsection Particles. Mass is the mass of a sphere of radius Radius; in a polydisperse
/// packing (diameters uniform in d (1 +- Polydispersity)) masses scale with the volume.
struct ParticlesConfig {
  long number = 864;
  double radius = 1.0;
  double mass = 1.0;
  double polydispersity = 0.0;  // half-width of the uniform diameter spread, relative
  double volume_fraction = 0.6;
};

/// subsection Contact. law: "parallel" (dry, Kelvin-Voigt normal + Coulomb tangential
/// spring) or "serial" (lubricated: Maxwell spring-dashpot in series, no tangential force).
struct ContactConfig {
  std::string law = "parallel";
  double normal_stiffness = 40000.0;  // K_n (force/length)
  double restitution = 0.8;           // binary-collision e of the reference pair
  double tangential_ratio = 2.0 / 7;  // K_t / K_n (parallel only)
  double friction = 0.3;              // Coulomb mu (parallel only)
};

/// subsection Shear: gamma_dot(t) and theta(t) of the imposed simple shear
/// u = gamma_dot y (cos theta e_x + sin theta e_z) (common/shear_history.h).
struct ShearConfig {
  std::string protocol = "steady";  // steady | reversal | cessation | rate_step | rotation | oscillatory | file
  double shear_rate = 0.1;          // gamma_dot before the switch (steady/reversal/cessation)
  double switch_time = 100.0;       // reversal / cessation time
  double end_time = 200.0;
  double amplitude = 0.1;  // oscillatory: gamma_dot = Amplitude sin(2 pi Frequency t)
  double frequency = 0.05;
  std::string history_file;  // file: two columns t, gamma_dot (linear interpolation)
  double rotation_angle = 180.0;  // rotation: theta after the switch [degrees]
  double rate_factor = 1.0;       // rate_step: gamma_dot = rate_factor * shear_rate after the switch
};

/// subsection Run.
struct RunConfig {
  double time_step = 0.0;  // 0 = auto = t_c / 50 of the smallest pair
  unsigned long seed = 1;
  double sample_interval = 0.1;
  /// Any of: stress (always on), pressure, fabric, groups, ages, energy.
  std::vector<std::string> statistics = {"stress", "pressure", "ages"};
  double checkpoint_interval = 0.0;  // simulated time between checkpoints; 0 = none
  double average_start = -1.0;       // steady window [start, end]; < 0 = auto (docs/dem.md)
  double average_end = -1.0;
  double skin = 0.3;  // Verlet skin in units of the mean diameter
  double contact_shell = 0.05;  // width of the contact shell in mean diameters (0: off; docs/dem.md)
  double initial_fluctuation = -1.0;  // rms of the random velocity part; < 0 = auto (0.1 |gamma_dot| d)
  int threads = 0;  // 0 = all the process may use (dem/threads.h)
  bool sort = true;  // re-sort particles in space at neighbour-list rebuilds (ids kept)
  std::vector<unsigned long> seeds;  // Run/Seeds: an ensemble (run_ensemble); empty = the one Seed
  std::string engine = "grainflow";  // grainflow (embedded) | lammps (docs/lammps.md)
};

/// subsection Preparation: how the packing at rest that the shear starts from is made.
/// lattice: the FCC start (polydisperse spreads that do not fit: compressed) as always;
/// unjammed / jammed: a random gas at Start volume fraction, compressed isotropically to
/// Particles/Volume fraction with velocity damping (frictionless for unjammed, with the
/// scene's friction for jammed), then relaxed until at rest (docs/dem.md). Durations are in
/// units of the binary contact time t_c of the reference pair.
struct PreparationConfig {
  std::string protocol = "lattice";  // lattice | unjammed | jammed
  double start_volume_fraction = 0.3;
  double mixing_time = 250.0;         // gas phase at the start volume fraction [t_c]
  double compression_time = 200.0;    // [t_c]
  double relaxation_time = 2000.0;    // longest relaxation [t_c]
  double kinetic_energy_threshold = 1e-20;  // at rest: (kinetic + |F|^2 t_c^2 / 2m) per particle / (K_n d^2)
};

struct SceneConfig {
  ParticlesConfig particles;
  ContactConfig contact;
  ShearConfig shear;
  RunConfig run;
  PreparationConfig preparation;
};

/// The sections and keys of a DEM scene (Particles, Contact, Shear, Run, Preparation), with defaults,
/// bounds and documentation, for the scene parser and --print-parameters.
std::vector<SectionSpec> declare_scene_sections();

/// Builds a SceneConfig from parsed sections (`section("Particles")` etc.) and checks it:
/// throws InputError naming the key for unpackable volume fractions, overlapping
/// polydisperse lattices, time steps that cannot resolve a contact, unknown statistics.
SceneConfig parse_scene(const std::function<ParameterValues(const std::string&)>& section);

/// Checks a SceneConfig built in code (parse_scene calls it too). Throws InputError.
void validate(const SceneConfig& scene);

struct RunOptions {
  bool resume = false;    // continue from DIR/checkpoint.bin if present
  bool progress = true;   // progress line with ETA on stderr
  long stop_after_steps = -1;  // testing: stop (as if killed) after this many steps, no final write
  bool quiet = false;     // no summary line on stdout
  /// A folder whose checkpoint.bin this run starts from (a branch: same scene but for the
  /// shear protocol after the checkpoint's time; docs/dem.md). Empty: start from t = 0.
  std::string branch_from{};
};

struct RunResult {
  long steps = 0;
  long particles = 0;
  double wall_seconds = 0.0;           // time in the stepping loop
  double us_per_particle_step = 0.0;   // wall time / (steps * particles) in microseconds
  double time_step = 0.0;
  bool completed = false;              // false if stopped by stop_after_steps
  std::string summary_json;            // the text of DIR/summary.json (if completed)
};

/// Runs the scene and writes the outputs to out_dir (created). Throws InputError on bad
/// scenes, dem::SimulationError (a std::runtime_error) if the state becomes non-finite;
/// in that case what was written so far is kept and the message names step and particle.
RunResult run(const SceneConfig& scene, const std::string& out_dir, const RunOptions& options = {});

/// How `runs` runs share the cores: `concurrent` at a time with `threads` each, so that
/// concurrent x threads <= cores. threads = 0 (Run/Threads auto): as many runs at once as
/// there are runs or cores, the cores left over shared out as threads; threads > 0: that
/// many each, cores / threads runs at once. cores = 0: available_threads().
struct ThreadPlan {
  int concurrent = 1;
  int threads = 1;
};
ThreadPlan plan_threads(int runs, int threads, int cores = 0);

struct EnsembleResult {
  std::vector<std::string> dirs;  // DIR/seed<S>, in the order of the seeds
  ThreadPlan plan;
  double wall_seconds = 0.0;
  long particle_steps = 0;
};

/// Runs the scene once per seed into DIR/seed<S>/ (as run()), plan_threads(seeds,
/// Run/Threads) at a time, then writes DIR/ensemble.csv (mean and standard error over the
/// seeds of every stress.csv column at every sample time: columns t, c, c_se, ...) and
/// DIR/ensemble_steady.csv (quantity, mean, stderr, seeds: the seeds' steady averages).
EnsembleResult run_ensemble(const SceneConfig& scene, const std::vector<unsigned long>& seeds, const std::string& dir,
                            const RunOptions& options = {});

/// A binary collision of two spheres of radius/mass from `particles` (monodisperse) through
/// the contact law of `contact`.
struct CollisionSetup {
  double normal_velocity = 1.0;      // approach speed
  double tangential_velocity = 0.0;  // relative tangential speed at the contact point
  double steps_per_contact = 2000;   // dt = t_c(theory) / steps_per_contact
};

struct CollisionResult {
  double restitution = 0.0;         // -(post normal relative velocity) / (pre)
  double contact_time = 0.0;        // duration of geometric overlap (interpolated)
  double tau_f = 0.0;               // R/K (serial); inf for parallel
  double theory_contact_time = 0.0; // from the closed form of the law
  double normal_impulse = 0.0;      // on sphere 1, along the current line of centres
  double tangential_impulse = 0.0;  // on sphere 1, tangential part along the initial tangential direction
  double tangential_velocity_after = 0.0;  // relative tangential contact-point speed
  double max_overlap = 0.0;
  double time_step = 0.0;
};

CollisionResult collide(const ParticlesConfig& particles, const ContactConfig& contact, const CollisionSetup& setup);

}  // namespace grainflow::dem
