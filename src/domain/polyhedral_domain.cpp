// The polyhedral domain: merging the input surfaces by exact coordinates,
// finding which of them bound solids, the subdomain pair of every triangle,
// the patches, and the oracle's answers from one triangle tree.
#include "domain/polyhedral_domain.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <string>
#include <tuple>
#include <unordered_map>

#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa {

std::unique_ptr<Domain> make_polyhedral_domain(PolyhedralInput input) {
  return std::make_unique<domain::PolyhedralDomain>(std::move(input));
}

namespace domain {

namespace {

// splitmix64 (Steele, Lea & Flood 2014): small and fully specified, so that a
// seed gives the same sample everywhere.
uint64_t next_random(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double next_unit(uint64_t& state) {
  return double(next_random(state) >> 11) * 0x1.0p-53;
}

struct PointKey {
  uint64_t x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PointKeyHash {
  size_t operator()(const PointKey& k) const {
    uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return size_t(h);
  }
};
uint64_t bits_of(double v) {
  if (v == 0.0) v = 0.0;  // -0.0 and 0.0 are one coordinate
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * norm(cross(b - a, c - a));
}

std::string pair_text(std::pair<int, int> p) {
  return "(" + std::to_string(p.first) + ", " + std::to_string(p.second) + ")";
}

// The edges met by an odd number of triangles of each group (a group: a
// surface, or a subdomain of a complex): (group, first triangle met, edge).
struct OddEdge {
  int group;
  size_t triangle;
  uint32_t a, b;
};
std::vector<OddEdge> odd_edges(const std::vector<std::array<uint32_t, 3>>& triangles,
                               const std::vector<std::pair<size_t, int>>& members) {
  struct Entry {
    int group;
    uint32_t a, b;
    size_t triangle;
  };
  std::vector<Entry> entries;
  entries.reserve(3 * members.size());
  for (const auto& [t, group] : members) {
    const auto& f = triangles[t];
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = f[i], b = f[(i + 1) % 3];
      if (a == b) continue;
      entries.push_back({group, std::min(a, b), std::max(a, b), t});
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& l, const Entry& r) {
    return std::tie(l.group, l.a, l.b, l.triangle) < std::tie(r.group, r.a, r.b, r.triangle);
  });
  std::vector<OddEdge> odd;
  for (size_t i = 0; i < entries.size();) {
    size_t j = i;
    while (j < entries.size() && entries[j].group == entries[i].group &&
           entries[j].a == entries[i].a && entries[j].b == entries[i].b)
      ++j;
    if ((j - i) % 2 == 1)
      odd.push_back({entries[i].group, entries[i].triangle, entries[i].a, entries[i].b});
    i = j;
  }
  return odd;
}

}  // namespace

PolyhedralDomain::PolyhedralDomain(PolyhedralInput input) : complex_(input.complex) {
  if (input.surfaces.empty() && input.bounding.empty())
    throw InputError("a polyhedral domain needs at least one surface");
  if (input.bounding.size() > 1)
    throw InputError("a polyhedral domain takes at most one bounding surface, not " +
                     std::to_string(input.bounding.size()));
  if (complex_ && !input.bounding.empty())
    throw InputError(
        "a complex gives every surface its subdomain pair: it takes no bounding surface");
  bounded_ = !input.bounding.empty();
  // Bounding surface first: its inside is subdomain 1.
  std::vector<PolyhedralSurface> all = std::move(input.bounding);
  for (auto& s : input.surfaces) all.push_back(std::move(s));
  for (size_t k = 0; k < all.size(); ++k) {
    names_.push_back(all[k].name.empty() ? "surface " + std::to_string(k + 1)
                                         : "'" + all[k].name + "'");
  }
  for (size_t k = 0; k < all.size(); ++k) {
    const auto& s = all[k];
    if (s.surface.triangles.empty()) throw InputError(names_[k] + " has no triangles");
    if (s.surface.patch.size() != s.surface.triangles.size())
      throw InputError(names_[k] + " has " + std::to_string(s.surface.patch.size()) +
                       " patch ids for " + std::to_string(s.surface.triangles.size()) +
                       " triangles");
    if (!s.triangle_sides.empty() && s.triangle_sides.size() != s.surface.triangles.size())
      throw InputError(names_[k] + " has " + std::to_string(s.triangle_sides.size()) +
                       " triangle subdomain pairs for " +
                       std::to_string(s.surface.triangles.size()) + " triangles");
    if (!complex_ && (s.sides != std::pair<int, int>{0, 0} || !s.triangle_sides.empty()))
      throw InputError(
          names_[k] +
          " has subdomain pairs, which only a complex takes (PolyhedralInput::complex)");
    for (size_t t = 0; t < s.surface.triangles.size(); ++t) {
      for (uint32_t v : s.surface.triangles[t])
        if (v >= s.surface.points.size())
          throw InputError(names_[k] + ": triangle " + std::to_string(t) + " names point " +
                           std::to_string(v) + " of " + std::to_string(s.surface.points.size()));
    }
    for (size_t i = 0; i < s.surface.points.size(); ++i)
      if (!is_finite(s.surface.points[i]))
        throw InputError(names_[k] + ": point " + std::to_string(i) + " is not finite");
  }
  if (input.repair) {
    for (size_t k = 0; k < all.size(); ++k) {
      if (!all[k].triangle_sides.empty())
        throw InputError(names_[k] +
                         ": repair would drop triangles, and their per-triangle subdomain pairs "
                         "with them: repair the surface before pairing its triangles");
      repair_surface(all[k].surface);
    }
  }
  if (input.check) check_surfaces(all, input.surface_only);
  merge(all);
  std::vector<int> source_patch;
  source_patch.reserve(triangles_.size());
  for (const auto& s : all)
    source_patch.insert(source_patch.end(), s.surface.patch.begin(), s.surface.patch.end());
  tree_ = std::make_unique<geometry::TriangleTree>(points_, triangles_);
  // Connected components through shared points, within each surface.
  {
    std::vector<uint32_t> parent(points_.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](uint32_t v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const auto& f : triangles_) {
      const uint32_t r = find(f[0]);
      parent[find(f[1])] = r;
      parent[find(f[2])] = find(f[0]);
    }
    std::map<std::pair<int, uint32_t>, uint32_t> ids;
    component_.resize(triangles_.size());
    for (size_t t = 0; t < triangles_.size(); ++t) {
      const auto key = std::make_pair(surface_of_[t], find(triangles_[t][0]));
      const auto [it, fresh] = ids.emplace(key, uint32_t(ids.size()));
      component_[t] = it->second;
    }
    component_count_ = uint32_t(ids.size());
  }
  if (complex_)
    label_complex(all);
  else
    label_solids(all, bounded_);
  number_patches(source_patch);
  build_grid();
}

namespace {

// Does the closed triangle (a, b, c) come within `margin` of the box
// [lo, hi]? The separating axis test (Akenine-Moeller 2001: the box's three
// axes, the triangle's normal, the nine edge cross products) on the box
// enlarged by the margin. In double: the margin is far larger than the
// rounding of these few products, so no triangle that touches the box is
// missed (others near it may be counted, which only costs a query).
bool triangle_near_box(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& lo, const Vec3& hi,
                       double margin) {
  const Vec3 centre = 0.5 * (lo + hi);
  const Vec3 half = 0.5 * (hi - lo) + Vec3{margin, margin, margin};
  const Vec3 v[3] = {a - centre, b - centre, c - centre};
  for (int i = 0; i < 3; ++i) {
    const double mn = std::min({v[0][i], v[1][i], v[2][i]});
    const double mx = std::max({v[0][i], v[1][i], v[2][i]});
    if (mn > half[i] || mx < -half[i]) return false;
  }
  const Vec3 e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  auto separated = [&](const Vec3& axis) {
    const double p0 = dot(v[0], axis), p1 = dot(v[1], axis), p2 = dot(v[2], axis);
    const double r =
        half.x * std::abs(axis.x) + half.y * std::abs(axis.y) + half.z * std::abs(axis.z);
    const double slack = 1e-12 * (std::abs(p0) + std::abs(p1) + std::abs(p2) + r);
    return std::min({p0, p1, p2}) > r + slack || std::max({p0, p1, p2}) < -r - slack;
  };
  if (separated(cross(e[0], e[1]))) return false;
  for (const Vec3& edge : e) {
    for (int i = 0; i < 3; ++i) {
      Vec3 unit{};
      unit[i] = 1;
      if (separated(cross(unit, edge))) return false;
    }
  }
  return true;
}

}  // namespace

void PolyhedralDomain::build_grid() {
  // About 8 cells per triangle (between 32^3 and 2^21 cells): a triangle
  // touches a few, and most of the volume is in cells that none touches.
  const Vec3 side = clip_box_.max - clip_box_.min;
  const double longest = std::max({side.x, side.y, side.z});
  const double target =
      std::clamp(8.0 * double(triangles_.size()), 32768.0, double(int64_t(1) << 21));
  double volume = 1;
  for (int i = 0; i < 3; ++i) volume *= std::max(side[i], longest / 64);
  grid_h_ = std::cbrt(volume / target);
  for (int i = 0; i < 3; ++i)
    grid_n_[i] = std::max<int64_t>(1, int64_t(std::ceil(side[i] / grid_h_)));
  grid_origin_ = clip_box_.min;
  const size_t cells = size_t(grid_n_[0] * grid_n_[1] * grid_n_[2]);
  // -2: touched by a triangle (the ray answers there); -1: not yet labelled.
  cell_region_.assign(cells, -1);
  const double margin = 1e-6 * grid_h_;
  auto index = [&](int64_t x, int64_t y, int64_t z) {
    return size_t((z * grid_n_[1] + y) * grid_n_[0] + x);
  };
  std::vector<std::pair<uint32_t, uint32_t>> near;  // (cell, triangle)
  for (size_t t = 0; t < triangles_.size(); ++t) {
    const auto& f = triangles_[t];
    const Vec3 &a = points_[f[0]], &b = points_[f[1]], &c = points_[f[2]];
    int64_t lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
      const double mn = std::min({a[i], b[i], c[i]}) - margin - grid_origin_[i];
      const double mx = std::max({a[i], b[i], c[i]}) + margin - grid_origin_[i];
      lo[i] = std::clamp<int64_t>(int64_t(std::floor(mn / grid_h_)), 0, grid_n_[i] - 1);
      hi[i] = std::clamp<int64_t>(int64_t(std::floor(mx / grid_h_)), 0, grid_n_[i] - 1);
    }
    for (int64_t z = lo[2]; z <= hi[2]; ++z)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t x = lo[0]; x <= hi[0]; ++x) {
          const size_t k = index(x, y, z);
          const Vec3 cl = grid_origin_ + grid_h_ * Vec3{double(x), double(y), double(z)};
          const Vec3 ch = cl + Vec3{grid_h_, grid_h_, grid_h_};
          if (!triangle_near_box(a, b, c, cl, ch, margin)) continue;
          cell_region_[k] = -2;
          near.push_back({uint32_t(k), uint32_t(t)});
        }
  }
  // The blocks of kBlock^3 cells with a cell near a triangle.
  for (int i = 0; i < 3; ++i) block_n_[i] = (grid_n_[i] + kBlock - 1) / kBlock;
  block_near_.assign(size_t(block_n_[0] * block_n_[1] * block_n_[2]), 0);
  for (const auto& [k, t] : near) {
    const int64_t x = int64_t(k) % grid_n_[0], y = int64_t(k) / grid_n_[0] % grid_n_[1],
                  z = int64_t(k) / (grid_n_[0] * grid_n_[1]);
    block_near_[size_t(((z / kBlock) * block_n_[1] + y / kBlock) * block_n_[0] + x / kBlock)] = 1;
  }
  // The triangles near each cell, in id order (CSR).
  std::sort(near.begin(), near.end());
  cell_start_.assign(cells + 1, 0);
  for (const auto& [k, t] : near) ++cell_start_[k + 1];
  for (size_t k = 0; k < cells; ++k) cell_start_[k + 1] += cell_start_[k];
  cell_triangles_.resize(near.size());
  for (size_t i = 0; i < near.size(); ++i) cell_triangles_[i] = near[i].second;
  // Every face-connected region of untouched cells has one label: a segment
  // between two of its points meets no triangle. One ray per region.
  std::vector<size_t> stack;
  for (size_t start = 0; start < cells; ++start) {
    if (cell_region_[start] != -1) continue;
    const int64_t sx = int64_t(start % size_t(grid_n_[0]));
    const int64_t sy = int64_t(start / size_t(grid_n_[0]) % size_t(grid_n_[1]));
    const int64_t sz = int64_t(start / size_t(grid_n_[0] * grid_n_[1]));
    const Vec3 centre =
        grid_origin_ + grid_h_ * Vec3{double(sx) + 0.5, double(sy) + 0.5, double(sz) + 0.5};
    // The region's parities (the solids, or a complex's subdomains, whose
    // crossings are odd there) and its label.
    std::vector<uint32_t> crossed;
    tree_->x_crossings(centre, crossed);
    std::vector<int> odd;
    toggle_crossed(crossed, odd);
    std::vector<int> copy = odd;
    const int label = complex_ ? label_of_odd(copy, centre) : label_of_solids(copy);
    const int32_t region = int32_t(region_label_.size());
    region_label_.push_back(label);
    region_set_.push_back(std::move(odd));
    cell_region_[start] = region;
    stack.push_back(start);
    while (!stack.empty()) {
      const size_t k = stack.back();
      stack.pop_back();
      const int64_t x = int64_t(k % size_t(grid_n_[0]));
      const int64_t y = int64_t(k / size_t(grid_n_[0]) % size_t(grid_n_[1]));
      const int64_t z = int64_t(k / size_t(grid_n_[0] * grid_n_[1]));
      const int64_t next[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z},
                                  {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
      for (const auto& q : next) {
        if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= grid_n_[0] || q[1] >= grid_n_[1] ||
            q[2] >= grid_n_[2])
          continue;
        const size_t m = index(q[0], q[1], q[2]);
        if (cell_region_[m] != -1) continue;
        cell_region_[m] = region;
        stack.push_back(m);
      }
    }
  }
}

