// Mesh output (io layer, the pipeline's last stage): the dispatch by file
// extension and the two plain text formats, medit .mesh and the OFF boundary
// surface. VTU and Gmsh live in their own files.
#include <algorithm>
#include <array>
#include <cctype>
#include <limits>
#include <string>
#include <vector>

#include "io/output.hpp"
#include "tessa/error.hpp"
#include "tessa/io.hpp"

namespace tessa {
namespace {

// The extension of the file name (text after its last dot), lower case; empty
// when the name has none.
std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

void write_mesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = lower_extension(path);
  if (ext == "mesh") return write_medit(path, mesh);
  if (ext == "vtu") return write_vtu(path, mesh);
  if (ext == "msh") return write_msh(path, mesh);
  if (ext == "off") return write_off(path, mesh);
  throw InputError(
      io::write_context(path) + ": " +
      (ext.empty() ? std::string("no file extension") : "unknown file extension '." + ext + "'") +
      " (expected .mesh, .vtu, .msh or .off)");
}

// Medit ASCII, version 2 (double precision). References: the feature index of
// each vertex (a corner's is its index), the curve of each edge, the patch of
// each triangle, the subdomain of each tetrahedron; Corners lists the
// vertices of dimension 0. Sections come in the order of libMeshb's keyword
// codes (Vertices 4, Edges 5, Triangles 6, Tetrahedra 8, Corners 13), as the
// tools built on it write them; readers find sections by keyword, and those
// that read in one pass (meshio, read_medit) only need Vertices first. Edges
// and Corners appear only when there are some.
void write_medit(const std::string& path, const Mesh& mesh) {
  io::check_mesh(mesh, io::write_context(path));
  io::OutputFile out(path);
  out.put("MeshVersionFormatted 2\nDimension 3\n");
  out.put("Vertices\n").put(mesh.vertices.size()).put('\n');
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vec3& p = mesh.vertices[v];
    out.put(p.x).put(' ').put(p.y).put(' ').put(p.z).put(' ').put(io::vertex_index(mesh, v));
    out.put('\n');
  }
  if (!mesh.edges.empty()) {
    out.put("Edges\n").put(mesh.edges.size()).put('\n');
    for (size_t i = 0; i < mesh.edges.size(); ++i) {
      for (uint32_t v : mesh.edges[i]) out.put(v + uint64_t(1)).put(' ');
      out.put(mesh.edge_curve[i]).put('\n');
    }
  }
  if (!mesh.triangles.empty()) {
    out.put("Triangles\n").put(mesh.triangles.size()).put('\n');
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (uint32_t v : mesh.triangles[i]) out.put(v + uint64_t(1)).put(' ');
      out.put(mesh.triangle_patch[i]).put('\n');
    }
  }
  if (!mesh.tetrahedra.empty()) {
    out.put("Tetrahedra\n").put(mesh.tetrahedra.size()).put('\n');
    for (size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
      for (uint32_t v : mesh.tetrahedra[i]) out.put(v + uint64_t(1)).put(' ');
      out.put(mesh.tetrahedron_subdomain[i]).put('\n');
    }
  }
  const std::vector<uint32_t> corners = io::corners(mesh);
  if (!corners.empty()) {
    out.put("Corners\n").put(corners.size()).put('\n');
    for (uint32_t v : corners) out.put(v + uint64_t(1)).put('\n');
  }
  out.put("End\n");
  out.close();
}

// OFF of the boundary of the meshed region: the triangles with the outside on
// one side, turned so that their normals point out, over the vertices they
// use (renumbered in order of first use).
void write_off(const std::string& path, const Mesh& mesh) {
  io::check_mesh(mesh, io::write_context(path));
  constexpr uint32_t kUnused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> new_id(mesh.vertices.size(), kUnused);
  std::vector<uint32_t> used;  // old ids in new order
  std::vector<std::array<uint32_t, 3>> faces;
  // A surface mesh (no tetrahedra) is all surface: internal patches too.
  const bool surface_mesh = mesh.tetrahedra.empty();
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!surface_mesh && !io::is_boundary_triangle(mesh, i)) continue;
    std::array<uint32_t, 3> f = mesh.triangles[i];
    // The normal points from sides[0] to sides[1]: outward unless the meshed
    // side is sides[1].
    if (mesh.triangle_sides[i][0] == 0 && mesh.triangle_sides[i][1] != 0) std::swap(f[1], f[2]);
    for (uint32_t& v : f) {
      if (new_id[v] == kUnused) {
        new_id[v] = uint32_t(used.size());
        used.push_back(v);
      }
      v = new_id[v];
    }
    faces.push_back(f);
  }
  io::OutputFile out(path);
  out.put("OFF\n").put(used.size()).put(' ').put(faces.size()).put(" 0\n");
  for (uint32_t v : used) {
    const Vec3& p = mesh.vertices[v];
    out.put(p.x).put(' ').put(p.y).put(' ').put(p.z).put('\n');
  }
  for (const auto& f : faces)
    out.put("3 ").put(f[0]).put(' ').put(f[1]).put(' ').put(f[2]).put('\n');
  out.close();
}

}  // namespace tessa
