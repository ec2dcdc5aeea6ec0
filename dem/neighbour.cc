#include "dem/neighbour.h"

#include <algorithm>
#include <cmath>

#include "common/parameters.h"
#include "dem/threads.h"

namespace grainflow::dem {

void NeighbourList::build(const Particles& p, const LeesEdwardsBox& box, double r_list, int threads) {
  r_list_ = r_list;
  const std::size_t n = p.size();
  const Vec3 L = box.L;
  if (2 * r_list >= std::min({L.x(), L.y(), L.z()}))
    throw InputError("Particles/Number: the box (" + std::to_string(L.x()) +
                     ") is smaller than two neighbour-list radii; use more particles");
  int nc[3];
  double cw[3];
  for (int d = 0; d < 3; ++d) {
    nc[d] = std::max(1, int(std::floor(L[d] / r_list)));
    cw[d] = L[d] / nc[d];
  }
  const std::size_t ncells = std::size_t(nc[0]) * nc[1] * nc[2];
  cell_head_.assign(ncells, -1);
  cell_next_.assign(n, -1);
  auto cell_of = [&](int d, double x) { return std::min(nc[d] - 1, std::max(0, int(x / cw[d]))); };
  auto index = [&](int cx, int cy, int cz) { return (std::size_t(cz) * nc[1] + cy) * nc[0] + cx; };
  // Insert in reverse so each cell lists its particles in ascending order.
  for (std::size_t i = n; i-- > 0;) {
    const std::size_t c = index(cell_of(0, p.x[i].x()), cell_of(1, p.x[i].y()), cell_of(2, p.x[i].z()));
    cell_next_[i] = cell_head_[c];
    cell_head_[c] = int(i);
  }
  // Each thread lists the pairs of an equal part of the i range (its own stamps and
  // buffers); the parts are concatenated in order, so the list does not depend on the
  // thread count.
  const int T = std::max(1, threads);
  if (parts_.size() < std::size_t(T)) parts_.resize(std::size_t(T));
  const double r2 = r_list * r_list;
  int used = 1;
  for_parts(n, T, [&](std::size_t i0, std::size_t i1, int t) {
    if (t == 0) used = team_size();
    Part& out = parts_[std::size_t(t)];
    out.first.clear();
    out.second.clear();
    out.stamp.assign(n, -1);
    std::vector<std::uint32_t>& found = out.found;
    for (std::size_t i = i0; i < i1; ++i) {
      found.clear();
      const Vec3& xi = p.x[i];
      const int cy = cell_of(1, xi.y()), cz = cell_of(2, xi.z());
      for (int dy = -1; dy <= 1; ++dy) {
        int jy = cy + dy;
        // Across the y boundary the neighbouring cells are the image cells, displaced by the
        // Lees-Edwards offset in x (and z): look up the range around x_i -/+ offset there.
        double xshift = 0.0, zshift = 0.0;
        if (jy < 0) {
          jy += nc[1];
          xshift = box.offset;  // images at y - L_y sit at x - offset: search x_i + offset
          zshift = box.offset_z;
        } else if (jy >= nc[1]) {
          jy -= nc[1];
          xshift = -box.offset;
          zshift = -box.offset_z;
        }
        const int x_lo = int(std::floor((xi.x() + xshift - r_list) / cw[0]));
        const int x_hi = int(std::floor((xi.x() + xshift + r_list) / cw[0]));
        int z_lo = cz - 1, z_hi = cz + 1;
        if (zshift != 0.0) {
          z_lo = int(std::floor((xi.z() + zshift - r_list) / cw[2]));
          z_hi = int(std::floor((xi.z() + zshift + r_list) / cw[2]));
        }
        for (int jz0 = z_lo; jz0 <= z_hi; ++jz0) {
          const int jz = (jz0 % nc[2] + nc[2]) % nc[2];
          for (int jx0 = x_lo; jx0 <= x_hi; ++jx0) {
            const int jx = ((jx0 % nc[0]) + nc[0]) % nc[0];
            for (int j = cell_head_[index(jx, jy, jz)]; j >= 0; j = cell_next_[j]) {
              if (std::size_t(j) <= i || out.stamp[j] == int(i)) continue;
              out.stamp[j] = int(i);
              Vec3 d = xi - p.x[j];
              box.minimum_image(d);
              if (d.squaredNorm() < r2) found.push_back(std::uint32_t(j));
            }
          }
        }
      }
      std::sort(found.begin(), found.end());
      for (auto j : found) {
        out.first.push_back(std::uint32_t(i));
        out.second.push_back(j);
      }
    }
  });
  std::size_t total = 0;
  for (int t = 0; t < used; ++t) total += parts_[std::size_t(t)].first.size();
  first.resize(total);
  second.resize(total);
  std::size_t at = 0;
  for (int t = 0; t < used; ++t) {
    const Part& q = parts_[std::size_t(t)];
    std::copy(q.first.begin(), q.first.end(), first.begin() + std::ptrdiff_t(at));
    std::copy(q.second.begin(), q.second.end(), second.begin() + std::ptrdiff_t(at));
    at += q.first.size();
  }
  ++builds;
}

void NeighbourList::spatial_order(const Particles& p, const LeesEdwardsBox& box, double cell,
                                  std::vector<std::uint32_t>& order) {
  const std::size_t n = p.size();
  int nc[3];
  double cw[3];
  for (int d = 0; d < 3; ++d) {
    nc[d] = std::max(1, int(std::floor(box.L[d] / cell)));
    cw[d] = box.L[d] / nc[d];
  }
  auto cell_of = [&](int d, double x) { return std::min(nc[d] - 1, std::max(0, int(x / cw[d]))); };
  std::vector<std::uint32_t> c(n);
  std::vector<std::size_t> start(std::size_t(nc[0]) * nc[1] * nc[2] + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    c[i] = std::uint32_t((std::size_t(cell_of(2, p.x[i].z())) * nc[1] + cell_of(1, p.x[i].y())) * nc[0] +
                         cell_of(0, p.x[i].x()));
    ++start[c[i] + 1];
  }
  for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[start[c[i]]++] = std::uint32_t(i);
}

}  // namespace grainflow::dem
