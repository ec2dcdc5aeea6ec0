// The LAMMPS side of Run/Engine = lammps as plain text: what of a scene LAMMPS can run (and
// why not the rest), the input commands that map the scene onto LAMMPS (docs/lammps.md), the
// data file of the start state, and the stops of the run (samples, contact checks, rate
// switches). Nothing here calls LAMMPS, so all of it is tested without it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dem/api.h"

namespace grainflow::dem::lammps {

/// True when this build has the LAMMPS engine (liblammps-dev found at configure time).
bool available();

/// Throws InputError naming the key for anything of the scene the LAMMPS engine cannot run
/// the way the embedded engine does (the serial law, polydisperse dashpots, rates that change
/// at every step, statistics LAMMPS does not give).
void check_supported(const SceneConfig& scene);

/// Normal damping gamma_n of `pair gran/hooke/history`: LAMMPS multiplies it by the pair's
/// m_eff, the parallel law's dashpot is c = 2 zeta sqrt(K_n m_red) (docs/dem.md), so
/// gamma_n = 2 zeta sqrt(K_n / m_red) for the (single) reduced mass of a monodisperse packing.
double normal_damping(const SceneConfig& scene);

/// The start state handed to LAMMPS (laboratory velocities, box [0, L)^3, no tilt).
struct StartState {
  std::array<double, 3> box{};
  std::vector<std::array<double, 3>> x, v, w;
  std::vector<double> radius, mass;
};

/// Text of a LAMMPS data file (atom_style sphere: id type diameter density x y z, and a
/// Velocities section with the spins), numbers with 17 digits so that it reads back exactly.
std::string data_file(const StartState& state);

/// ID of the per-contact compute the engine reads.
inline const char* kContactCompute = "gf_contacts";

/// The input commands that set up the run: units, box and atoms from `data_path`, the contact
/// law, neighbour list with the scene's skin, time step, integrator, the shear at
/// `gamma_dot` and the per-contact computes.
std::vector<std::string> setup_commands(const SceneConfig& scene, const std::string& data_path, double gamma_dot);

/// The fix that imposes the shear rate (also at rate 0: the fix stays, the tilt is frozen).
std::string deform_command(double gamma_dot);

/// Commands that change the imposed shear rate (the velocities are shifted separately, in
/// place, as the embedded engine does: docs/dem.md).
std::vector<std::string> shear_rate_commands(double gamma_dot);

/// The same change as one LAMMPS command, for the command log of a run (DIR/lammps/in.lammps):
/// `velocity all ramp` adds dgamma_dot (y - y_lo - L_y/2) to v_x (sum yes).
std::string velocity_shift_command(double dgamma_dot, double y_lo, double l_y);

/// Where a run stops to measure or to switch: the steps at which the rate changes (the rate
/// of step k is the protocol's rate at t = k dt, as in the embedded engine), sample steps
/// (every `sample_every`) and contact-check steps (every `check_every`, 0: none).
class Schedule {
 public:
  Schedule(const SceneConfig& scene, double dt, long check_every);
  long total_steps() const { return total_; }
  long sample_every() const { return sample_every_; }
  long check_every() const { return check_every_; }
  /// The rate during step k (from t = k dt to (k + 1) dt).
  double rate(long k) const;
  /// The steps at which the rate differs from the step before.
  const std::vector<long>& switches() const { return switches_; }
  /// The first stop after `step`: a sample, a check, a switch or the end.
  long next_stop(long step) const;
  bool is_sample(long step) const { return step % sample_every_ == 0; }
  bool is_check(long step) const { return check_every_ > 0 && step % check_every_ == 0; }

 private:
  long total_ = 0, sample_every_ = 1, check_every_ = 0;
  std::vector<long> switches_;
  std::vector<std::pair<long, double>> rates_;  // (first step, rate) of each constant piece
};

}  // namespace grainflow::dem::lammps
