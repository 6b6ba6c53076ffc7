// Wavefront OBJ input (io layer): a triangle surface for the polyhedral
// domains. One statement a line; only vertices, faces and the two statements
// that can name patches (g, usemtl) matter, the rest is skipped.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/surface_reader.hpp"
#include "io/surface_text.hpp"
#include "tessa/surface.hpp"

namespace tessa {
namespace {

// Names numbered from 1 in the order the faces first use them; the current
// name is numbered only when a face uses it, so that a group with no face
// takes no number.
class PatchNames {
 public:
  void set(std::string_view name) {
    current_ = std::string(name);
    id_ = 0;
  }
  int id() {
    if (id_ == 0) id_ = ids_.try_emplace(current_, int(ids_.size()) + 1).first->second;
    return id_;
  }
  size_t count() const { return ids_.size(); }

 private:
  std::unordered_map<std::string, int> ids_;
  std::string current_;  // "" before the first statement
  int id_ = 0;
};

}  // namespace

namespace io {

TriangleSurface parse_obj(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) fail_file(name, "empty file");
  TextCursor in(bytes, name, '#');
  SurfaceBuilder out;
  PatchNames groups, materials;
  bool saw_group = false, saw_material = false;
  // Per triangle, its group and its material; which becomes the patch is
  // known at the end.
  std::vector<int> group_of, material_of;
  std::vector<uint32_t> face;
  uint64_t faces = 0;
  while (!in.at_end()) {
    const std::string_view key = in.line_word();
    if (key == "v") {
      const std::string what = "vertex " + std::to_string(out.points() + 1);
      Vec3 p;
      p.x = in.line_number<double>(what);
      p.y = in.line_number<double>(what);
      p.z = in.line_number<double>(what);
      if (!is_finite(p)) in.fail(what + ": non-finite coordinate");
      if (out.points() == std::numeric_limits<uint32_t>::max()) {
        in.fail("more than 2^32 - 1 vertices");
      }
      out.add_point(p);
    } else if (key == "f") {
      const std::string what = "face " + std::to_string(++faces);
      face.clear();
      for (std::string_view t = in.line_word(); !t.empty(); t = in.line_word()) {
        // v, v/vt, v//vn or v/vt/vn: the vertex is before the first slash.
        const std::string_view index = t.substr(0, t.find('/'));
        const int64_t v = in.parse<int64_t>(index, what);
        const uint64_t n = out.points();
        // -1 is the last vertex so far; 0 names none.
        const int64_t id = v < 0 ? int64_t(n) + v : v - 1;
        if (v == 0 || id < 0 || uint64_t(id) >= n) {
          in.fail(what + ": vertex index " + std::to_string(v) + " out of range " +
                  index_range(1, n) + (n == 0 ? "" : " (or -1..-" + std::to_string(n) + ")"));
        }
        face.push_back(uint32_t(id));
      }
      if (face.size() < 3) {
        in.fail(what + ": " + std::to_string(face.size()) + " vertices (at least 3)");
      }
      std::array<uint32_t, 3> bad{};
      if (!out.add_face(face.data(), face.size(), 1, bad)) {
        in.fail(what + ": triangle with a repeated vertex (" + triangle_text(bad, 1) + ")");
      }
      group_of.resize(out.triangles(), groups.id());
      material_of.resize(out.triangles(), materials.id());
    } else if (key == "g") {
      saw_group = true;
      groups.set(in.rest_of_line());
    } else if (key == "usemtl") {
      saw_material = true;
      materials.set(in.rest_of_line());
    }
    in.next_line();
  }
  TriangleSurface s = out.take();
  // The statement naming more patches wins, g on a tie; neither: patch 1.
  if (saw_group && (!saw_material || groups.count() >= materials.count())) {
    s.patch = std::move(group_of);
  } else if (saw_material) {
    s.patch = std::move(material_of);
  }
  return s;
}

}  // namespace io

TriangleSurface read_obj(const std::string& path) {
  const io::FileText text = io::slurp(path);
  return io::parse_obj(text.view(), path);
}

}  // namespace tessa
