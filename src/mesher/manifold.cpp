// The manifold passes: non-manifold edges and vertices of the surface mesh.
#include "mesher/manifold.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace tessa::mesher {

using triangulation::kFacet;

std::vector<FacetSlot> non_manifold_facets(const MeshComplex& complex, Manifold manifold) {
  if (manifold == Manifold::non_manifold) return {};
  const Triangulation& tri = complex.triangulation();
  std::map<std::pair<VertexId, VertexId>, std::vector<FacetSlot>> edges;
  std::map<VertexId, std::vector<FacetSlot>> around;
  complex.for_each_facet([&](TetId t, int f, const FacetInfo&) {
    const FacetSlot slot(t, f);
    VertexId v[3];
    for (int i = 0; i < 3; ++i) v[i] = tri.vertex(t, kFacet[f][i]);
    for (int i = 0; i < 3; ++i) {
      const VertexId a = std::min(v[i], v[(i + 1) % 3]), b = std::max(v[i], v[(i + 1) % 3]);
      edges[{a, b}].push_back(slot);
      around[v[i]].push_back(slot);
    }
  });
  std::vector<FacetSlot> bad;
  for (const auto& [e, fs] : edges) {
    const bool boundary = fs.size() == 1;
    if (fs.size() > 2 || (boundary && manifold == Manifold::manifold))
      bad.insert(bad.end(), fs.begin(), fs.end());
  }
  // A vertex is manifold when its facets form one fan: count the components
  // of the facets around it, linked through shared edges.
  for (const auto& [v, fs] : around) {
    std::vector<int> comp(fs.size());
    for (size_t i = 0; i < fs.size(); ++i) comp[i] = int(i);
    auto find = [&](int i) {
      while (comp[i] != i) i = comp[i] = comp[comp[i]];
      return i;
    };
    auto verts = [&](FacetSlot slot, VertexId out[3]) {
      for (int i = 0; i < 3; ++i) out[i] = tri.vertex(slot.tet(), kFacet[slot.facet()][i]);
    };
    for (size_t i = 0; i < fs.size(); ++i)
      for (size_t j = i + 1; j < fs.size(); ++j) {
        VertexId a[3], b[3];
        verts(fs[i], a);
        verts(fs[j], b);
        int shared = 0;
        for (VertexId x : a)
          for (VertexId y : b) shared += x == y;
        if (shared >= 2) comp[find(int(i))] = find(int(j));
      }
    int components = 0;
    for (size_t i = 0; i < fs.size(); ++i) components += find(int(i)) == int(i);
    if (components > 1) bad.insert(bad.end(), fs.begin(), fs.end());
  }
  std::sort(bad.begin(), bad.end(), [](FacetSlot a, FacetSlot b) { return a.packed < b.packed; });
  bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
  return bad;
}

}  // namespace tessa::mesher
