// The boundary sampler (domain layer): crossings of a labeled grid, their
// clusters, spreading about n of them over the boundary and a few over every
// cluster, then one intersect query per chosen crossing. See the contract in
// boundary_sampler.hpp.
#include "domain/boundary_sampler.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa::domain {

namespace {

// A component needs a few points, not one, before Delaunay refinement can see
// it: with a single vertex on a small closed surface no Voronoi edge of the
// initial triangulation need cross that surface.
constexpr int kPointsPerComponent = 8;

// Grid point numbers and their (i, j, k) (SamplingGrid's numbering).
class Lattice {
 public:
  explicit Lattice(const SamplingGrid& grid)
      : grid_(grid),
        n1_{grid.cells[0] + 1, grid.cells[1] + 1, grid.cells[2] + 1},
        stride_{1, static_cast<std::uint32_t>(n1_[0]),
                static_cast<std::uint32_t>(n1_[0]) * static_cast<std::uint32_t>(n1_[1])} {}

  int cells(int axis) const { return grid_.cells[axis]; }
  int max_cells() const { return std::max({grid_.cells[0], grid_.cells[1], grid_.cells[2]}); }
  // The step between the numbers of neighbouring points along an axis.
  std::uint32_t stride(int axis) const { return stride_[axis]; }
  std::uint32_t id(int i, int j, int k) const {
    return static_cast<std::uint32_t>(i + n1_[0] * (j + n1_[1] * k));
  }
  void coords(std::uint32_t v, int& i, int& j, int& k) const {
    const auto nx = static_cast<std::uint32_t>(n1_[0]), ny = static_cast<std::uint32_t>(n1_[1]);
    i = static_cast<int>(v % nx);
    j = static_cast<int>((v / nx) % ny);
    k = static_cast<int>(v / nx / ny);
  }
  Vec3 position(std::uint32_t v) const {
    int i, j, k;
    coords(v, i, j, k);
    return grid_.point(i, j, k);
  }

 private:
  const SamplingGrid& grid_;
  int n1_[3];
  std::uint32_t stride_[3];
};

// A grid segment (an edge, or for small clusters a cell diagonal) whose
// endpoint labels differ.
struct Crossing {
  std::uint32_t u, v;
  int patch;
  int cluster = -1;
};

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  // The smaller index becomes the root, so roots do not depend on the order
  // of the unions.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b) parent_[b] = a;
    if (b < a) parent_[a] = b;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Twice the grid coordinates of a crossing's midpoint (integers, at most
// 2 kMaxSamplingCells = 2^10).
struct Doubled {
  int x, y, z;
};

Doubled doubled_midpoint(const Lattice& grid, const Crossing& c) {
  int i0, j0, k0, i1, j1, k1;
  grid.coords(c.u, i0, j0, k0);
  grid.coords(c.v, i1, j1, k1);
  return {i0 + i1, j0 + j1, k0 + k1};
}

// Spreading: one crossing per (cluster, block) of a grid of blocks `block`
// half-cells wide (the unit of doubled coordinates); the one whose midpoint is
// nearest the block centre (lowest index on ties). Block coordinates take 11
// bits each and cluster numbers (below the 2^31 edges a grid can have) the
// 31 above them.
std::uint64_t block_key(const Crossing& c, const Doubled& d, int block) {
  const auto bx = static_cast<std::uint64_t>(d.x / block);
  const auto by = static_cast<std::uint64_t>(d.y / block);
  const auto bz = static_cast<std::uint64_t>(d.z / block);
  return (static_cast<std::uint64_t>(c.cluster) << 33) | (bx << 22) | (by << 11) | bz;
}

std::size_t count_blocks(const std::vector<Crossing>& crossings, const std::vector<Doubled>& mid,
                         int block) {
  std::vector<std::uint64_t> keys(crossings.size());
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    keys[m] = block_key(crossings[m], mid[m], block);
  }
  std::sort(keys.begin(), keys.end());
  return static_cast<std::size_t>(std::unique(keys.begin(), keys.end()) - keys.begin());
}

