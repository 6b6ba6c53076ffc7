// Gmsh MSH 4.1 ASCII output (io layer). One volume entity per subdomain, one
// surface entity per patch and one curve entity per curve, each carrying one
// physical group named after its label ("subdomain_3", "patch_7", "curve_2"),
// so that Gmsh and meshio see the labels as physical tags; and one point
// entity per corner (a Gmsh point has one position), in the physical group of
// its index ("corner_4"). Physical and entity tags equal the labels when all
// labels of that dimension are >= 1 (Gmsh tags must be positive); otherwise
// they are 1, 2, ... in label order and only the names carry the labels.
// Point entities take their labels as tags only when moreover no two corners
// share one; otherwise they are 1, 2, ... in order of label.
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "io/output.hpp"
#include "tessa/io.hpp"

namespace tessa {
namespace {

// The elements of one label: a Gmsh entity of dimension 1, 2 or 3.
struct Entity {
  int32_t label = 0;
  int64_t tag = 0;
  std::vector<uint32_t> elements;
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};
};

template <size_t N>
std::vector<Entity> group(const std::vector<std::array<uint32_t, N>>& elements,
                          const std::vector<int32_t>& labels, const std::vector<Vec3>& points) {
  std::map<int32_t, Entity> by_label;
  for (size_t i = 0; i < elements.size(); ++i) {
    Entity& e = by_label[labels[i]];
    e.elements.push_back(uint32_t(i));
    for (uint32_t v : elements[i]) {
      for (int k = 0; k < 3; ++k) {
        e.lo[k] = std::min(e.lo[k], points[v][k]);
        e.hi[k] = std::max(e.hi[k], points[v][k]);
      }
    }
  }
  std::vector<Entity> out;
  const bool labels_are_tags = by_label.empty() || by_label.begin()->first >= 1;
  for (auto& [label, e] : by_label) {
    e.label = label;
    e.tag = labels_are_tags ? int64_t(label) : int64_t(out.size()) + 1;
    out.push_back(std::move(e));
  }
  return out;
}

// A corner: a point entity of its own, in the physical group of its label.
struct Corner {
  int32_t label = 0;
  int64_t tag = 0, physical = 0;
  uint32_t vertex = 0;
};

std::vector<Corner> group_corners(const Mesh& mesh) {
  std::vector<Corner> out;
  for (uint32_t v : io::corners(mesh)) out.push_back({io::vertex_index(mesh, v), 0, 0, v});
  std::stable_sort(out.begin(), out.end(),
                   [](const Corner& a, const Corner& b) { return a.label < b.label; });
  const bool labels_are_tags = out.empty() || out.front().label >= 1;
  bool distinct = true;
  for (size_t i = 1; i < out.size(); ++i) distinct = distinct && out[i].label != out[i - 1].label;
  int64_t rank = 0;  // of the label among the labels
  for (size_t i = 0; i < out.size(); ++i) {
    if (i == 0 || out[i].label != out[i - 1].label) ++rank;
    out[i].physical = labels_are_tags ? int64_t(out[i].label) : rank;
    out[i].tag = labels_are_tags && distinct ? int64_t(out[i].label) : int64_t(i) + 1;
  }
  return out;
}

void put_entity(io::OutputFile& out, const Entity& e) {
  out.put(e.tag);
  for (int k = 0; k < 3; ++k) out.put(' ').put(e.lo[k]);
  for (int k = 0; k < 3; ++k) out.put(' ').put(e.hi[k]);
  out.put(" 1 ").put(e.tag).put(" 0\n");  // one physical tag, no bounding entities
}

template <size_t N>
void put_block(io::OutputFile& out, int dim, int type, const Entity& e,
               const std::vector<std::array<uint32_t, N>>& elements, uint64_t& next_tag) {
  out.put(dim).put(' ').put(e.tag).put(' ').put(type).put(' ').put(e.elements.size()).put('\n');
  for (uint32_t i : e.elements) {
    out.put(next_tag++);
    for (uint32_t v : elements[i]) out.put(' ').put(v + uint64_t(1));
    out.put('\n');
  }
}

}  // namespace