bool PolyhedralDomain::near_triangles(const Vec3& a, const Vec3& b,
                                      std::vector<uint32_t>& out) const {
  out.clear();
  int64_t lo[3], hi[3];
  int64_t count = 1;
  for (int i = 0; i < 3; ++i) {
    const double u0 = (std::min(a[i], b[i]) - grid_origin_[i]) / grid_h_;
    const double u1 = (std::max(a[i], b[i]) - grid_origin_[i]) / grid_h_;
    if (!(u0 >= 0) || !(u1 < double(grid_n_[i]))) return false;  // leaves the grid
    // The cells within a millionth of a cell of the segment's box: rounding
    // of these divisions is far below it.
    lo[i] = std::max<int64_t>(0, int64_t(std::floor(u0 - 1e-6)));
    hi[i] = std::min<int64_t>(grid_n_[i] - 1, int64_t(std::floor(u1 + 1e-6)));
    count *= hi[i] - lo[i] + 1;
  }
  if (count > kNearCells) {
    // Long for the fine cells: in blocks of kBlock^3 cells, a segment whose
    // box lies in blocks without a triangle-near cell meets nothing.
    int64_t blocks = 1;
    int64_t blo[3], bhi[3];
    for (int i = 0; i < 3; ++i) {
      blo[i] = lo[i] / kBlock;
      bhi[i] = hi[i] / kBlock;
      blocks *= bhi[i] - blo[i] + 1;
    }
    if (blocks > kNearCells) return false;  // the tree is faster
    for (int64_t z = blo[2]; z <= bhi[2]; ++z)
      for (int64_t y = blo[1]; y <= bhi[1]; ++y)
        for (int64_t x = blo[0]; x <= bhi[0]; ++x)
          if (block_near_[size_t((z * block_n_[1] + y) * block_n_[0] + x)]) return false;
    return true;
  }
  for (int64_t z = lo[2]; z <= hi[2]; ++z)
    for (int64_t y = lo[1]; y <= hi[1]; ++y)
      for (int64_t x = lo[0]; x <= hi[0]; ++x) {
        const size_t k = size_t((z * grid_n_[1] + y) * grid_n_[0] + x);
        out.insert(out.end(), cell_triangles_.begin() + cell_start_[k],
                   cell_triangles_.begin() + cell_start_[k + 1]);
        if (out.size() > kNearTriangles) return false;
      }
  return true;
}

