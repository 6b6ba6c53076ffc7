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
// subdomain none of its tetrahedra has, and places there a seed: the four
// corners of a regular tetrahedron inscribed in a ball around a point of that
// subdomain, a ball empty of vertices, so that the tetrahedron is Delaunay
// and takes that subdomain's label (its circumcentre is the ball's centre);
// its facets then enter the complex and refinement goes on from them. The
// corners are volume vertices (dimension 3, index their subdomain). Orphans
// next to one seeded in the same call wait for the next call (they are
// likely on the same unseen part, which refinement may reach from that
// seed). Returns the number of seeds placed; `delta` gets what came in and
// is still there.
size_t seed_unseen_parts(MeshComplex& complex, triangulation::Context& ctx,
                         std::span<const VertexId> orphans, ComplexDelta& delta);

}  // namespace tessa::mesher
