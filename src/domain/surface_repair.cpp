// The repair of a triangle surface before meshing: merging coincident
// vertices, dropping degenerate and duplicate triangles, orienting each piece
// consistently (outward when closed). Never moves a point and never touches a
// self-intersection (domain layer; the CLI's --repair calls it).
#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "domain/surface_edges.hpp"
#include "geometry/predicates.hpp"
#include "tessa/surface.hpp"

namespace tessa {
namespace {

using domain::EdgeUse;
using domain::SurfaceTriangle;

constexpr uint32_t kNone = UINT32_MAX;

std::string count_of(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Step 1: each used, finite vertex takes the smallest used id with exactly
// its coordinates (== on doubles, so -0.0 joins 0.0). Returns the count.
size_t merge_coincident(TriangleSurface& s) {
  const size_t np = s.points.size();
  std::vector<uint8_t> used(np, 0);
  for (const SurfaceTriangle& f : s.triangles) {
    for (uint32_t v : f) {
      if (v < np) used[v] = 1;
    }
  }
  std::vector<uint32_t> ids;
  for (size_t v = 0; v < np; ++v) {
    if (used[v] && is_finite(s.points[v])) ids.push_back(static_cast<uint32_t>(v));
  }
  const std::vector<Vec3>& p = s.points;
  std::sort(ids.begin(), ids.end(), [&](uint32_t a, uint32_t b) {
    if (p[a].x != p[b].x) return p[a].x < p[b].x;
    if (p[a].y != p[b].y) return p[a].y < p[b].y;
    if (p[a].z != p[b].z) return p[a].z < p[b].z;
    return a < b;
  });
  std::vector<uint32_t> canonical(np);
  for (size_t v = 0; v < np; ++v) canonical[v] = static_cast<uint32_t>(v);
  size_t merged = 0;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i + 1;
    for (; j < ids.size() && p[ids[j]] == p[ids[i]]; ++j) {
      canonical[ids[j]] = ids[i];
      ++merged;
    }
    i = j;
  }
  if (merged == 0) return 0;
  for (SurfaceTriangle& f : s.triangles) {
    for (uint32_t& v : f) {
      if (v < np) v = canonical[v];
    }
  }
  return merged;
}

// Step 3 for one surface whose in-range triangles all have distinct indices.
void orient(TriangleSurface& s, SurfaceRepair& r) {
  const size_t nt = s.triangles.size(), np = s.points.size();
  std::vector<uint8_t> usable(nt, 0);
  for (size_t t = 0; t < nt; ++t) {
    usable[t] =
        domain::indices_in_range(s.triangles[t], np) && domain::indices_distinct(s.triangles[t]);
  }
  const std::vector<EdgeUse> uses = domain::sorted_edge_uses(s.triangles, usable);
  // Neighbours across manifold edges, and whether the neighbour traverses the
  // edge in the same direction (then one of the two must flip).
  std::vector<uint32_t> neighbour(3 * nt, kNone);
  std::vector<uint8_t> same(3 * nt, 0);
  for (size_t i = 0; i < uses.size();) {
    size_t j = i + 1;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i == 2) {
      const EdgeUse& x = uses[i];
      const EdgeUse& y = uses[i + 1];
      neighbour[3 * x.triangle + x.corner] = y.triangle;
      neighbour[3 * y.triangle + y.corner] = x.triangle;
      same[3 * x.triangle + x.corner] = same[3 * y.triangle + y.corner] = x.forward == y.forward;
    }
    i = j;
  }
  // Pieces by breadth-first walks from their smallest triangle.
  std::vector<uint32_t> piece(nt, kNone), queue;
  std::vector<uint8_t> flip(nt, 0);
  std::vector<uint8_t> conflict, closed;
  std::vector<uint32_t> seed;
  for (size_t t0 = 0; t0 < nt; ++t0) {
    if (!usable[t0] || piece[t0] != kNone) continue;
    const uint32_t id = static_cast<uint32_t>(seed.size());
    seed.push_back(static_cast<uint32_t>(t0));
    conflict.push_back(0);
    piece[t0] = id;
    queue.assign(1, static_cast<uint32_t>(t0));
    for (size_t q = 0; q < queue.size(); ++q) {
      const uint32_t t = queue[q];
      for (int k = 0; k < 3; ++k) {
        const uint32_t n = neighbour[3 * t + k];
        if (n == kNone) continue;
        const uint8_t want = flip[t] ^ same[3 * t + k];
        if (piece[n] == kNone) {
          piece[n] = id;
          flip[n] = want;
          queue.push_back(n);
        } else if (flip[n] != want) {
          conflict[id] = 1;
        }
      }
    }
  }
  // A piece is closed when each edge of its triangles has exactly two uses
  // in the piece (a non-manifold edge may hold two of each of several
  // pieces: two cubes sharing an edge).
  closed.assign(seed.size(), 1);
  std::vector<uint32_t> run_pieces;
  for (size_t i = 0; i < uses.size();) {
    size_t j = i + 1;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i != 2) {
      run_pieces.clear();
      for (size_t u = i; u < j; ++u) run_pieces.push_back(piece[uses[u].triangle]);
      std::sort(run_pieces.begin(), run_pieces.end());
      for (size_t a = 0; a < run_pieces.size();) {
        size_t b = a + 1;
        while (b < run_pieces.size() && run_pieces[b] == run_pieces[a]) ++b;
        if (b - a != 2) closed[run_pieces[a]] = 0;
        a = b;
      }
    }
    i = j;
  }
  // Outward for closed pieces: the signed volume with the flips applied.
  std::vector<double> volume(seed.size(), 0.0);
  for (size_t t = 0; t < nt; ++t) {
    if (!usable[t] || !closed[piece[t]]) continue;
    const SurfaceTriangle& f = s.triangles[t];
    const Vec3 o = s.points[s.triangles[seed[piece[t]]][0]];
    const Vec3 a = s.points[f[0]] - o, b = s.points[f[1]] - o, c = s.points[f[2]] - o;
    const double v = dot(a, cross(b, c));
    volume[piece[t]] += flip[t] ? -v : v;
  }
  for (size_t id = 0; id < seed.size(); ++id) {
    if (conflict[id]) {
      ++r.unorientable_components;
      if (r.unorientable_first.size() < SurfaceFaults<uint32_t>::kExamples) {
        r.unorientable_first.push_back(seed[id]);
      }
    } else {
      ++r.oriented_components;
    }
  }
  for (size_t t = 0; t < nt; ++t) {
    if (!usable[t] || conflict[piece[t]]) continue;
    const bool inward = closed[piece[t]] && volume[piece[t]] < 0.0;
    if (flip[t] != static_cast<uint8_t>(inward)) {
      std::swap(s.triangles[t][1], s.triangles[t][2]);
      ++r.flipped_triangles;
    }
  }
}

}  // namespace

