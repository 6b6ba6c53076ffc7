// Private to the triangulation's sources (triangulation layer): what several
// of them share, a context's state and buffers, the small combinatorial
// tables and the conflict test that the insertion loop inlines.
#pragma once

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "geometry/predicates.hpp"
#include "triangulation/triangulation.hpp"

namespace tessa::triangulation {

// For the new vertex at position f of a tetrahedron: its three other
// positions i, each with the two positions j, k of the edge that facet i
// (which contains the new vertex) has away from it.
inline constexpr int8_t kOther[4][3][3] = {{{1, 2, 3}, {2, 1, 3}, {3, 1, 2}},
                                           {{0, 2, 3}, {2, 0, 3}, {3, 0, 2}},
                                           {{0, 1, 3}, {1, 0, 3}, {3, 0, 1}},
                                           {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}}};

// The key of the edge (a, b) in hash tables: the two ids, smaller first.
inline uint64_t edge_key(VertexId a, VertexId b) {
  return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
}

// True when b lists a's three (distinct) values in the same cyclic order.
inline bool same_cyclic_order(const VertexId a[3], const VertexId b[3]) {
  int k = 0;
  while (b[k] != a[0]) ++k;
  return b[(k + 1) % 3] == a[1];
}

// What a context holds (see Context in triangulation.hpp). One operation at
// a time uses it; nothing in the insertion loop allocates once the buffers
// are warm.
struct Context::State {
  using TetRecord = Triangulation::TetRecord;
  static constexpr uint64_t kRngSeed = 0x9E3779B97F4A7C15ull;

  // The last operation's lists: removed() and created(); the cavity search
  // uses `removed` as its queue.
  std::vector<TetId> removed, created;
  std::vector<TetId> undo_origins;  // see undo_origins()
  // Per tetrahedron slot a visit mark, 0 between operations: each operation
  // clears the marks it set (they are in cache then). One byte rather than a
  // 32-bit stamp that needs no clearing: the cavity search's mark lookups
  // miss the cache less in an array four times denser, which measured faster.
  std::vector<uint8_t, util::HugePageAllocator<uint8_t>> mark;
  TetId start = kNoTet;     // where a walk without a hint starts
  uint64_t rng = kRngSeed;  // xorshift state of the walk's facet order
  MoveStats move_stats;
  uint64_t locate_fallbacks = 0;

  // Back to a new state, keeping the buffers' memory.
  void reset() {
    removed.clear();
    created.clear();
    undo_origins.clear();
    start = kNoTet;
    rng = kRngSeed;
    move_stats = {};
    locate_fallbacks = 0;
    journal_valid = false;
  }

  // insertion

  struct Boundary {
    VertexId v[4];    // vertices of the new tetrahedron
    FacetSlot outer;  // the neighbour slot across the boundary facet
    uint8_t f;        // position of the new vertex in v
  };
  std::vector<Boundary> boundary;
  // The cone tetrahedron over facet f of a cavity tetrahedron (vertices tv),
  // with v in place of vertex f, and the outer slot across that facet.
  void add_boundary(const VertexId* tv, int f, VertexId v, FacetSlot outer) {
    Boundary b;
    std::memcpy(b.v, tv, sizeof b.v);
    b.v[f] = v;
    b.outer = outer;
    b.f = uint8_t(f);
    boundary.push_back(b);
  }
  // Open-addressing table keyed by an edge (two vertex ids), valued by a packed
  // facet slot; entries are live when their stamp matches.
  struct EdgeSlot {
    uint64_t key;
    FacetSlot value;
    uint32_t stamp;
  };
  std::vector<EdgeSlot> edges;
  uint32_t edge_stamp = 0;
  std::vector<uint32_t> vertex_stamp;  // per vertex, for hidden-vertex detection
  uint32_t vstamp = 0;

