// Exact intersection tests between two closed triangles, for the surface
// checks' self-intersection search (geometry layer). Decided with orient3d,
// orient2d and segment_meets_triangle (triangle_tree.hpp) only: no tolerance.
// Every triangle must be non-degenerate (its corners not collinear) and its
// points in the predicates' supported range.
#pragma once

#include "geometry/vec3.hpp"

namespace tessa::geometry {

// Do the closed triangles (p0, p1, p2) and (q0, q1, q2) meet? For triangles
// that share no vertex.
bool triangles_meet(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0, const Vec3& q1,
                    const Vec3& q2);

// The closed triangles (v, p1, p2) and (v, q1, q2) share the corner v: do they
// meet anywhere but at v?
bool triangles_meet_beyond_vertex(const Vec3& v, const Vec3& p1, const Vec3& p2, const Vec3& q1,
                                  const Vec3& q2);

// The closed triangles (u, v, p) and (u, v, q) share the edge uv: do they meet
// anywhere but on it? Only when they are coplanar with p and q on the same
// side of the line uv (folded onto each other).
bool triangles_meet_beyond_edge(const Vec3& u, const Vec3& v, const Vec3& p, const Vec3& q);

}  // namespace tessa::geometry
