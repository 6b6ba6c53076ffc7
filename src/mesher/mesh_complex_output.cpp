// The mesh complex turned into a Mesh (extract) and checked against the
// domain (validate).
#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/constructions.hpp"
#include "mesher/mesh_complex.hpp"
#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa::mesher {

using triangulation::kFacet;
using triangulation::kGhost;

Mesh MeshComplex::extract() const {
  Mesh m;
  // Upper bounds: pages reserved but never written cost no memory.
  m.vertices.reserve(tri_.number_of_vertices());
  m.vertex_weight.reserve(tri_.number_of_vertices());
  m.vertex_dimension.reserve(tri_.number_of_vertices());
  m.vertex_index.reserve(tri_.number_of_vertices());
  m.tetrahedra.reserve(tri_.number_of_finite_tets());
  m.tetrahedron_subdomain.reserve(tri_.number_of_finite_tets());
  m.triangles.reserve(number_of_facets());
  m.triangle_patch.reserve(number_of_facets());
  m.triangle_sides.reserve(number_of_facets());
  // Vertices are numbered in order of first use.
  std::vector<uint32_t> index(tri_.vertex_capacity(), UINT32_MAX);
  auto use = [&](VertexId v) {
    if (index[v] == UINT32_MAX) {
      index[v] = uint32_t(m.vertices.size());
      m.vertices.push_back(tri_.point(v));
      m.vertex_weight.push_back(tri_.weight(v));
      m.vertex_dimension.push_back(vdim_[v]);
      m.vertex_index.push_back(vindex_[v]);
    }
    return index[v];
  };
  // One pass over the slots: each cell in the domain, and each facet of the
  // complex from its owner (slot order is deterministic for a given run).
  tri_.for_each_tet([&](TetId t) {
    const CellData& c = cells_[t];
    if (c.label > 0) {
      const VertexId* q = tri_.vertices(t);
      m.tetrahedra.push_back({use(q[0]), use(q[1]), use(q[2]), use(q[3])});
      m.tetrahedron_subdomain.push_back(c.label);
    }
    if (!c.rmask) return;
    for (int f = 0; f < 4; ++f) {
      if (!(c.rmask >> f & 1) || !owns(t, f)) continue;
      // Seen from its owner t: the right-hand normal points away from t.
      const VertexId a = tri_.vertex(t, kFacet[f][0]), b = tri_.vertex(t, kFacet[f][1]),
                     d = tri_.vertex(t, kFacet[f][2]);
      m.triangles.push_back({use(a), use(d), use(b)});
      m.triangle_patch.push_back(facet(t, f).patch);
      m.triangle_sides.push_back(
          {std::max(c.label, 0), std::max(cells_[tri_.neighbor(t, f)].label, 0)});
    }
  });
  // Curve edges, in order of their new vertex numbers.
  for (const auto& [key, curve] : edges_) {
    uint32_t a = use(VertexId(key >> 32)), b = use(VertexId(key));
    if (b < a) std::swap(a, b);
    m.edges.push_back({a, b});
    m.edge_curve.push_back(curve);
  }
  std::vector<size_t> order(m.edges.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t x, size_t y) { return m.edges[x] < m.edges[y]; });
  std::vector<std::array<uint32_t, 2>> edges(order.size());
  std::vector<int32_t> curves(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    edges[i] = m.edges[order[i]];
    curves[i] = m.edge_curve[order[i]];
  }
  m.edges = std::move(edges);
  m.edge_curve = std::move(curves);
  return m;
}

triangulation::ValidityReport MeshComplex::validate() const {
  auto fail = [](std::string m) { return triangulation::ValidityReport{false, "complex: " + m}; };
  if (const auto r = tri_.validate(); !r) return r;
  if (tri_.dimension() < 3) return {};
  if (cells_.size() < tri_.tet_capacity() || vdim_.size() < tri_.vertex_capacity())
    return fail("per-slot arrays are shorter than the triangulation's");
  std::string problem;
  size_t stored = 0;
  tri_.for_each_tet([&](TetId t) {
    if (!problem.empty()) return;
    const std::string name = "tetrahedron " + std::to_string(t);
    const CellData& c = cells_[t];
    if (tri_.is_infinite(t)) {
      if (c.label != -1) problem = name + " is infinite but labelled " + std::to_string(c.label);
    } else {
      const Vec3 cc = circumcentre(t);
      if (!(cc == c.cc)) {
        problem = name + " keeps a label point " + util::format_point(c.cc) +
                  " that is not its circumcentre " + util::format_point(cc);
        return;
      }
      const int label = domain_.subdomain(cc);
      if (label != c.label)
        problem = name + " is labelled " + std::to_string(c.label) + " but the domain says " +
                  std::to_string(label);
    }
  });
  if (!problem.empty()) return fail(problem);
  tri_.for_each_tet([&](TetId t) {
    for (int f = 0; f < 4 && problem.empty(); ++f) {
      const TetId n = tri_.neighbor(t, f);
      const int g = tri_.mirror_index(t, f);
      const std::string name =
          "facet " + std::to_string(f) + " of tetrahedron " + std::to_string(t);
      const bool here = in_complex(t, f), there = in_complex(n, g);
      const FacetInfo* info = facets_.find(FacetSlot(t, f));
      if (here != (info != nullptr)) {
        problem = name + ": its mask and the facet table disagree";
        return;
      }
      if (here != there) {
        problem = name + " is in the complex on one side only";
        return;
      }
      if (here) {
        ++stored;
        const FacetInfo* other = facets_.find(FacetSlot(n, g));
        if (!other || !(other->center == info->center) || other->patch != info->patch) {
          problem = name + " holds other data on its two sides";
          return;
        }
        for (int i = 0; i < 3; ++i)
          if (tri_.vertex(t, kFacet[f][i]) == kGhost) {
            problem = name + " is in the complex but passes through the ghost vertex";
            return;
          }
      }
      if (t > n) continue;  // the domain is asked once per facet
      const auto label = [&](TetId x) {
        return tri_.is_infinite(x) ? -1 : domain_.subdomain(cells_[x].cc);
      };
      const DualQuery q = dual_query(t, f, label(t), label(n));
      std::optional<SurfacePoint> s;
      if (q.asked) s = q.ray ? domain_.intersect_ray(q.a, q.b) : domain_.intersect(q.a, q.b);
      if (s.has_value() != here) {
        problem = name + (here ? " is in the complex but its dual crosses no surface"
                               : " is not in the complex but its dual crosses patch " +
                                     std::to_string(s->patch));
      } else if (s && (s->patch != info->patch || !(s->point == info->center))) {
        problem = name + " keeps patch " + std::to_string(info->patch) + " at " +
                  util::format_point(info->center) + " but the domain says patch " +
                  std::to_string(s->patch) + " at " + util::format_point(s->point);
      }
    }
  });
  if (!problem.empty()) return fail(problem);
  if (stored != facets_.size()) return fail("the facet table holds facets of dead tetrahedra");
  triangulation::Context ctx;
  for (const auto& [key, curve] : edges_) {
    const VertexId a = VertexId(key >> 32), b = VertexId(key);
    TetId t;
    int i, j;
    if (!tri_.find_edge(ctx, a, b, t, i, j))
      return fail("curve " + std::to_string(curve) + " edge " + std::to_string(a) + "-" +
                  std::to_string(b) + " is not an edge of the triangulation");
  }
  return {};
}

}  // namespace tessa::mesher