void PolyhedralDomain::check_surfaces(const std::vector<PolyhedralSurface>& all,
                                      bool surface_only) const {
  for (size_t k = 0; k < all.size(); ++k) {
    // Open surfaces are internal patches inside a bounding surface, pieces of
    // a complex, or what a surface-only run remeshes.
    const bool need_closed = (k == 0 && bounded_) || (!bounded_ && !complex_ && !surface_only);
    check_surface(all[k].surface,
                  all[k].name.empty() ? "surface " + std::to_string(k + 1) : all[k].name,
                  need_closed);
  }
  if (all.size() < 2) return;
  // No two surfaces may cross: the self-intersections of their union that
  // pair triangles of two surfaces (points with equal coordinates count as
  // shared, so conforming surfaces that share edges pass).
  std::vector<TriangleSurface> surfaces;
  std::vector<std::pair<int, uint32_t>> origin;  // joined triangle -> (surface, triangle)
  for (size_t k = 0; k < all.size(); ++k) {
    surfaces.push_back(all[k].surface);
    for (size_t t = 0; t < all[k].surface.triangles.size(); ++t)
      origin.push_back({int(k), uint32_t(t)});
  }
  const TriangleSurface joined = join_surfaces(surfaces);
  const SurfaceDiagnosis d = diagnose_surface(joined);
  if (d.self_intersections.count == 0) return;
  // Each surface passed on its own: every pair found joins two surfaces.
  const size_t crossing = d.self_intersections.count;
  const SurfaceIdPair* first = &d.self_intersections.first.front();
  const auto [a, ta] = origin[first->first];
  const auto [b, tb] = origin[first->second];
  throw InputError(names_[a] + " and " + names_[b] + " cross: " + std::to_string(crossing) +
                   (crossing == 1 ? " pair" : " pairs") + " of triangles meet (first: triangle " +
                   std::to_string(ta) + " of " + names_[a] + " and triangle " + std::to_string(tb) +
                   " of " + names_[b] + ")");
}

