// One DEM simulation: the state, the velocity-Verlet step under Lees-Edwards shear, and the
// measurements of a sample row. run.cc drives it (outputs, checkpoints, progress).
#pragma once

#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/api.h"
#include "dem/contact/law.h"
#include "dem/contact_shell.h"
#include "dem/contact_store.h"
#include "dem/lees_edwards_box.h"
#include "dem/measure/ages.h"
#include "dem/neighbour.h"
#include "dem/particles.h"
#include "dem/protocols.h"

namespace grainflow::dem {

/// The state became non-finite; the message names the step, time and particle.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a preparation protocol (Preparation/Protocol = unjammed | jammed) did; written to
/// summary.json and to checkpoints.
struct PreparationReport {
  double start_box = 0.0, target_box = 0.0;
  long mixing_steps = 0, compression_steps = 0, relaxation_steps = 0;
  double mixing_rms_displacement = 0.0;  // unwrapped rms displacement in the gas phase, in mean diameters
  double rest_energy = 0.0;  // per particle when the relaxation ended: kinetic + |F|^2 t_c^2 / 2m (+ rotation)
  bool at_rest = false;                  // the rest energy fell below the threshold
  double z_at_rest = 0.0, p_at_rest = 0.0;  // coordination and contact pressure, velocities zero
  double wall_seconds = 0.0;
};

class Simulation {
 public:
  /// `protocol` replaces the one the scene names (tests of protocols not in the registry).
  explicit Simulation(const SceneConfig& scene, std::unique_ptr<Protocol> protocol = nullptr);
  ~Simulation();

  /// Builds the initial state (and compresses polydisperse packings), evaluates the first
  /// forces and records the row at t = 0.
  void initialise();
  /// One time step. Records a row when the step ends on a sample time.
  void step();

  long step_count() const { return step_; }
  long total_steps() const { return total_steps_; }
  double time() const { return double(step_) * dt_; }
  double dt() const { return dt_; }
  double contact_time() const { return t_c_; }
  int threads() const { return threads_; }

  const Particles& particles() const { return p_; }
  Particles& particles() { return p_; }
  const LeesEdwardsBox& box() const { return box_; }
  const contact::ContactLaw& law() const { return *law_; }
  const NeighbourList& neighbours() const { return nl_; }
  /// The contact slots of the list (the shell's copy written back first).
  const ContactStore& contacts() const {
    shell_.write_back(store_);
    return store_;
  }
  const ContactShell& shell() const { return shell_; }
  const Protocol& protocol() const { return *protocol_; }
  const SceneConfig& scene() const { return scene_; }

  /// Column names and recorded rows of stress.csv.
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  const AgeStatistics& live_ages() const { return live_ages_; }
  const AgeStatistics& lifetimes() const { return lifetimes_; }
  double average_start() const { return avg_start_; }
  double average_end() const { return avg_end_; }
  double accumulated_strain() const { return strain_; }
  /// Filled by initialise() for Preparation/Protocol = unjammed | jammed.
  const PreparationReport& preparation() const { return prep_; }
  bool prepared() const { return scene_.preparation.protocol != "lattice"; }

  /// Total and peculiar (relative to the streaming profile) linear momentum; energies.
  Vec3 momentum() const;
  Vec3 peculiar_momentum() const;
  double peculiar_kinetic_energy() const;  // translational + rotational

  void save(std::ostream& out) const;
  void load(std::istream& in);
  /// Starts from a checkpoint of another scene that differs only in the shear protocol after
  /// the checkpoint's time (a branch, docs/dem.md); `source` names it in errors.
  void load_branch(std::istream& in, const std::string& source);
  /// A fingerprint of the scene (a checkpoint only resumes the scene that wrote it).
  std::string fingerprint() const;

 private:
  void read_state(std::istream& in);  // a checkpoint after its fingerprint
  /// zeroed: f and torque are already zero (the first half-kick zeroes them as it reads them).
  void evaluate_forces(bool measure, bool zeroed = false);
  /// Equal masses / inertias of every sphere (0: they differ): one reduced mass for the
  /// pair loop, and the kicks read no per-particle array for them. Called once the spheres
  /// exist (they do not change afterwards).
  void note_uniform_spheres();
  double uniform_inv_mass_ = 0.0, uniform_inv_inertia_ = 0.0;
  void rebuild_neighbours();
  /// Power of the imposed shear on the box (energy statistic), from the last force evaluation.
  double shear_power() const;
  void record_row();
  /// Applies a change of shear rate and direction homogeneously (docs/dem.md).
  void set_shear(double g, double angle);
  void compress(double target_box);
  // Preparation protocols (preparation.cc).
  void prepare(double gamma_dot0);
  void preparation_forces(const contact::ContactLaw& law, bool measure = false);
  void preparation_step(const contact::ContactLaw& law, bool rotations, double new_box);
  void check_finite() const;
  /// v += dt/2 F/m (and the spins) on slots [b, e); returns the sum of the new components
  /// (non-finite if any is).
  double second_kick(std::size_t b, std::size_t e);
  bool in_window(double t) const { return t >= avg_start_ - 1e-12 && t <= avg_end_ + 1e-12; }

  SceneConfig scene_;
  std::unique_ptr<contact::ContactLaw> law_;
  std::unique_ptr<Protocol> protocol_;
  bool rotations_ = false;
  int threads_ = 1;  // Run/Threads (0 = available_threads())
  bool want_pressure_ = false, want_fabric_ = false, want_groups_ = false, want_ages_ = false, want_energy_ = false;
  double dt_ = 0.0, t_c_ = 0.0;
  long step_ = 0, total_steps_ = 0, sample_every_ = 1;
  double avg_start_ = 0.0, avg_end_ = 0.0;

  Particles p_;
  LeesEdwardsBox box_;
  NeighbourList nl_;
  // Mutable: the contact shell holds its pairs' slots while it is valid (contact_shell.h);
  // reading the store from a const member writes them back first.
  mutable ContactStore store_;
  ContactShell shell_;  // Run/Contact shell (off while preparing)
  void refresh_shell();
  bool sorting_ = false;  // re-sort the slots in space at rebuilds (Run/Sort, once shearing)
  std::vector<std::uint32_t> order_, new_slot_, old_first_, old_second_;  // rebuild work space
  double strain_since_build_ = 0.0, strain_ = 0.0, max_disp_ = 0.0;

  contact::ForceContext ctx_;
  std::vector<std::uint32_t> touching_;
  AgeStatistics live_ages_, lifetimes_;
  // Energy budget (energy statistic): cumulative shear work and dissipation, energy at t=0.
  double work_ = 0.0, dissipated_ = 0.0, energy0_ = 0.0, power_prev_ = 0.0, stored_ = 0.0;

  PreparationReport prep_;

  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace grainflow::dem
