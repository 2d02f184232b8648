#pragma once
// Cell-grid neighbour search and a half Verlet list with a skin.
// A pair (i<j) is listed when |x_i - x_j| < reach_i + reach_j + skin; the list is sorted by (i, j),
// so its order (and everything computed from it) is independent of the thread count.
// The list stays valid until some particle has moved more than skin/2 since the last build.
#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace dem {

namespace io {
struct StateCodec;
}

struct Pair {
  std::uint32_t i, j;  // i < j
  friend bool operator==(const Pair&, const Pair&) = default;
  friend auto operator<=>(const Pair& a, const Pair& b) {
    return a.i != b.i ? a.i <=> b.i : a.j <=> b.j;
  }
};

// All pairs i<j with |x_i - x_j| < reach_i + reach_j + skin, sorted; O(N) with a cell grid.
std::vector<Pair> find_pairs(const std::vector<Vec3>& x, const std::vector<double>& reach, double skin);

// Per-particle incidence of a pair list (compressed rows): for particle p, entries
// [start[p], start[p+1]) of `pair` name the pairs it belongs to, in increasing pair order.
struct Incidence {
  std::vector<std::uint32_t> start, pair;
  void build(const std::vector<Pair>& pairs, std::size_t n_particles);
};

class NeighbourList {
 public:
  double skin = 0.0;

  // Rebuilds when needed; returns true if it rebuilt. other_motion: how far anything else the list
  // vouches for (walls) has moved since the last build; it uses up part of the skin.
  bool update(const std::vector<Vec3>& x, const std::vector<double>& radius, bool force = false,
              double other_motion = 0.0);
  const std::vector<Pair>& pairs() const { return pairs_; }
  // The list before the last rebuild (to carry per-pair history across it).
  const std::vector<Pair>& previous_pairs() const { return previous_; }
  const Incidence& incidence() const { return incidence_; }
  std::uint64_t builds() const { return builds_; }

 private:
  friend struct io::StateCodec;
  std::vector<Pair> pairs_, previous_;
  Incidence incidence_;
  std::vector<Vec3> x_at_build_;
  std::uint64_t builds_ = 0;
};

}  // namespace dem