void PolyhedralDomain::merge(const std::vector<PolyhedralSurface>& surfaces) {
  std::unordered_map<PointKey, uint32_t, PointKeyHash> index;
  bool first = true;
  for (size_t k = 0; k < surfaces.size(); ++k) {
    const auto& s = surfaces[k].surface;
    std::vector<uint32_t> map(s.points.size(), UINT32_MAX);
    for (const auto& f : s.triangles) {
      std::array<uint32_t, 3> g;
      for (int i = 0; i < 3; ++i) {
        uint32_t& m = map[f[i]];
        if (m == UINT32_MAX) {
          const Vec3& p = s.points[f[i]];
          const auto [it, fresh] = index.emplace(PointKey{bits_of(p.x), bits_of(p.y), bits_of(p.z)},
                                                 uint32_t(points_.size()));
          if (fresh) {
            if (points_.size() >= UINT32_MAX - 1)
              throw LimitError("a polyhedral domain holds at most 2^32 - 2 points");
            points_.push_back(p);
            if (first) {
              box_ = {p, p};
              first = false;
            }
            box_.min = {std::min(box_.min.x, p.x), std::min(box_.min.y, p.y),
                        std::min(box_.min.z, p.z)};
            box_.max = {std::max(box_.max.x, p.x), std::max(box_.max.y, p.y),
                        std::max(box_.max.z, p.z)};
          }
          m = it->second;
        }
        g[i] = m;
      }
      triangles_.push_back(g);
      surface_of_.push_back(int(k));
    }
  }
  const double diagonal = norm(box_.max - box_.min);
  if (!(diagonal > 0)) throw InputError("the surfaces' points all coincide");
  error_bound_ = 1e-9 * diagonal;
  const Vec3 margin{1e-6 * diagonal, 1e-6 * diagonal, 1e-6 * diagonal};
  clip_box_ = {box_.min - margin, box_.max + margin};
}

