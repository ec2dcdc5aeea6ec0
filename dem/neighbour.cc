#include "dem/neighbour.h"

#include <algorithm>
#include <cmath>

#include "common/parameters.h"

namespace grainflow::dem {

void NeighbourList::build(const Particles& p, const LeesEdwardsBox& box, double r_list) {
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
  stamp_.assign(n, -1);
  first.clear();
  second.clear();
  keys.clear();
  const double r2 = r_list * r_list;
  std::vector<std::uint32_t> found;
  for (std::size_t i = 0; i < n; ++i) {
    found.clear();
    const Vec3& xi = p.x[i];
    const int cy = cell_of(1, xi.y()), cz = cell_of(2, xi.z());
    for (int dy = -1; dy <= 1; ++dy) {
      int jy = cy + dy;
      // Across the y boundary the neighbouring cells are the image cells, displaced by the
      // Lees-Edwards offset in x: look up the x range around x_i -/+ offset there.
      double xshift = 0.0;
      if (jy < 0) {
        jy += nc[1];
        xshift = box.offset;   // images at y - L_y sit at x - offset: search x_i + offset
      } else if (jy >= nc[1]) {
        jy -= nc[1];
        xshift = -box.offset;
      }
      const int x_lo = int(std::floor((xi.x() + xshift - r_list) / cw[0]));
      const int x_hi = int(std::floor((xi.x() + xshift + r_list) / cw[0]));
      for (int dz = -1; dz <= 1; ++dz) {
        const int jz = ((cz + dz) % nc[2] + nc[2]) % nc[2];
        for (int jx0 = x_lo; jx0 <= x_hi; ++jx0) {
          const int jx = ((jx0 % nc[0]) + nc[0]) % nc[0];
          for (int j = cell_head_[index(jx, jy, jz)]; j >= 0; j = cell_next_[j]) {
            if (std::size_t(j) <= i || stamp_[j] == int(i)) continue;
            stamp_[j] = int(i);
            Vec3 d = xi - p.x[j];
            box.minimum_image(d);
            if (d.squaredNorm() < r2) found.push_back(std::uint32_t(j));
          }
        }
      }
    }
    std::sort(found.begin(), found.end());
    for (auto j : found) {
      first.push_back(std::uint32_t(i));
      second.push_back(j);
      keys.push_back(std::uint64_t(i) * n + j);
    }
  }
  ++builds;
}

}  // namespace grainflow::dem
