// The pair loop shared by every contact law, templated on the law's normal and tangential
// parts and on what is measured, so each combination compiles to a tight loop.
//
// Conventions (docs/dem.md, Physics and conventions): d = r_ij = x_i - x_j (Lees-Edwards minimum image),
// n = d/|d|, overlap delta = a_i + a_j - |d|, f_ij = force on i by j. Relative velocity of
// the contact points: v_i - v_j - (a_i w_i + a_j w_j) x n (j's image velocity included).
#pragma once

#include <algorithm>
#include <cmath>

#include "dem/contact/law.h"
#include "dem/contact/normal.h"
#include "dem/contact/tangential.h"
#include "dem/contact/v3.h"
#include "dem/measure/ages.h"
#include "dem/threads.h"

namespace grainflow::dem::contact {

/// Contacts of one batch of the pair loop, structure of arrays: the loop finds the touching
/// pairs of a stretch of the list one by one, then computes their normals and turns their
/// tangential springs on packets of contacts (square roots and divisions, which bound the
/// loop, two or more at a time), then adds the forces one contact at a time in pair order.
/// Each contact's arithmetic is the same as one at a time, so the forces are too.
struct ContactBatch {
  static constexpr int kSize = 64;
  std::uint32_t k[kSize], i[kSize], j[kSize];
  unsigned char fresh[kSize];
  alignas(64) double dx[kSize], dy[kSize], dz[kSize], r2[kSize], sum_r[kSize], dvx[kSize], dvz[kSize];
  alignas(64) double nx[kSize], ny[kSize], nz[kSize], delta[kSize];
  alignas(64) double xix[kSize], xiy[kSize], xiz[kSize];
};

/// Pairs [k0, k1) of c.visit (the list itself, or the contact shell's copy): forces into
/// f/tq, sums into s, age events and touching pairs (their list indices) into out, in pair
/// order.
template <class Normal, class Tangential, bool kMeasure, bool kEnergy>
void pair_range(const Normal& normal, const Tangential& tangential, ForceContext& c, std::size_t k0, std::size_t k1,
                Vec3* __restrict f, Vec3* __restrict tq, PairSums& s, PairScratch& out) {
  const std::uint32_t* __restrict list_index = c.visit.list_index;
  const Particles& p = *c.particles;
  const LeesEdwardsBox& box = *c.box;
  const std::uint32_t* __restrict I = c.visit.first;
  const std::uint32_t* __restrict J = c.visit.second;
  std::uint8_t* __restrict active = c.visit.active;
  ContactHistory* __restrict hist = c.visit.history;
  const Vec3* __restrict w = p.w.data();
  const double t = c.time, dt = c.dt;
  const Vec3* __restrict x = p.x.data();
  const Vec3* __restrict v = p.v.data();
  const double* __restrict rad = p.radius.data();
  const double* __restrict mass = p.mass.data();
  const bool lifetimes = c.lifetimes != nullptr, live_ages = kMeasure && c.live_ages != nullptr;
  const bool touching = kMeasure && c.touching != nullptr;
  EnergyTally e;
  // Equal masses (monodisperse): one reduced mass for every pair.
  const double m_red_uniform = c.uniform_reduced_mass;
  ContactBatch b;
  std::size_t q = k0;
  while (q < k1) {
    // 1. The touching pairs of the next stretch, in pair order; pairs that part end here.
    int m = 0;
    for (; q < k1 && m < ContactBatch::kSize; ++q) {
      const std::uint32_t i = I[q], j = J[q];
      V3 d = load(x[i]) - load(x[j]);
      double dvz;
      const double dvx = box.minimum_image(d, dvz);
      const double r2 = d.squaredNorm();
      const double sum_r = rad[i] + rad[j];
      if (r2 >= sum_r * sum_r) {
        if (active[q]) {
          active[q] = 0;
          if (lifetimes) out.ended.push_back(t - hist[q].t_created);
          if constexpr (kEnergy) {
            e.dissipated += normal.end_energy(hist[q]);
            if constexpr (Tangential::kActive) e.dissipated += tangential.end_energy(hist[q]);
          }
        }
        continue;
      }
      ContactHistory& h = hist[q];
      const bool fresh = !active[q];
      if (fresh) {
        active[q] = 1;
        h = ContactHistory{};
        h.t_created = t;
      }
      b.k[m] = std::uint32_t(q), b.i[m] = i, b.j[m] = j, b.fresh[m] = fresh;
      b.dx[m] = d.a, b.dy[m] = d.b, b.dz[m] = d.c, b.r2[m] = r2, b.sum_r[m] = sum_r, b.dvx[m] = dvx, b.dvz[m] = dvz;
      if constexpr (Tangential::kActive) b.xix[m] = h.xi[0], b.xiy[m] = h.xi[1], b.xiz[m] = h.xi[2];
      ++m;
    }
    // 2. Normals, overlaps and turned tangential springs, packets of contacts at a time.
    for (int a = 0; a < m; ++a) {
      // Three divisions, not one reciprocal: d / r is the normal the reference runs were
      // made with, to the last bit (on packets the divisions cost little more).
      const double r = std::sqrt(b.r2[a]);
      b.nx[a] = b.dx[a] / r, b.ny[a] = b.dy[a] / r, b.nz[a] = b.dz[a] / r;
      b.delta[a] = b.sum_r[a] - r;
    }
    if constexpr (Tangential::kActive)
      for (int a = 0; a < m; ++a) Tangential::turn(b.xix[a], b.xiy[a], b.xiz[a], b.nx[a], b.ny[a], b.nz[a]);
    // 3. Forces, one contact at a time in pair order.
    for (int a = 0; a < m; ++a) {
      const std::uint32_t i = b.i[a], j = b.j[a];
      const std::size_t k = b.k[a];
      ContactHistory& h = hist[k];
      const bool fresh = b.fresh[a];
      const V3 n(b.nx[a], b.ny[a], b.nz[a]);
      const V3 vij(v[i].data()[0] - v[j].data()[0] - b.dvx[a], v[i].data()[1] - v[j].data()[1],
                   v[i].data()[2] - v[j].data()[2] - b.dvz[a]);
      const double vn = vij.dot(n);
      const double m_red = m_red_uniform > 0 ? m_red_uniform : mass[i] * mass[j] / (mass[i] + mass[j]);
      const double fn = normal.template force<kEnergy>(h, fresh, b.delta[a], -vn, m_red, dt, e);
      V3 F = fn * n;
      if constexpr (Tangential::kActive) {
        const V3 vc = vij - (rad[i] * load(w[i]) + rad[j] * load(w[j])).cross(n);
        const V3 vt = vc - vc.dot(n) * n;
        const V3 ft = tangential.template force<kEnergy>(h, V3(b.xix[a], b.xiy[a], b.xiz[a]), vt, fn, dt, e);
        F += ft;
        const V3 nxf = n.cross(ft);
        subtract_from(tq[i], rad[i] * nxf);
        subtract_from(tq[j], rad[j] * nxf);
      }
      add_to(f[i], F);
      subtract_from(f[j], F);
      if constexpr (kEnergy) {
        s.virial_yx += b.dy[a] * F.x();
        s.virial_yz += b.dy[a] * F.z();
      }
      if constexpr (kMeasure) {
        const V3 d(b.dx[a], b.dy[a], b.dz[a]);
        for (int u = 0; u < 3; ++u)
          for (int z = 0; z < 3; ++z) s.virial[3 * u + z] += d[u] * F[z];
        s.fabric[0] += n.x() * n.x();
        s.fabric[1] += n.y() * n.y();
        s.fabric[2] += n.z() * n.z();
        s.fabric[3] += n.x() * n.y();
        s.fabric[4] += n.x() * n.z();
        s.fabric[5] += n.y() * n.z();
        ++s.contacts;
        if (touching) out.touching.push_back(list_index ? list_index[k] : std::uint32_t(k));
        if (live_ages) out.live.emplace_back(t - h.t_created, fn);
      }
    }
  }
  if constexpr (kEnergy) {
    s.stored_energy += e.stored;
    s.dissipated_energy += e.dissipated;
  }
}

/// All pairs on c.threads threads: thread t takes the t-th equal part of the pair list and
/// accumulates privately (thread 0 into the particles' f and torque, which the caller has
/// zeroed); the forces are then summed per particle in thread order, the sums and the age
/// events appended in thread order; then each thread runs c.epilogue on its particles. With
/// one thread this is the serial loop.
template <class Normal, class Tangential, bool kMeasure, bool kEnergy>
void pair_loop(const Normal& normal, const Tangential& tangential, ForceContext& c) {
  Particles& p = *c.particles;
  const std::size_t npairs = c.visit.size, n = p.size();
  const int T = std::max(1, c.threads);
  if (c.scratch.size() < std::size_t(T)) c.scratch.resize(std::size_t(T));
  int used = 1;
  for_parts(npairs, T, [&](std::size_t k0, std::size_t k1, int t) {
    PairScratch& out = c.scratch[std::size_t(t)];
    out.sums.clear();
    out.touching.clear();
    out.live.clear();
    out.ended.clear();
    Vec3* f = p.f.data();
    Vec3* tq = p.torque.data();
    if (t > 0) {
      out.f.assign(n, Vec3::Zero());
      f = out.f.data();
      if constexpr (Tangential::kActive) {
        out.torque.assign(n, Vec3::Zero());
        tq = out.torque.data();
      }
    } else {
      used = team_size();
    }
    pair_range<Normal, Tangential, kMeasure, kEnergy>(normal, tangential, c, k0, k1, f, tq, out.sums, out);
    if (T == 1) {
      if (c.epilogue) out.epilogue_value = c.epilogue(c.epilogue_data, 0, n);
      return;
    }
#ifdef _OPENMP
#pragma omp barrier
#endif
    const int tt = team_size();
    const auto r = part_of(n, t, tt);
    for (int u = 1; u < tt; ++u) {
      const Vec3* fu = c.scratch[std::size_t(u)].f.data();
      for (std::size_t i = r.first; i < r.second; ++i) p.f[i] += fu[i];
      if constexpr (Tangential::kActive) {
        const Vec3* tu = c.scratch[std::size_t(u)].torque.data();
        for (std::size_t i = r.first; i < r.second; ++i) p.torque[i] += tu[i];
      }
    }
    if (c.epilogue) out.epilogue_value = c.epilogue(c.epilogue_data, r.first, r.second);
  });
  c.epilogue_sum = 0.0;
  for (int t = 0; t < used; ++t) {
    const PairScratch& out = c.scratch[std::size_t(t)];
    if (c.epilogue) c.epilogue_sum += out.epilogue_value;
    c.sums.add(out.sums);
    if (c.touching) c.touching->insert(c.touching->end(), out.touching.begin(), out.touching.end());
    if (c.live_ages)
      for (const auto& [age, fn] : out.live) c.live_ages->add(age, fn);
    if (c.lifetimes)
      for (double a : out.ended) c.lifetimes->add(a);
  }
}

/// Dispatches the measurement flags to the four instantiations.
template <class Normal, class Tangential>
void run_pair_loop(const Normal& normal, const Tangential& tangential, ForceContext& c) {
  if (c.measure) {
    if (c.energy) pair_loop<Normal, Tangential, true, true>(normal, tangential, c);
    else pair_loop<Normal, Tangential, true, false>(normal, tangential, c);
  } else {
    if (c.energy) pair_loop<Normal, Tangential, false, true>(normal, tangential, c);
    else pair_loop<Normal, Tangential, false, false>(normal, tangential, c);
  }
}

}  // namespace grainflow::dem::contact