int PolyhedralDomain::label_of_solids(const std::vector<int>& containing) const {
  if (bounded_ && std::find(containing.begin(), containing.end(), 0) == containing.end()) return 0;
  int best = -1;
  for (int s : containing)
    if (best < 0 || depth_[s] > depth_[best] || (depth_[s] == depth_[best] && s < best)) best = s;
  return best + 1;
}

void PolyhedralDomain::label_solids(const std::vector<PolyhedralSurface>& surfaces, bool bounded) {
  const int n = int(surfaces.size());
  if (n > kMaxPolyhedralSubdomains)
    throw InputError("a polyhedral domain takes at most " +
                     std::to_string(kMaxPolyhedralSubdomains) + " surfaces, not " +
                     std::to_string(n));
  // A surface bounds a solid when every edge of it is met by an even number
  // of its triangles: then ray parity is the same for every ray.
  std::vector<std::pair<size_t, int>> members(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) members[t] = {t, surface_of_[t]};
  const auto odd = odd_edges(triangles_, members);
  closed_.assign(n, 1);
  std::vector<size_t> odd_count(n, 0);
  std::vector<const OddEdge*> first_odd(n, nullptr);
  for (const auto& e : odd) {
    closed_[e.group] = 0;
    if (!first_odd[e.group]) first_odd[e.group] = &e;
    ++odd_count[e.group];
  }
  if (bounded && !closed_[0]) {
    const OddEdge& e = *first_odd[0];
    throw InputError(
        names_[0] + ", the bounding surface, is not closed: " + std::to_string(odd_count[0]) +
        " edges are met by an odd number of its triangles (first: edge " +
        util::format_point(points_[e.a]) + " - " + util::format_point(points_[e.b]) + ")");
  }
  // Nesting: a solid's depth is the number of other solids that contain its
  // first triangle's centroid.
  auto containing_at = [&](const Vec3& p, int except, std::vector<int>& out) {
    std::vector<uint32_t> crossed;
    tree_->x_crossings(p, crossed);
    out.clear();
    toggle_crossed(crossed, out);
    out.erase(std::remove(out.begin(), out.end(), except), out.end());
  };
  std::vector<size_t> first_triangle(n, SIZE_MAX);
  for (size_t t = triangles_.size(); t-- > 0;) first_triangle[surface_of_[t]] = t;
  auto centroid = [&](size_t t) {
    const auto& f = triangles_[t];
    return (1.0 / 3.0) * (points_[f[0]] + points_[f[1]] + points_[f[2]]);
  };
  depth_.assign(n, 0);
  std::vector<int> in;
  for (int s = 0; s < n; ++s) {
    if (!closed_[s]) continue;
    containing_at(centroid(first_triangle[s]), s, in);
    depth_[s] = int(in.size());
  }
  // A component's pair: the label of what contains it, with and without its
  // own surface's solid.
  std::vector<std::pair<int, int>> pair_of(component_count_, {-1, -1});
  for (size_t t = 0; t < triangles_.size(); ++t) {
    auto& pair = pair_of[component_[t]];
    if (pair.first >= 0) continue;
    const int s = surface_of_[t];
    containing_at(centroid(t), s, in);
    const int outer = label_of_solids(in);
    if (!closed_[s]) {
      pair = {outer, outer};
      continue;
    }
    in.push_back(s);
    const int inner = label_of_solids(in);
    pair = {std::min(outer, inner), std::max(outer, inner)};
  }
  sides_.resize(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) sides_[t] = pair_of[component_[t]];
  max_label_ = 0;
  for (int s = 0; s < n; ++s)
    if (closed_[s]) max_label_ = s + 1;
}

