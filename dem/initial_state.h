// Initial state: radii (uniform diameter spread), an FCC lattice filling the periodic box at
// `lattice_phi` (= the target, or looser for polydisperse spreads whose largest spheres
// would overlap), small random displacements that keep the spheres apart, and velocities =
// shear profile + a small random part of zero mean.
#pragma once

#include <cstdint>

#include "dem/api.h"
#include "dem/lees_edwards_box.h"
#include "dem/particles.h"

namespace grainflow::dem {

/// Deterministic uniform random numbers (splitmix64 -> xoshiro256**): identical on every
/// platform, unlike std::uniform_real_distribution.
class Random {
 public:
  explicit Random(std::uint64_t seed);
  double uniform();  // [0, 1)
  std::uint64_t next();

 private:
  std::uint64_t s_[4];
};

struct InitialState {
  double target_box = 0.0;   // edge of the cubic box at the target volume fraction
  double lattice_box = 0.0;  // edge of the start box (>= target_box)
};

/// Fills p and box (cubic) for the scene; returns the box edges. gamma_dot is the initial
/// rate of the streaming profile.
InitialState make_initial_state(const SceneConfig& s, double gamma_dot, Particles& p, LeesEdwardsBox& box);

/// rms of the random velocity part: Run/Initial fluctuation or 0.1 |gamma_dot| d.
double initial_fluctuation(const SceneConfig& s);

/// Sets velocities to the streaming profile plus a random part (rms `fluctuation` per
/// component, zero mean) and zero spins.
void set_velocities(Particles& p, const LeesEdwardsBox& box, double fluctuation, Random& rng);

}  // namespace grainflow::dem