std::string SurfaceRepair::summary() const {
  std::vector<std::string> parts;
  if (merged_vertices > 0)
    parts.push_back("merged " + count_of(merged_vertices, "vertex", "vertices"));
  if (dropped_degenerate > 0) {
    parts.push_back("dropped " +
                    count_of(dropped_degenerate, "degenerate triangle", "degenerate triangles"));
  }
  if (dropped_duplicates > 0) {
    parts.push_back("dropped " +
                    count_of(dropped_duplicates, "duplicate triangle", "duplicate triangles"));
  }
  if (flipped_triangles > 0) {
    parts.push_back("flipped " + count_of(flipped_triangles, "triangle", "triangles"));
  }
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : ", ") + p;
  if (out.empty()) out = "nothing to repair";
  if (unorientable_components > 0) {
    out += "; " + count_of(unorientable_components, "piece", "pieces") + " could not be oriented (";
    if (unorientable_first.size() < unorientable_components) out += "first: ";
    for (size_t i = 0; i < unorientable_first.size(); ++i) {
      out += (i > 0 ? ", triangle " : "triangle ") + std::to_string(unorientable_first[i]);
    }
    out += ")";
  }
  return out;
}

SurfaceRepair repair_surface(TriangleSurface& s) {
  domain::check_surface_size(s.triangles.size(), s.points.size());
  SurfaceRepair r;
  r.merged_vertices = merge_coincident(s);

  // Step 2: which triangles stay. Triangles with a bad index, or on a point
  // the exact predicates cannot take, are kept as they are.
  const size_t nt = s.triangles.size(), np = s.points.size();
  std::vector<uint8_t> keep(nt, 1);
  std::vector<std::pair<SurfaceTriangle, uint32_t>> sorted;
  sorted.reserve(nt);
  for (size_t t = 0; t < nt; ++t) {
    const SurfaceTriangle& f = s.triangles[t];
    if (!domain::indices_in_range(f, np)) continue;
    if (!domain::indices_distinct(f)) {
      keep[t] = 0;
      ++r.dropped_degenerate;
      continue;
    }
    const Vec3 &a = s.points[f[0]], &b = s.points[f[1]], &c = s.points[f[2]];
    if (geometry::in_supported_range(a) && geometry::in_supported_range(b) &&
        geometry::in_supported_range(c) && geometry::collinear(a, b, c)) {
      keep[t] = 0;
      ++r.dropped_degenerate;
      continue;
    }
    SurfaceTriangle key = f;
    std::sort(key.begin(), key.end());
    sorted.emplace_back(key, static_cast<uint32_t>(t));
  }
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].first == sorted[i - 1].first) {
      keep[sorted[i].second] = 0;  // a later copy (ids ascend within a run)
      ++r.dropped_duplicates;
    }
  }
  const bool with_patch = s.patch.size() == nt;
  size_t out = 0;
  for (size_t t = 0; t < nt; ++t) {
    if (!keep[t]) continue;
    s.triangles[out] = s.triangles[t];
    if (with_patch) s.patch[out] = s.patch[t];
    ++out;
  }
  s.triangles.resize(out);
  if (with_patch) s.patch.resize(out);

  orient(s, r);
  return r;
}

}  // namespace tessa