void PolyhedralDomain::label_complex(const std::vector<PolyhedralSurface>& surfaces) {
  sides_.resize(triangles_.size());
  size_t t = 0;
  max_label_ = 0;
  for (size_t k = 0; k < surfaces.size(); ++k) {
    const auto& s = surfaces[k];
    for (size_t i = 0; i < s.surface.triangles.size(); ++i, ++t) {
      const auto pair = s.triangle_sides.empty() ? s.sides : s.triangle_sides[i];
      const std::string where =
          s.triangle_sides.empty() ? names_[k] : names_[k] + " triangle " + std::to_string(i);
      if (pair.first < 0 || pair.second < 0 || pair.first > kMaxPolyhedralSubdomains ||
          pair.second > kMaxPolyhedralSubdomains)
        throw InputError(where + ": subdomain pair " + pair_text(pair) +
                         " must have labels in 0.." + std::to_string(kMaxPolyhedralSubdomains));
      if (pair.first == pair.second)
        throw InputError(where + ": subdomain pair " + pair_text(pair) +
                         " must name two different subdomains");
      sides_[t] = pair;
      max_label_ = std::max({max_label_, pair.first, pair.second});
    }
  }
  // Every subdomain's triangles must close up, or parity cannot find it.
  std::vector<std::pair<size_t, int>> members;
  members.reserve(2 * triangles_.size());
  for (size_t u = 0; u < triangles_.size(); ++u) {
    if (sides_[u].first > 0) members.push_back({u, sides_[u].first});
    if (sides_[u].second > 0) members.push_back({u, sides_[u].second});
  }
  const auto odd = odd_edges(triangles_, members);
  if (!odd.empty()) {
    const OddEdge& e = odd.front();
    size_t count = 0;
    for (const auto& o : odd) count += o.group == e.group;
    size_t local = e.triangle;
    for (size_t u = 0; u < e.triangle; ++u)
      if (surface_of_[u] != surface_of_[e.triangle]) --local;
    throw InputError("the complex's subdomain " + std::to_string(e.group) +
                     " is not closed: " + std::to_string(count) +
                     " edges are met by an odd number of the triangles that have it on a side "
                     "(first: edge " +
                     util::format_point(points_[e.a]) + " - " + util::format_point(points_[e.b]) +
                     " of " + names_[surface_of_[e.triangle]] + " triangle " +
                     std::to_string(local) + ")");
  }
}

void PolyhedralDomain::number_patches(const std::vector<int>& source_patch) {
  std::map<std::tuple<int, int, int, int>, int> ids;
  patch_.resize(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    const auto [a, b] = sides_[t];
    const auto key = std::make_tuple(surface_of_[t], source_patch[t], a, b);
    const auto [it, fresh] = ids.emplace(key, int(patch_pairs_.size()) + 1);
    if (fresh) patch_pairs_.push_back({std::min(a, b), std::max(a, b)});
    patch_[t] = it->second;
  }
}

int PolyhedralDomain::subdomain(const Vec3& p) const {
  if (!is_finite(p))
    throw DomainError("subdomain query at a non-finite point " + util::format_point(p));
  // Outside the triangles' box every closed surface's parity is even.
  for (int i = 0; i < 3; ++i)
    if (p[i] < box_.min[i] || p[i] > box_.max[i]) return 0;
  const int64_t c = cell_of(p);
  if (c < 0) return ray_label(p);
  const int32_t r = cell_region_[size_t(c)];
  if (r >= 0) return region_label_[size_t(r)];
  return walk_label(p, c);
}

