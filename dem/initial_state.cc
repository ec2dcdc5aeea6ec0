#include "dem/initial_state.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dem/scene.h"

namespace grainflow::dem {

namespace {
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Random::Random(std::uint64_t seed) {
  for (auto& s : s_) s = splitmix(seed);
}

std::uint64_t Random::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Random::uniform() { return double(next() >> 11) * 0x1.0p-53; }

InitialState make_initial_state(const SceneConfig& s, double gamma_dot, Particles& p, LeesEdwardsBox& box) {
  const auto& pc = s.particles;
  const std::size_t n = std::size_t(pc.number);
  Random rng(s.run.seed * 2654435761ULL + 12345);
  p.resize(n);
  double vol = 0.0, dmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = pc.polydispersity > 0 ? pc.radius * (1 + pc.polydispersity * (2 * rng.uniform() - 1)) : pc.radius;
    p.set_sphere(i, a, mass_of(pc, a));
    vol += 4.0 / 3.0 * M_PI * a * a * a;
    dmax = std::max(dmax, 2 * a);
  }
  InitialState st;
  st.target_box = std::cbrt(vol / pc.volume_fraction);
  const int m = int(std::ceil(std::cbrt(double(n) / 4.0) - 1e-9));
  // Nearest-neighbour distance of the lattice b/sqrt 2 must exceed the largest diameter.
  const double b_min = 1.02 * dmax * std::sqrt(2.0);
  st.lattice_box = std::max(st.target_box, b_min * m);
  const double L = st.lattice_box, b = L / m;
  box.L = Vec3(L, L, L);
  box.offset = 0.0;
  box.gamma_dot = gamma_dot;
  // Lattice sites, N of them chosen at random if the lattice has more.
  std::vector<Vec3> sites;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int iz = 0; iz < m; ++iz)
    for (int iy = 0; iy < m; ++iy)
      for (int ix = 0; ix < m; ++ix)
        for (const auto& c : basis) sites.emplace_back(b * (ix + c[0] + 0.25), b * (iy + c[1] + 0.25), b * (iz + c[2] + 0.25));
  // N of the lattice sites, chosen at random if there are more; kept in lattice order so that
  // particles close in space are close in memory (the pair loop's cache behaviour at large N).
  if (sites.size() > n) {
    std::vector<std::size_t> order(sites.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[std::size_t(rng.next() % k)]);
    order.resize(n);
    std::sort(order.begin(), order.end());
    std::vector<Vec3> chosen;
    for (auto k : order) chosen.push_back(sites[k]);
    sites.swap(chosen);
  }
  // Random displacement within a cube of half-width h: two neighbours approach by at most
  // 2 sqrt(3) h, less than the gap between the largest spheres.
  const double gap = b / std::sqrt(2.0) - dmax;
  const double h = std::max(0.0, 0.99 * gap / (2 * std::sqrt(3.0)));
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = sites[i] + h * Vec3(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    Vec3 v = Vec3::Zero();
    box.wrap(p.x[i], v);
  }
  set_velocities(p, box, initial_fluctuation(s), rng);
  return st;
}

double initial_fluctuation(const SceneConfig& s) {
  if (s.run.initial_fluctuation >= 0) return s.run.initial_fluctuation;
  const double g = s.shear.protocol == "oscillatory" ? s.shear.amplitude : s.shear.shear_rate;
  return 0.1 * std::abs(g) * 2 * s.particles.radius;
}

void set_velocities(Particles& p, const LeesEdwardsBox& box, double fluctuation, Random& rng) {
  const std::size_t n = p.size();
  Vec3 mean = Vec3::Zero();
  double mtot = 0;
  std::vector<Vec3> c(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Uniform in [-1, 1] has variance 1/3.
    c[i] = std::sqrt(3.0) * fluctuation * Vec3(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    mean += p.mass[i] * c[i];
    mtot += p.mass[i];
  }
  mean /= mtot;
  for (std::size_t i = 0; i < n; ++i) {
    p.v[i] = c[i] - mean;
    p.v[i].x() += box.streaming(p.x[i].y());
    p.w[i].setZero();
  }
}

}  // namespace grainflow::dem
