// Parts of the domain that the complex does not see (mesher layer, called by
// the refine stage when its queues run dry). Delaunay refinement only refines
// what is in the complex: a boundary component none of whose Voronoi edges
// crosses it (a small ball whose few sample points span no tetrahedron with
// its centre inside, a shell thinner than its sample's spacing) has no facet,
// so no criterion ever asks for a point on it, and the run ends "done"
// without it. Its sample points stay behind as surface vertices of no facet:
// that is the sign looked for here, and where the seeds go.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "mesher/mesh_complex.hpp"

namespace tessa::mesher {

// Surface vertices (dimension 2) that are a vertex of no facet of the
// complex, in increasing id order.
std::vector<VertexId> orphan_surface_vertices(const MeshComplex& complex);

// For the given orphan surface vertices: looks near each (within half the distance to
// its nearest neighbour, where no other vertex is closer) for a point whose
// subdomain none of its tetrahedra has, and places a seed around it, of one
// of two kinds:
// - surface seeds, the first time an orphan is seeded: where the rays from
//   that point towards the corners of a regular tetrahedron leave its
//   subdomain, surface vertices (dimension 2) that spread the unseen part's
//   sample around it, so that a tetrahedron of the sample has its
//   circumcentre inside and its facets enter the complex;
// - volume seeds, for an orphan whose surface seeds left it an orphan (a
//   part too thin for a tetrahedron of surface points to hold a centre
//   inside, like a shell thinner than its sample): the four corners of a
//   regular tetrahedron inscribed in a ball around that point, a ball empty
//   of vertices, so that the tetrahedron is Delaunay and takes that
//   subdomain's label (its circumcentre is the ball's centre), the corners
//   volume vertices (dimension 3, index their subdomain).
// Volume seeds come second because they sit close to the surface: a facet
// with a volume vertex fails the topology criterion, so the surface around
// them is refined until their Voronoi cells leave it (300 balls of radius
// 0.06: some balls took 5 times the median's vertices, with edges of 0.002,
// and the last slivers, all four corners on the surface, stopped the
// optimizers at 8.9 degrees; with surface seeds first 15).
// Refinement goes on from the facets that come in. Orphans next to one
// seeded in the same call wait for the next call (they are likely on the
// same unseen part, which refinement may reach from that seed). `surface_tried`
// (per vertex id, grown as needed) marks the orphans that had surface seeds.
// Returns the number of seeds placed; `delta` gets what came in and is still
// there.
size_t seed_unseen_parts(MeshComplex& complex, triangulation::Context& ctx,
                         std::span<const VertexId> orphans, bool allow_surface,
                         std::vector<char>& surface_tried, ComplexDelta& delta);

}  // namespace tessa::mesher