int PolyhedralDomain::walk_label(const Vec3& p, int64_t c) const {
  // Along the cells of p's row towards +x to the first one no triangle comes
  // near: the perturbed ray's crossings up to that cell's face, from the
  // triangles of the cells passed, turn that region's parities into p's.
  const int64_t nx = grid_n_[0];
  const int64_t x = c % nx;
  int64_t end = x + 1;
  while (end < nx && end - x <= kWalkCells && cell_region_[size_t(c + end - x)] < 0) ++end;
  if (end - x > kWalkCells) return ray_label(p);
  thread_local std::vector<uint32_t> candidates, crossed;
  candidates.clear();
  for (int64_t k = c; k < c + end - x; ++k)
    candidates.insert(candidates.end(), cell_triangles_.begin() + cell_start_[size_t(k)],
                      cell_triangles_.begin() + cell_start_[size_t(k) + 1]);
  if (candidates.size() > kWalkTriangles) return ray_label(p);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  const double x_end = grid_origin_.x + grid_h_ * double(end);
  tree_->x_crossings_before(p, x_end, candidates.data(), candidates.size(), crossed);
  // The region past the last cell; beyond the grid every parity is even.
  thread_local std::vector<int> odd;
  odd.clear();
  if (end < nx) {
    const auto& set = region_set_[size_t(cell_region_[size_t(c + end - x)])];
    odd.assign(set.begin(), set.end());
  }
  toggle_crossed(crossed, odd);
  return complex_ ? label_of_odd(odd, p) : label_of_solids(odd);
}

void PolyhedralDomain::toggle_crossed(const std::vector<uint32_t>& crossed,
                                      std::vector<int>& odd) const {
  auto toggle = [&](int v) {
    const auto it = std::find(odd.begin(), odd.end(), v);
    if (it == odd.end())
      odd.push_back(v);
    else
      odd.erase(it);
  };
  for (uint32_t t : crossed) {
    if (!complex_) {
      if (closed_[surface_of_[t]]) toggle(surface_of_[t]);
      continue;
    }
    if (sides_[t].first > 0) toggle(sides_[t].first);
    if (sides_[t].second > 0) toggle(sides_[t].second);
  }
}

int PolyhedralDomain::label_of_odd(std::vector<int>& odd, const Vec3& p) const {
  if (odd.empty()) return 0;
  if (odd.size() > 1) {
    std::sort(odd.begin(), odd.end());
    throw DomainError("the complex's subdomain pairs disagree at " + util::format_point(p) +
                      ": subdomains " + std::to_string(odd[0]) + " and " + std::to_string(odd[1]) +
                      " both contain it");
  }
  return odd.front();
}

int64_t PolyhedralDomain::cell_of(const Vec3& p) const {
  int64_t index = 0;
  for (int i = 2; i >= 0; --i) {
    const double u = (p[i] - grid_origin_[i]) / grid_h_;
    if (!(u >= 0) || u >= double(grid_n_[i])) return -1;
    index = index * grid_n_[i] + int64_t(u);
  }
  return index;
}

int PolyhedralDomain::ray_label(const Vec3& p) const {
  thread_local std::vector<uint32_t> crossed;
  thread_local std::vector<int> odd;
  tree_->x_crossings(p, crossed);
  odd.clear();
  toggle_crossed(crossed, odd);
  return complex_ ? label_of_odd(odd, p) : label_of_solids(odd);
}

