// The manifold passes of refinement (mesher layer): the facets of the complex
// around its non-manifold edges and vertices, and around its boundary edges
// when a closed surface is asked for, which the refiner then refines.
#pragma once

#include <cstdint>
#include <vector>

#include "mesher/mesh_complex.hpp"
#include "tessa/options.hpp"

namespace tessa::mesher {

// The facets (owner side, sorted by slot) around the edges shared by
// more than two facets of the complex, the vertices whose facets form more
// than one fan, and, for Manifold::manifold, the edges on one facet only.
// Empty for Manifold::non_manifold.
std::vector<FacetSlot> non_manifold_facets(const MeshComplex& complex, Manifold manifold);

}  // namespace tessa::mesher
