#include "neighbours/neighbour_list.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace dem {

std::vector<Pair> find_pairs(const std::vector<Vec3>& x, const std::vector<double>& reach, double skin) {
  const std::size_t n = x.size();
  std::vector<Pair> out;
  if (n < 2) return out;
  double rmax = 0.0;
  Vec3 lo = x[0], hi = x[0];
  for (std::size_t i = 0; i < n; ++i) {
    if (!x[i].allFinite()) throw std::runtime_error("neighbour search: particle " + std::to_string(i) +
                                                    " has a non-finite position");
    rmax = std::max(rmax, reach[i]);
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
  }
  // Cell edge >= the largest possible cutoff, grown if the grid would have far more cells than particles.
  double cell = 2.0 * rmax + skin;
  const Vec3 extent = hi - lo;
  auto cells_along = [&](double c, int d) { return std::max<long>(1, static_cast<long>(extent[d] / c) + 1); };
  while (static_cast<double>(cells_along(cell, 0)) * cells_along(cell, 1) * cells_along(cell, 2) > 8.0 * n + 64)
    cell *= 1.5;
  const long nx = cells_along(cell, 0), ny = cells_along(cell, 1), nz = cells_along(cell, 2);
  const std::size_t ncell = static_cast<std::size_t>(nx * ny * nz);

  // Counting sort of particles into cells (stable: ascending id inside each cell).
  std::vector<std::uint32_t> cell_of(n), start(ncell + 1, 0), order(n);
  auto coord = [&](double v, double l, long nmax) {
    return std::min<long>(nmax - 1, static_cast<long>((v - l) / cell));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = coord(x[i].x(), lo.x(), nx), cy = coord(x[i].y(), lo.y(), ny), cz = coord(x[i].z(), lo.z(), nz);
    cell_of[i] = static_cast<std::uint32_t>((cz * ny + cy) * nx + cx);
    ++start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  // For each i, gather partners j > i from the 27 surrounding cells, then sort them.
  std::vector<std::vector<std::uint32_t>> partners(n);
  for_each_index(n, [&](std::size_t i) {
    const long c = cell_of[i];
    const long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    auto& mine = partners[i];
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          const long X = cx + dx, Y = cy + dy, Z = cz + dz;
          if (X < 0 || Y < 0 || Z < 0 || X >= nx || Y >= ny || Z >= nz) continue;
          const std::size_t cc = static_cast<std::size_t>((Z * ny + Y) * nx + X);
          for (std::uint32_t k = start[cc]; k < start[cc + 1]; ++k) {
            const std::uint32_t j = order[k];
            if (j <= i) continue;
            const double cut = reach[i] + reach[j] + skin;
            if ((x[j] - x[i]).squaredNorm() < cut * cut) mine.push_back(j);
          }
        }
    std::sort(mine.begin(), mine.end());
  });
  std::size_t total = 0;
  for (const auto& p : partners) total += p.size();
  out.reserve(total);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : partners[i]) out.push_back({static_cast<std::uint32_t>(i), j});
  return out;
}

void Incidence::build(const std::vector<Pair>& pairs, std::size_t n_particles) {
  start.assign(n_particles + 1, 0);
  for (const Pair& p : pairs) {
    ++start[p.i + 1];
    ++start[p.j + 1];
  }
  for (std::size_t k = 0; k < n_particles; ++k) start[k + 1] += start[k];
  pair.resize(start[n_particles]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t k = 0; k < pairs.size(); ++k) {
    pair[fill[pairs[k].i]++] = k;
    pair[fill[pairs[k].j]++] = k;
  }
}

bool NeighbourList::update(const std::vector<Vec3>& x, const std::vector<double>& radius, bool force,
                           double other_motion) {
  bool need = force || x_at_build_.size() != x.size() || other_motion >= 0.5 * skin;
  if (!need) {
    const double limit = 0.5 * skin - other_motion, limit2 = limit * limit;
    std::atomic<bool> moved{false};  // any particle beyond the limit: the same answer on any thread count
    in_thread_blocks(x.size(), [&](std::size_t begin, std::size_t end) {
      bool mine = false;
      for (std::size_t i = begin; i < end && !mine; ++i) mine = (x[i] - x_at_build_[i]).squaredNorm() > limit2;
      if (mine) moved.store(true, std::memory_order_relaxed);
    });
    need = moved.load();
  }
  if (!need) return false;
  previous_.swap(pairs_);
  pairs_ = find_pairs(x, radius, skin);
  incidence_.build(pairs_, x.size());
  x_at_build_ = x;
  ++builds_;
  return true;
}

}  // namespace dem