std::optional<SurfacePoint> PolyhedralDomain::intersect(const Vec3& a, const Vec3& b) const {
  if (!is_finite(a) || !is_finite(b))
    throw DomainError("segment query with a non-finite end " + util::format_point(a) + " - " +
                      util::format_point(b));
  // The part of the segment in the box (a little enlarged): a label point
  // can be far away (the circumcentre of a nearly flat tetrahedron outside a
  // planar face is at 1e18), and a hit computed along a segment that long
  // is off by its length times the rounding unit. Each clipped end is
  // computed from the segment's end nearer to it, with its parameter measured
  // from that end, so it is as accurate as the nearer end's distance allows.
  double ta0 = 0, ta1 = 1, tb0 = 0, tb1 = 1;  // from a towards b, from b towards a
  for (int i = 0; i < 3; ++i) {
    const double lo = clip_box_.min[i], hi = clip_box_.max[i];
    const double da = b[i] - a[i];
    if (da == 0) {
      if (a[i] < lo || a[i] > hi) return std::nullopt;
      continue;
    }
    double s0 = (lo - a[i]) / da, s1 = (hi - a[i]) / da;
    if (s0 > s1) std::swap(s0, s1);
    ta0 = std::max(ta0, s0);
    ta1 = std::min(ta1, s1);
    double u0 = (lo - b[i]) / -da, u1 = (hi - b[i]) / -da;
    if (u0 > u1) std::swap(u0, u1);
    tb0 = std::max(tb0, u0);
    tb1 = std::min(tb1, u1);
  }
  if (ta0 > ta1 || tb0 > tb1) return std::nullopt;
  // First box point from a = a + ta0 (b - a) = b + tb1 (a - b); last = a + ta1 (b - a)
  // = b + tb0 (a - b).
  const Vec3 p = ta0 == 0 ? a : ta0 <= 0.5 ? a + ta0 * (b - a) : b + tb1 * (a - b);
  const Vec3 q = tb0 == 0 ? b : tb0 <= 0.5 ? b + tb0 * (a - b) : a + ta1 * (b - a);
  thread_local std::vector<uint32_t> candidates;
  if (near_triangles(p, q, candidates)) {
    if (candidates.empty()) return std::nullopt;
    const auto hit = tree_->first_hit_among(p, q, candidates.data(), candidates.size());
    if (!hit) return std::nullopt;
    return SurfacePoint{hit->point, patch_[hit->triangle]};
  }
  const auto hit = tree_->first_hit(p, q);
  if (!hit) return std::nullopt;
  return SurfacePoint{hit->point, patch_[hit->triangle]};
}

std::optional<SurfacePoint> PolyhedralDomain::intersect_ray(const Vec3& origin,
                                                            const Vec3& direction) const {
  if (!is_finite(origin) || !is_finite(direction))
    throw DomainError("ray query with a non-finite origin " + util::format_point(origin) +
                      " or direction " + util::format_point(direction));
  if (direction == Vec3{}) return std::nullopt;
  const auto hit = tree_->ray_first_hit(origin, direction);
  if (!hit) return std::nullopt;
  return SurfacePoint{hit->point, patch_[hit->triangle]};
}

std::optional<Vec3> PolyhedralDomain::project(const Vec3& p, int patch, const Vec3& normal,
                                              double reach) const {
  if (!is_finite(p) || !(reach > 0)) return std::nullopt;
  const auto c = tree_->closest_point(p);
  if (c && patch_[c->triangle] == patch && c->squared_distance <= reach * reach) return c->point;
  return Domain::project(p, patch, normal, reach);
}

std::vector<SurfacePoint> PolyhedralDomain::initial_points(int n, uint64_t seed) const {
  // Triangles grouped by component, with their cumulative areas.
  std::vector<uint32_t> order(triangles_.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t l, uint32_t r) { return component_[l] < component_[r]; });
  std::vector<double> prefix(order.size() + 1, 0.0);
  for (size_t i = 0; i < order.size(); ++i) {
    const auto& f = triangles_[order[i]];
    prefix[i + 1] = prefix[i] + triangle_area(points_[f[0]], points_[f[1]], points_[f[2]]);
  }
  const double total = prefix.back();
  uint64_t state = seed * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull;
  std::vector<SurfacePoint> out;
  size_t begin = 0;
  while (begin < order.size()) {
    size_t end = begin;
    while (end < order.size() && component_[order[end]] == component_[order[begin]]) ++end;
    const double area = prefix[end] - prefix[begin];
    const double share = total > 0 ? double(std::max(n, 0)) * area / total : 0.0;
    const int count = std::max(kPointsPerComponent, int(std::lround(share)));
    for (int i = 0; i < count; ++i) {
      size_t k = begin + size_t(next_random(state) % (end - begin));
      if (area > 0) {
        const double u = prefix[begin] + next_unit(state) * area;
        k = size_t(std::upper_bound(prefix.begin() + begin + 1, prefix.begin() + end + 1, u) -
                   prefix.begin()) -
            1;
        k = std::min(std::max(k, begin), end - 1);
      }
      const uint32_t t = order[k];
      const auto& f = triangles_[t];
      // Uniform on the triangle: (1 - sqrt r1, sqrt r1 (1 - r2), sqrt r1 r2).
      const double r1 = std::sqrt(next_unit(state)), r2 = next_unit(state);
      const Vec3 p =
          (1 - r1) * points_[f[0]] + (r1 * (1 - r2)) * points_[f[1]] + (r1 * r2) * points_[f[2]];
      out.push_back({p, patch_[t]});
    }
    begin = end;
  }
  return out;
}

std::pair<int, int> PolyhedralDomain::patch_sides(int patch) const {
  if (patch < 1 || patch > int(patch_pairs_.size())) return {0, 0};
  return patch_pairs_[size_t(patch) - 1];
}

}  // namespace domain
}  // namespace tessa
