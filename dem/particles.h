// The particle state, structure of arrays: positions in the primary box [0, L), full
// (laboratory) velocities, angular velocities, forces and torques of the last evaluation.
// Slots are re-sorted in space at neighbour-list rebuilds (Simulation); `id` is the particle's
// number in the initial state, which messages and outputs use.
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

#include "dem/vec.h"

namespace grainflow::dem {

struct Particles {
  std::vector<Vec3> x, v, w, f, torque;
  std::vector<double> radius, mass, inv_mass, inv_inertia;  // solid spheres, I = 2/5 m a^2
  /// Displacement relative to the streaming profile since the last neighbour-list build,
  /// used by the rebuild criterion.
  std::vector<Vec3> peculiar_displacement;
  std::vector<std::uint32_t> id;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    x.assign(n, Vec3::Zero());
    v.assign(n, Vec3::Zero());
    w.assign(n, Vec3::Zero());
    f.assign(n, Vec3::Zero());
    torque.assign(n, Vec3::Zero());
    peculiar_displacement.assign(n, Vec3::Zero());
    radius.assign(n, 0.0);
    mass.assign(n, 0.0);
    inv_mass.assign(n, 0.0);
    inv_inertia.assign(n, 0.0);
    id.resize(n);
    std::iota(id.begin(), id.end(), 0u);
  }
  /// New slot s holds what slot order[s] held.
  void permute(const std::vector<std::uint32_t>& order) {
    auto apply = [&](auto& a) {
      auto b = a;
      for (std::size_t s = 0; s < order.size(); ++s) b[s] = a[order[s]];
      a.swap(b);
    };
    apply(x), apply(v), apply(w), apply(f), apply(torque), apply(peculiar_displacement);
    apply(radius), apply(mass), apply(inv_mass), apply(inv_inertia), apply(id);
  }
  void set_sphere(std::size_t i, double a, double m) {
    radius[i] = a;
    mass[i] = m;
    inv_mass[i] = 1.0 / m;
    inv_inertia[i] = 1.0 / (0.4 * m * a * a);
  }
};

}  // namespace grainflow::dem