  // removal
  struct HoleFacet {
    std::array<VertexId, 3> k;  // sorted vertex ids
    uint32_t star_index;        // its tetrahedron's index in star; kNoTet: empty entry
  };
  std::vector<TetId> star, seeds, inside, main_of;
  // move
  std::vector<TetId> removed_first, created_first, removed_all, created_all;
  std::vector<std::pair<uint64_t, uint32_t>> recone_edges;  // (edge, boundary index)
  // The last move's journal, for undo_move(): the vertex, its old point and
  // weight, and the records of the tetrahedra the move deleted (old slot,
  // its record). Valid while the triangulation's generation and change count
  // are still these.
  struct Record {
    TetId slot;
    TetRecord rec;
  };
  std::vector<Record> journal;
  VertexId journal_v = kNoVertex;
  Vec3 journal_p;
  double journal_w = 0;
  bool journal_valid = false, journal_insert = false;
  uint64_t journal_generation = 0, journal_change = 0;
  // The insertion (or a move's insertion step) refuses to hide vertices
  // (Hiding::refuse).
  bool refuse_hiding = false;
  // A restored facet by its sorted vertex ids; FacetSlot(journal index, facet).
  struct JournalFacet {
    std::array<VertexId, 3> k;
    FacetSlot slot;
    bool operator<(const JournalFacet& o) const { return k < o.k; }
  };
  std::vector<JournalFacet> journal_keys;
  std::vector<VertexId> recone_vertices;
  std::vector<VertexId> link;
  std::vector<HoleFacet> facets;
  std::vector<FacetSlot> wall;
  std::vector<uint8_t> seen;
  // The removal's link triangulation and the context it is built through;
  // made on the first removal, cleared and reset on each one.
  struct Sub {
    Triangulation tri;
    Context ctx;
  };
  std::unique_ptr<Sub> sub;

  // The edge table for one star, with its slots, mask and stamp held in
  // registers: the star's stores into the records cannot be seen to alias them.
  struct EdgeTable {
    EdgeSlot* slots;
    size_t mask;
    uint32_t stamp;
    // Returns the value stored under key, or inserts value and returns none.
    FacetSlot match(uint64_t key, FacetSlot value) const {
      for (size_t h = size_t((key * 0x9E3779B97F4A7C15ull) >> 40) & mask;; h = (h + 1) & mask) {
        EdgeSlot& s = slots[h];
        if (s.stamp != stamp) {
          s = EdgeSlot{key, value, stamp};
          return FacetSlot();
        }
        // Each edge is shared by exactly two new facets, so a matched entry is
        // never looked up again; it stays (emptying it would cut probe chains).
        if (s.key == key) return s.value;
      }
    }
  };
  // An empty table for about n_edges edges.
  EdgeTable reset_edges(size_t n_edges) {
    size_t cap = 64;
    while (cap < 2 * n_edges) cap *= 2;
    if (edges.size() < cap) {
      edges.assign(cap, EdgeSlot{0, FacetSlot(), 0});
      edge_stamp = 0;
    }
    if (++edge_stamp == 0) {
      for (auto& e : edges) e.stamp = 0;
      edge_stamp = 1;
    }
    return {edges.data(), edges.size() - 1, edge_stamp};
  }
};

// The conflict test of the insertion loop, inlined there; kWeighted selects
// the power test or the (cheaper) insphere test.
template <bool kWeighted>
[[gnu::always_inline]] inline bool Triangulation::conflict_impl(TetId t, const Vec3& p, double wp,
                                                                VertexId key) const {
  const VertexId* tv = records_[t].v;
  if ((tv[0] == kGhost) | (tv[1] == kGhost) | (tv[2] == kGhost) | (tv[3] == kGhost)) [[unlikely]]
    return conflict_infinite(t, p, wp, key);
  const Vec3 &a = points_[tv[0]], &b = points_[tv[1]], &c = points_[tv[2]], &d = points_[tv[3]];
  if constexpr (!kWeighted) {
    const int s = geometry::detail::insphere_filter(a, b, c, d, p);
    if (s != 0) [[likely]] {
      ++geometry::detail::tls_predicate_stats.insphere_filter;
      return s > 0;
    }
    return geometry::insphere_sos(a, tv[0], b, tv[1], c, tv[2], d, tv[3], p, key) > 0;
  } else {
    const double* w = weights_.data();
    const double wa = w[tv[0]], wb = w[tv[1]], wc = w[tv[2]], wd = w[tv[3]];
    const int s = geometry::power_test(a, wa, b, wb, c, wc, d, wd, p, wp);
    if (s != 0) [[likely]]
      return s > 0;
    return geometry::power_test_sos(a, wa, tv[0], b, wb, tv[1], c, wc, tv[2], d, wd, tv[3], p, wp,
                                    key) > 0;
  }
}

}  // namespace tessa::triangulation