std::vector<std::uint32_t> choose_per_block(const std::vector<Crossing>& crossings,
                                            const std::vector<Doubled>& mid, int block) {
  struct Entry {
    std::uint64_t key;
    double distance;
    std::uint32_t index;
  };
  std::vector<Entry> entries(crossings.size());
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    const auto offset = [block](int doubled) {
      return doubled - (block * (doubled / block) + 0.5 * block);
    };
    const double dx = offset(mid[m].x), dy = offset(mid[m].y), dz = offset(mid[m].z);
    entries[m] = {block_key(crossings[m], mid[m], block), dx * dx + dy * dy + dz * dz,
                  static_cast<std::uint32_t>(m)};
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    if (a.key != b.key) return a.key < b.key;
    if (a.distance != b.distance) return a.distance < b.distance;
    return a.index < b.index;
  });
  std::vector<std::uint32_t> picked;
  for (std::size_t e = 0; e < entries.size(); ++e) {
    if (e == 0 || entries[e].key != entries[e - 1].key) picked.push_back(entries[e].index);
  }
  return picked;
}

// Morton (Z-order) code of doubled coordinates below 2^11: a space-filling
// curve order, so that an even stride along it thins a point set evenly.
std::uint64_t morton(const Doubled& d) {
  std::uint64_t code = 0;
  for (int bit = 10; bit >= 0; --bit) {
    code = (code << 3) | (std::uint64_t((d.x >> bit) & 1) << 2) |
           (std::uint64_t((d.y >> bit) & 1) << 1) | std::uint64_t((d.z >> bit) & 1);
  }
  return code;
}

// About n crossings spread over the whole boundary: blocks of a size found by
// bisection (at least n occupied, fewer at one half-cell more; the whole grid
// when that still leaves n), one crossing per block, then (blocks come in
// steps) an even stride along the Morton order down to exactly n.
void choose_spread(const std::vector<Crossing>& crossings, const std::vector<Doubled>& mid,
                   int max_cells, std::size_t n, std::vector<char>& chosen) {
  if (n == 0) return;
  if (n >= crossings.size()) {
    std::fill(chosen.begin(), chosen.end(), 1);
    return;
  }
  int lo = 1, hi = 2 * max_cells;  // count(lo) >= n > count(hi), unless count(hi) >= n
  if (count_blocks(crossings, mid, hi) >= n) {
    lo = hi;
  } else {
    while (hi - lo > 1) {
      const int block = (lo + hi) / 2;
      if (count_blocks(crossings, mid, block) >= n) {
        lo = block;
      } else {
        hi = block;
      }
    }
  }
  std::vector<std::uint32_t> picked = choose_per_block(crossings, mid, lo);
  if (picked.size() > n) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> by_code(picked.size());
    for (std::size_t i = 0; i < picked.size(); ++i)
      by_code[i] = {morton(mid[picked[i]]), picked[i]};
    std::sort(by_code.begin(), by_code.end());
    std::vector<std::uint32_t> kept(n);
    for (std::size_t i = 0; i < n; ++i) kept[i] = by_code[i * picked.size() / n].second;
    picked = std::move(kept);
  }
  for (const std::uint32_t m : picked) chosen[m] = 1;
}

// Farthest-point sampling inside one cluster until it has `want` chosen
// crossings (Gonzalez's greedy 2-approximation of the k-centre problem).
void spread_in_cluster(const std::vector<Doubled>& doubled,
                       const std::vector<std::uint32_t>& members, std::size_t want,
                       std::vector<char>& chosen) {
  std::vector<Vec3> mid(members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const Doubled& d = doubled[members[m]];
    mid[m] = Vec3{double(d.x), double(d.y), double(d.z)};
  }
  std::vector<double> gap(members.size(), std::numeric_limits<double>::infinity());
  std::size_t have = 0;
  const auto take = [&](std::size_t m) {
    chosen[members[m]] = 1;
    ++have;
    for (std::size_t o = 0; o < members.size(); ++o) {
      gap[o] = std::min(gap[o], squared_distance(mid[o], mid[m]));
    }
  };
  for (std::size_t m = 0; m < members.size(); ++m) {
    if (chosen[members[m]]) take(m);
  }
  if (have == 0) {  // start from the crossing nearest the cluster's centroid
    Vec3 centroid;
    for (const Vec3& p : mid) centroid += p;
    centroid = centroid / double(mid.size());
    std::size_t best = 0;
    for (std::size_t m = 1; m < mid.size(); ++m) {
      if (squared_distance(mid[m], centroid) < squared_distance(mid[best], centroid)) best = m;
    }
    take(best);
  }
  while (have < want) {
    std::size_t far = 0;
    for (std::size_t m = 1; m < members.size(); ++m) {
      if (gap[m] > gap[far]) far = m;
    }
    if (gap[far] == 0.0) break;  // every crossing already chosen
    take(far);
  }
}

