// read_surface (io layer): the surface readers by extension.
#include <cctype>
#include <string>

#include "io/file_text.hpp"
#include "tessa/error.hpp"
#include "tessa/surface.hpp"

namespace tessa {

TriangleSurface read_surface(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) {
    ext = path.substr(dot + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  }
  if (ext == "off") return read_off(path);
  if (ext == "stl") return read_stl(path);
  if (ext == "obj") return read_obj(path);
  if (ext == "ply") return read_ply(path);
  throw InputError(
      io::read_context(path) + ": " +
      (ext.empty() ? std::string("no file extension") : "unknown file extension '." + ext + "'") +
      " (expected .off, .stl, .obj or .ply)");
}

TriangleSurface join_surfaces(const std::vector<TriangleSurface>& surfaces) {
  TriangleSurface all;
  for (const TriangleSurface& s : surfaces) {
    const auto base = static_cast<uint32_t>(all.points.size());
    all.points.insert(all.points.end(), s.points.begin(), s.points.end());
    for (const auto& t : s.triangles)
      all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    all.patch.insert(all.patch.end(), s.patch.begin(), s.patch.end());
  }
  return all;
}

}  // namespace tessa
