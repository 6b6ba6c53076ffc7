// Vertex moves and weight changes on the mesh complex, for the optimizers
// (optimize layer): every move is followed by the update of the complex
// (labels of the new cells, facets of the restricted surface) and kept only if
// the complex stays sound and the quality around the vertex is good enough;
// otherwise it is undone, which restores the same triangulation and complex
// (the regular triangulation is unique, the oracle deterministic).
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "mesher/mesh_complex.hpp"
#include "tessa/domain.hpp"

namespace tessa::optimize {

using triangulation::TetId;
using triangulation::VertexId;

// Smallest dihedral angle of a tetrahedron in degrees, from the face normals
// (fast; the quality report uses the careful quality.hpp version).
double fast_min_dihedral(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

class Mover {
 public:
  // Gives the complex an oracle cache for the Mover's lifetime (undos ask the
  // same questions again).
  explicit Mover(mesher::MeshComplex& complex);
  ~Mover();
  Mover(const Mover&) = delete;
  Mover& operator=(const Mover&) = delete;

  const triangulation::Triangulation& tri() const { return tri_; }
  const mesher::MeshComplex& complex() const { return c_; }
  const Domain& domain() const { return domain_; }

  bool in_mesh(TetId t) const { return c_.in_domain(t); }
  // fast_min_dihedral of a finite tetrahedron, cached per slot and version
  // (the scans over all tetrahedra are the optimizers' most frequent call).
  double angle(TetId t) const {
    const uint32_t ver = c_.version(t) + 1;
    if (t < cache_version_.size() && cache_version_[t] == ver) return cache_angle_[t];
    return compute_angle(t, ver);
  }
  // Smallest angle over the tetrahedra of the mesh around v (180 if none),
  // with v placed at p (the star's combinatorics kept: a prediction).
  double star_min(VertexId v) const;
  // Stops early (returning a value <= beat) once it is known to be <= beat.
  double star_min_at(VertexId v, const Vec3& p, double beat = -1) const;
  // The tetrahedra around v (finite and infinite), cached until the next move.
  const std::vector<TetId>& star(VertexId v) const { return cached_star(v).tets; }
  // The vertices adjacent to v (kGhost included when v is on the hull),
  // appended to out.
  void adjacent_vertices(VertexId v, std::vector<VertexId>& out) const {
    tri_.adjacent_vertices(ctx_, v, out);
  }
  double shortest_edge(VertexId v) const;
  // Smallest angle over all tetrahedra of the mesh.
  double mesh_min() const;

  // Whether the smoothers may move v (corners and protected curve vertices,
  // of dimensions 0 and 1, never move), and whether it moves on a surface.
  // Surface vertices whose facets lie on more than one patch sit near a curve
  // where surfaces meet, which is not protected yet: the smoothers leave them
  // (their averaged targets drag the junction along the patch: 2-3% of a
  // subdomain's volume on torus+sphere), and their surface neighbours too
  // (smoother.cpp).
  bool movable(VertexId v) const {
    const int d = c_.vertex_dimension(v);
    return d == 3 || (d == 2 && on_one_patch(v));
  }
  // Whether the perturber may: every surface vertex, on its own patch, those
  // near a junction with a cap on the volume a move passes between
  // subdomains. Without protection refinement leaves junction vertices about
  // a tenth of the facet size off the curve, so freezing them kept no curve:
  // on torus+sphere at sizes 0.16-0.3 letting them move raised the final
  // minimum dihedral angle from a mean of 12.8 to 13.7 degrees (14.1 without
  // the cap), their mean distance to the curve within 0.0005 of before.
  bool perturbable(VertexId v) const { return c_.vertex_dimension(v) >= 2; }
  bool on_one_patch(VertexId v) const;
  bool on_surface(VertexId v) const { return c_.vertex_dimension(v) == 2; }
  // Unit normal of the surface at surface vertex v (from its facets of the
  // complex on its own patch), or nullopt when it has none.
  std::optional<Vec3> normal(VertexId v) const;
  // p brought back onto surface vertex v's patch (Domain::project, with the
  // normal n and `reach`); nullopt when the domain finds no point of it.
  std::optional<Vec3> project(VertexId v, const Vec3& p, const Vec3& n, double reach) const;

  // Moves v to (p, w). Kept when: every facet of the complex in the changed
  // region has its vertices on surfaces, every surface vertex there keeps a
  // facet of the complex (unless it had none: facetless_vertices), a volume
  // vertex stays in its subdomain, and the smallest angle of the mesh
  // tetrahedra the move created is > must_beat (>= when `allow_equal`).
  // Otherwise undone. Returns whether it was kept; *created_min receives the
  // smallest angle of the created tetrahedra. With `max_exchange` finite,
  // the move is also undone when it passes more than that share of the
  // changed region's volume from one subdomain (or the outside) to another:
  // half the sum over labels of |volume after - volume before|. A move that
  // would hide a vertex (the moved one, or one it comes close to: weights)
  // is refused before anything changes.
  bool try_move(VertexId v, const Vec3& p, double w, double must_beat, bool allow_equal = false,
                double* created_min = nullptr, double max_exchange = INFINITY);

  // Inserts a volume vertex of subdomain `subdomain` at p (weight 0), the
  // search starting at `hint`. Kept when p is in that subdomain, no vertex is
  // hidden (the cavity has none inside), the region stays sound (as for
  // try_move) and the smallest angle of the mesh tetrahedra it created beats
  // the smallest of those it replaced; otherwise removed again (the regular
  // triangulation, and so the complex, is a function of its vertices).
  bool try_insert(const Vec3& p, int subdomain, TetId hint);

  // Tetrahedra the last kept move or insertion created (alive now).
  std::span<const TetId> last_created() const { return ctx_.created(); }

  // Surface vertices without a facet of the complex when the Mover was made
  // (refinement leaves them on components too small for its sample). A move
  // may leave them so; any other surface vertex must keep a facet.
  size_t facetless_vertices() const { return facetless_count_; }

  size_t attempts() const { return attempts_; }
  size_t undone() const { return undone_; }

 private:
  double compute_angle(TetId t, uint32_t version) const;
  bool region_sound(VertexId v) const;
  bool boundary_only(TetId t) const;  // all four corners on surfaces
  double created_min() const;
  // The share of the changed region's volume the last move passed between
  // labels (see try_move); between relabelling and the facets' update.
  double exchanged_share(VertexId moved) const;
  // The triangulation's part of a move (false: refused, nothing changed).
  bool apply(VertexId v, const Vec3& p, double w);
  // Whether a created tetrahedron of the mesh is no better than must_beat,
  // from the geometry and the labels of the bad ones only (the complex
  // unchanged): the move would be refused.
  bool fails_before_labels(double must_beat, bool allow_equal);

  mesher::MeshComplex& c_;
  triangulation::Triangulation& tri_;
  mesher::MoveRecord record_;  // what the last move's relabelling replaced
  // The moves' and the queries' context (the queries only mark tetrahedra:
  // they may run from const members).
  mutable triangulation::Context ctx_;
  const Domain& domain_;
  struct StarTet {
    TetId t;
    VertexId ids[4];  // v first, orientation kept
    Vec3 a, b, c;     // the points of ids[1..3]
    Vec3 n0;          // normal of the face (a, b, c), as in fast_min_dihedral
    double inv0;      // 1 / |n0| (0 when flat)
    bool boundary;    // boundary_only(t)
  };
  const std::vector<StarTet>& star_geometry(VertexId v) const;

  // Stars (and their geometry) of the last few vertices asked about, until
  // the next change of the triangulation.
  struct CachedStar {
    VertexId v = triangulation::kNoVertex;
    std::vector<TetId> tets;
    std::vector<StarTet> geometry;
    bool geometry_valid = false;
  };
  CachedStar& cached_star(VertexId v) const;
  void forget_stars();
  mutable std::array<CachedStar, 4> stars_;
  mutable size_t next_star_ = 0;
  mutable std::vector<TetId> scratch_;
  mutable std::vector<TetId> old_slots_;  // scratch of exchanged_share
  mutable std::vector<VertexId> old_vertices_;
  mutable std::vector<std::pair<int, double>> label_volume_;
  mutable std::vector<uint32_t> cache_version_;  // version + 1 of the cached angle; 0: none
  mutable std::vector<double> cache_angle_;
  std::vector<uint8_t> facetless_;  // per vertex id: facetless at the start
  size_t facetless_count_ = 0;
  size_t attempts_ = 0, undone_ = 0;
};

}  // namespace tessa::optimize