// The crossings of a grid and their clusters.
struct Clustered {
  std::vector<Crossing> crossings;
  std::vector<std::vector<std::uint32_t>> members;  // per cluster, increasing
};

// Crossing grid edges, in increasing order of their id 3 * v + axis, and
// their clusters: crossings of the same patch on the edges of one cell
// belong together; edges are shared by neighbouring cells, so a cluster
// follows a connected patch component across the grid. Clusters are
// numbered in order of their first crossing.
template <class Label>
Clustered cluster_edges(const Lattice& grid, std::span<const Label> labels,
                        const std::function<int(int, int)>& patch) {
  Clustered out;
  std::vector<Crossing>& crossings = out.crossings;
  std::vector<std::uint32_t> edge_ids;
  const std::uint32_t stride[3] = {grid.stride(0), grid.stride(1), grid.stride(2)};
  for (int k = 0; k <= grid.cells(2); ++k) {
    for (int j = 0; j <= grid.cells(1); ++j) {
      for (int i = 0; i <= grid.cells(0); ++i) {
        const std::uint32_t v = grid.id(i, j, k);
        const int ijk[3] = {i, j, k};
        for (int axis = 0; axis < 3; ++axis) {
          if (ijk[axis] == grid.cells(axis)) continue;
          const std::uint32_t w = v + stride[axis];
          if (labels[v] == labels[w]) continue;
          crossings.push_back({v, w, patch(labels[v], labels[w])});
          edge_ids.push_back(3 * v + static_cast<std::uint32_t>(axis));
        }
      }
    }
  }
  if (crossings.empty()) return out;

  UnionFind sets(crossings.size());
  const auto crossing_of = [&](std::uint32_t v, int axis) {
    const std::uint32_t id = 3 * v + static_cast<std::uint32_t>(axis);
    const auto it = std::lower_bound(edge_ids.begin(), edge_ids.end(), id);
    return static_cast<std::uint32_t>(it - edge_ids.begin());
  };
  for (int k = 0; k < grid.cells(2); ++k) {
    for (int j = 0; j < grid.cells(1); ++j) {
      for (int i = 0; i < grid.cells(0); ++i) {
        const std::uint32_t v0 = grid.id(i, j, k);
        bool uniform = true;
        for (int c = 1; c < 8 && uniform; ++c) {
          const std::uint32_t corner =
              v0 + (c & 1 ? stride[0] : 0) + (c & 2 ? stride[1] : 0) + (c & 4 ? stride[2] : 0);
          uniform = labels[corner] == labels[v0];
        }
        if (uniform) continue;
        std::uint32_t found[12];
        int count = 0;
        for (int axis = 0; axis < 3; ++axis) {
          const std::uint32_t s1 = stride[(axis + 1) % 3], s2 = stride[(axis + 2) % 3];
          for (const std::uint32_t start : {v0, v0 + s1, v0 + s2, v0 + s1 + s2}) {
            if (labels[start] != labels[start + stride[axis]]) {
              found[count++] = crossing_of(start, axis);
            }
          }
        }
        for (int a = 0; a < count; ++a) {
          for (int b = a + 1; b < count; ++b) {
            if (crossings[found[a]].patch == crossings[found[b]].patch) {
              sets.unite(found[a], found[b]);
            }
          }
        }
      }
    }
  }
  std::vector<int> cluster_of_root(crossings.size(), -1);
  int clusters = 0;
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    const std::uint32_t root = sets.find(static_cast<std::uint32_t>(m));
    if (cluster_of_root[root] < 0) cluster_of_root[root] = clusters++;
    crossings[m].cluster = cluster_of_root[root];
  }
  out.members.resize(clusters);
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    out.members[crossings[m].cluster].push_back(static_cast<std::uint32_t>(m));
  }
  return out;
}

