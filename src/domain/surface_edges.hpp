// What the surface checks and the repair share: which triangles are usable at
// all, their edges grouped by vertex pair, and disjoint sets (domain layer,
// private to surface_check.cpp and surface_repair.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "tessa/error.hpp"

namespace tessa::domain {

using SurfaceTriangle = std::array<uint32_t, 3>;

// A triangle is usable for the topology when its indices are in range and
// distinct.
inline bool indices_in_range(const SurfaceTriangle& t, size_t point_count) {
  return t[0] < point_count && t[1] < point_count && t[2] < point_count;
}
inline bool indices_distinct(const SurfaceTriangle& t) {
  return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
}

// One triangle's use of an edge: key = (min << 32) | max of its vertices,
// forward when the triangle goes from min to max, corner = the position (0..2)
// of the edge's first vertex in the triangle (the edge is corner -> corner+1).
struct EdgeUse {
  uint64_t key = 0;
  uint32_t triangle = 0;
  uint8_t corner = 0;
  bool forward = false;
  uint32_t v0() const { return static_cast<uint32_t>(key >> 32); }
  uint32_t v1() const { return static_cast<uint32_t>(key); }
};

// The edge uses of the triangles with usable[t], sorted by key, then
// triangle: each edge's uses are one run.
inline std::vector<EdgeUse> sorted_edge_uses(const std::vector<SurfaceTriangle>& triangles,
                                             const std::vector<uint8_t>& usable) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * triangles.size());
  for (size_t t = 0; t < triangles.size(); ++t) {
    if (!usable[t]) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      const uint64_t lo = std::min(a, b), hi = std::max(a, b);
      uses.push_back({(lo << 32) | hi, static_cast<uint32_t>(t), static_cast<uint8_t>(k), a < b});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key < y.key || (x.key == y.key && x.triangle < y.triangle);
  });
  return uses;
}

// The checks number triangle corners 3 t + c in uint32_t: refuse a surface
// where that overflows (LimitError), long before memory would.
inline void check_surface_size(size_t triangle_count, size_t point_count) {
  constexpr size_t kMax = size_t{1} << 30;
  if (triangle_count >= kMax || point_count >= (size_t{1} << 32)) {
    throw LimitError("surface checks: " + std::to_string(triangle_count) + " triangles and " +
                     std::to_string(point_count) + " points, more than 2^30 triangles or 2^32 " +
                     "points");
  }
}

// Union-find with path halving; union by smaller root id, so a set's root is
// its smallest element.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  // True when x and y were in different sets.
  bool unite(uint32_t x, uint32_t y) {
    x = find(x);
    y = find(y);
    if (x == y) return false;
    if (x < y) std::swap(x, y);
    parent_[x] = y;
    return true;
  }

 private:
  std::vector<uint32_t> parent_;
};

}  // namespace tessa::domain