void write_msh(const std::string& path, const Mesh& mesh) {
  io::check_mesh(mesh, io::write_context(path));
  const std::vector<Entity> volumes =
      group(mesh.tetrahedra, mesh.tetrahedron_subdomain, mesh.vertices);
  const std::vector<Entity> surfaces = group(mesh.triangles, mesh.triangle_patch, mesh.vertices);
  const std::vector<Entity> curves = group(mesh.edges, mesh.edge_curve, mesh.vertices);
  const std::vector<Corner> corners = group_corners(mesh);
  size_t corner_groups = 0;
  for (size_t i = 0; i < corners.size(); ++i)
    corner_groups += i == 0 || corners[i].physical != corners[i - 1].physical;

  io::OutputFile out(path);
  out.put("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  const size_t groups = volumes.size() + surfaces.size() + curves.size() + corner_groups;
  if (groups != 0) {
    out.put("$PhysicalNames\n").put(groups).put('\n');
    for (const Entity& e : volumes)
      out.put("3 ").put(e.tag).put(" \"subdomain_").put(e.label).put("\"\n");
    for (const Entity& e : surfaces)
      out.put("2 ").put(e.tag).put(" \"patch_").put(e.label).put("\"\n");
    for (const Entity& e : curves)
      out.put("1 ").put(e.tag).put(" \"curve_").put(e.label).put("\"\n");
    for (size_t i = 0; i < corners.size(); ++i) {
      if (i != 0 && corners[i].physical == corners[i - 1].physical) continue;
      out.put("0 ").put(corners[i].physical).put(" \"corner_").put(corners[i].label).put("\"\n");
    }
    out.put("$EndPhysicalNames\n");
  }
  out.put("$Entities\n").put(corners.size()).put(' ').put(curves.size()).put(' ');
  out.put(surfaces.size()).put(' ').put(volumes.size()).put('\n');
  // A point: its tag, its position, its physical group (points have no
  // bounding box and no bounding entities).
  for (const Corner& c : corners) {
    const Vec3& p = mesh.vertices[c.vertex];
    out.put(c.tag).put(' ').put(p.x).put(' ').put(p.y).put(' ').put(p.z);
    out.put(" 1 ").put(c.physical).put('\n');
  }
  for (const Entity& e : curves) put_entity(out, e);
  for (const Entity& e : surfaces) put_entity(out, e);
  for (const Entity& e : volumes) put_entity(out, e);
  out.put("$EndEntities\n");

  // Every node in one block, classified on the first entity of the highest
  // dimension: a node block must name an existing entity, and elements may
  // use nodes of any block. Without any element there is no entity to hold
  // them.
  out.put("$Nodes\n");
  const size_t nv = mesh.vertices.size();
  int host_dim = -1;
  int64_t host_tag = 0;
  if (!volumes.empty()) {
    host_dim = 3, host_tag = volumes.front().tag;
  } else if (!surfaces.empty()) {
    host_dim = 2, host_tag = surfaces.front().tag;
  } else if (!curves.empty()) {
    host_dim = 1, host_tag = curves.front().tag;
  } else if (!corners.empty()) {
    host_dim = 0, host_tag = corners.front().tag;
  }
  if (host_dim >= 0 && nv > 0) {
    out.put("1 ").put(nv).put(" 1 ").put(nv).put('\n');
    out.put(host_dim).put(' ').put(host_tag).put(" 0 ").put(nv).put('\n');
    for (size_t v = 1; v <= nv; ++v) out.put(v).put('\n');
    for (const Vec3& p : mesh.vertices) out.put(p.x).put(' ').put(p.y).put(' ').put(p.z).put('\n');
  } else {
    out.put("0 0 0 0\n");
  }
  out.put("$EndNodes\n");

  const size_t blocks = volumes.size() + surfaces.size() + curves.size() + corners.size();
  const size_t ne =
      mesh.tetrahedra.size() + mesh.triangles.size() + mesh.edges.size() + corners.size();
  out.put("$Elements\n").put(blocks).put(' ').put(ne).put(' ');
  out.put(ne > 0 ? 1 : 0).put(' ').put(ne).put('\n');
  uint64_t next_tag = 1;
  for (const Entity& e : volumes) put_block(out, 3, 4, e, mesh.tetrahedra, next_tag);
  for (const Entity& e : surfaces) put_block(out, 2, 2, e, mesh.triangles, next_tag);
  for (const Entity& e : curves) put_block(out, 1, 1, e, mesh.edges, next_tag);  // 2-node lines
  for (const Corner& c : corners) {  // one 1-node point element per point entity
    out.put("0 ").put(c.tag).put(" 15 1\n").put(next_tag++).put(' ').put(c.vertex + uint64_t(1));
    out.put('\n');
  }
  out.put("$EndElements\n");
  out.close();
}

}  // namespace tessa