// Small clusters (a component about a cell across) have too few edge
// crossings to spread points on: add the cell diagonals from their grid
// points that cross the same patch (labels are already known there).
template <class Label>
void add_diagonals(const Lattice& grid, std::span<const Label> labels,
                   const std::function<int(int, int)>& patch, Clustered& c) {
  for (std::size_t cluster = 0; cluster < c.members.size(); ++cluster) {
    std::vector<std::uint32_t>& members = c.members[cluster];
    if (members.size() >= static_cast<std::size_t>(kPointsPerComponent)) continue;
    const int own = c.crossings[members.front()].patch;
    std::set<std::pair<std::uint32_t, std::uint32_t>> segments;
    for (const std::uint32_t m : members) {
      for (const std::uint32_t x : {c.crossings[m].u, c.crossings[m].v}) {
        int i, j, k;
        grid.coords(x, i, j, k);
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              if (std::abs(dx) + std::abs(dy) + std::abs(dz) < 2) continue;  // not a diagonal
              const int a = i + dx, b = j + dy, e = k + dz;
              if (a < 0 || b < 0 || e < 0 || a > grid.cells(0) || b > grid.cells(1) ||
                  e > grid.cells(2)) {
                continue;
              }
              const std::uint32_t w = grid.id(a, b, e);
              if (labels[x] == labels[w] || patch(labels[x], labels[w]) != own) continue;
              segments.insert({std::min(x, w), std::max(x, w)});
            }
          }
        }
      }
    }
    for (const auto& [u, w] : segments) {
      members.push_back(static_cast<std::uint32_t>(c.crossings.size()));
      c.crossings.push_back({u, w, own, static_cast<int>(cluster)});
    }
  }
}

// The chosen crossings in output order: about n spread over the boundary,
// then the few of every cluster; one per cluster first (its lowest chosen
// crossing), then the rest in crossing order.
std::vector<std::uint32_t> choose(const Lattice& grid, const Clustered& c, std::size_t n) {
  const std::vector<Crossing>& crossings = c.crossings;
  std::vector<Doubled> mid(crossings.size());
  for (std::size_t m = 0; m < crossings.size(); ++m) mid[m] = doubled_midpoint(grid, crossings[m]);
  std::vector<char> chosen(crossings.size(), 0);
  choose_spread(crossings, mid, grid.max_cells(), n, chosen);
  for (const std::vector<std::uint32_t>& members : c.members) {
    const std::size_t want =
        std::min(members.size(), static_cast<std::size_t>(kPointsPerComponent));
    std::size_t have = 0;
    for (const std::uint32_t m : members) have += chosen[m];
    if (have < want) spread_in_cluster(mid, members, want, chosen);
  }

  std::vector<std::uint32_t> order;
  std::vector<char> listed(crossings.size(), 0);
  for (const std::vector<std::uint32_t>& members : c.members) {
    std::uint32_t first = std::numeric_limits<std::uint32_t>::max();
    for (const std::uint32_t m : members) {
      if (chosen[m]) first = std::min(first, m);
    }
    order.push_back(first);
    listed[first] = 1;
  }
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    if (chosen[m] && !listed[m]) order.push_back(static_cast<std::uint32_t>(m));
  }
  return order;
}

// Crossings that end at a common grid point lying on the surface can
// converge to one point: drop every point within the tolerance of an earlier
// one (sweep along x).
std::vector<SurfacePoint> drop_duplicates(const std::vector<SurfacePoint>& points,
                                          double tolerance) {
  std::vector<std::size_t> by_x(points.size());
  for (std::size_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) {
    if (points[a].point.x != points[b].point.x) return points[a].point.x < points[b].point.x;
    return a < b;
  });
  std::vector<char> dropped(points.size(), 0);
  const double tolerance2 = tolerance * tolerance;
  for (std::size_t s = 0; s < by_x.size(); ++s) {
    for (std::size_t t = s + 1; t < by_x.size(); ++t) {
      const SurfacePoint& a = points[by_x[s]];
      const SurfacePoint& b = points[by_x[t]];
      if (b.point.x - a.point.x > tolerance) break;
      if (squared_distance(a.point, b.point) <= tolerance2) {
        dropped[std::max(by_x[s], by_x[t])] = 1;
      }
    }
  }
  std::vector<SurfacePoint> result;
  result.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!dropped[i]) result.push_back(points[i]);
  }
  return result;
}

