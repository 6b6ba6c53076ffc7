// The initialize stage of the pipeline (mesher layer): the first vertices of
// the complex, from the domain's boundary sample or from an existing mesh,
// and the complex computed on them.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "mesher/mesh_complex.hpp"
#include "tessa/mesh.hpp"
#include "tessa/options.hpp"

namespace tessa::mesher {

// Inserts the caller's points (MeshOptions::initial_points, checked, every
// index set: pipeline::check_initial_points) with their dimension and index;
// when they span no tetrahedron (none given, fewer than four, coplanar),
// inserts them again together with the domain's initial boundary points
// (surface vertices on their patch), and when those span none either, with
// every point the domain's sample has. Then computes the complex. Throws
// DomainError, quoting the domain's sampling resolution, when there is no
// point at all (no caller's point, and the domain empty or smaller than its
// sampling) or only coplanar ones.
void initialize_from_domain(MeshComplex& complex, uint64_t seed, RefinementStats& stats,
                            std::span<const InitialPoint> given = {});

// How an existing mesh's weights are taken: kept (the optimizers resume a
// mesh as it is), or reset to 0 (refinement: its criteria are those of the
// Delaunay triangulation; the optimization stage exudes again).
enum class InputWeights { keep, reset };

// Inserts the vertices of `mesh` with their dimension and index, keeps its
// curve edges that are edges of the new triangulation (the others are
// counted in stats.input_edges_dropped) and computes the complex. `caller`
// names the API call in errors: InputError for a mesh without vertices or
// with coplanar ones, with per-vertex or per-edge arrays of the wrong size,
// or an edge naming a vertex that does not exist.
void initialize_from_mesh(MeshComplex& complex, const Mesh& mesh, uint64_t seed,
                          InputWeights weights, const std::string& caller, RefinementStats& stats);

}  // namespace tessa::mesher