void check_grid(const SamplingGrid& grid) {
  for (int axis = 0; axis < 3; ++axis) {
    const int cells = grid.cells[axis];
    if (cells < 1 || cells > kMaxSamplingCells) {
      throw DomainError("sampling grid has " + std::to_string(cells) + " cells along " +
                        std::string(1, "xyz"[axis]) + ", not in 1.." +
                        std::to_string(kMaxSamplingCells));
    }
  }
  if (!is_finite(grid.origin)) {
    throw DomainError("sampling grid origin " + util::format_point(grid.origin) + " is not finite");
  }
  const Vec3& s = grid.spacing;
  if (!(s.x > 0.0 && s.y > 0.0 && s.z > 0.0) || !is_finite(s)) {
    throw DomainError("sampling grid spacing " + util::format_point(s) +
                      " must be positive and finite");
  }
}

}  // namespace

namespace {

template <class Label>
std::vector<SurfacePoint> sample(const SamplingGrid& grid, std::span<const Label> labels,
                                 const BoundaryQueries& queries, int n) {
  check_grid(grid);
  if (labels.size() != grid.point_count()) {
    throw DomainError("sampling grid of " + std::to_string(grid.point_count()) + " points given " +
                      std::to_string(labels.size()) + " labels");
  }
  if (!queries.intersect || !queries.patch) {
    throw DomainError("boundary sampling needs both an intersect query and a patch numbering");
  }
  if (!(queries.tolerance >= 0.0) || !std::isfinite(queries.tolerance)) {
    throw DomainError("boundary sampling tolerance " + util::format_number(queries.tolerance) +
                      " must be non-negative and finite");
  }
  const Lattice lattice(grid);
  Clustered clustered = cluster_edges(lattice, labels, queries.patch);
  if (clustered.crossings.empty()) return {};
  add_diagonals(lattice, labels, queries.patch, clustered);
  const std::vector<std::uint32_t> order =
      choose(lattice, clustered, static_cast<std::size_t>(std::max(n, 0)));

  std::vector<SurfacePoint> points;
  points.reserve(order.size());
  for (const std::uint32_t m : order) {
    const Crossing& c = clustered.crossings[m];
    const std::optional<SurfacePoint> hit =
        queries.intersect(lattice.position(c.u), lattice.position(c.v));
    if (hit) points.push_back(*hit);  // always, unless the labels disagree with the domain
  }
  return drop_duplicates(points, queries.tolerance);
}

}  // namespace

std::vector<SurfacePoint> sample_grid_boundary(const SamplingGrid& grid,
                                               std::span<const int> labels,
                                               const BoundaryQueries& queries, int n) {
  return sample(grid, labels, queries, n);
}

std::vector<SurfacePoint> sample_grid_boundary(const SamplingGrid& grid,
                                               std::span<const std::uint16_t> labels,
                                               const BoundaryQueries& queries, int n) {
  return sample(grid, labels, queries, n);
}

std::vector<SurfacePoint> sample_grid_boundary(const SamplingGrid& grid,
                                               std::span<const std::uint8_t> labels,
                                               const BoundaryQueries& queries, int n) {
  return sample(grid, labels, queries, n);
}

std::vector<SurfacePoint> sample_grid_boundary(const SamplingGrid& grid,
                                               const LabelingFunction& label,
                                               const BoundaryQueries& queries, int n) {
  check_grid(grid);
  if (!label) throw DomainError("boundary sampling needs a labeling function");
  std::vector<int> labels(grid.point_count());
  std::size_t v = 0;
  for (int k = 0; k <= grid.cells[2]; ++k) {
    for (int j = 0; j <= grid.cells[1]; ++j) {
      for (int i = 0; i <= grid.cells[0]; ++i) labels[v++] = label(grid.point(i, j, k));
    }
  }
  return sample_grid_boundary(grid, labels, queries, n);
}

}  // namespace tessa::domain
