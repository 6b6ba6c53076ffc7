// OFF input (io layer): a triangle surface for the polyhedral domains, as
// write_off and other tools write it. Token by token, one record a line (what
// follows a record on its line, colours or normals, is skipped).
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/surface_reader.hpp"
#include "io/surface_text.hpp"
#include "tessa/surface.hpp"

namespace tessa {
namespace io {

TriangleSurface parse_off(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) fail_file(name, "empty file");
  TextCursor in(bytes, name, '#');
  const std::string_view key = in.word();
  if (key != "OFF" && key != "COFF" && key != "NOFF" && key != "CNOFF") {
    in.fail("not an OFF file (expected 'OFF', found " + quoted(key) + ")");
  }
  const auto nv = in.number<uint64_t>("the vertex count");
  const auto nf = in.number<uint64_t>("the face count");
  in.number<uint64_t>("the edge count");
  in.next_line();
  // Each record is at least one token and its separator: counts the rest of
  // the file cannot hold are refused before anything is allocated for them
  // (a valid vertex takes 6 bytes, "0 0 0\n", a face 8: the arrays get room
  // for no more than that).
  const uint64_t room = in.remaining() + 1;
  if (nv > room / 2 || nf > room / 2 || nv + nf > room / 2) {
    in.fail("vertex count " + std::to_string(nv) + " and face count " + std::to_string(nf) +
            " do not fit in the " + std::to_string(in.remaining()) + " bytes after the header");
  }
  if (nv > std::numeric_limits<uint32_t>::max()) in.fail("more than 2^32 - 1 vertices");
  SurfaceBuilder out;
  out.reserve(size_t(std::min(nv, room / 6)), size_t(std::min(nf, room / 8)));
  for (uint64_t i = 0; i < nv; ++i) {
    const std::string what = "vertex " + std::to_string(i + 1) + " of " + std::to_string(nv);
    Vec3 p;
    p.x = in.number<double>(what);
    p.y = in.line_number<double>(what);
    p.z = in.line_number<double>(what);
    if (!is_finite(p)) in.fail(what + ": non-finite coordinate");
    out.add_point(p);
    in.next_line();
  }
  std::vector<uint32_t> face;
  for (uint64_t i = 0; i < nf; ++i) {
    const std::string what = "face " + std::to_string(i + 1) + " of " + std::to_string(nf);
    const auto k = in.number<uint64_t>(what);
    if (k < 3) in.fail(what + ": " + std::to_string(k) + " vertices (at least 3)");
    // Each index takes two bytes: a count the line cannot hold is no face.
    if (k > in.remaining() / 2 + 1) in.fail("truncated: the file ends in " + what);
    face.clear();
    for (uint64_t j = 0; j < k; ++j) {
      const auto v = in.line_number<int64_t>(what);
      if (v < 0 || uint64_t(v) >= nv) {
        in.fail(what + ": vertex index " + std::to_string(v) + " out of range " +
                index_range(0, nv));
      }
      face.push_back(uint32_t(v));
    }
    std::array<uint32_t, 3> bad{};
    if (!out.add_face(face.data(), face.size(), 1, bad)) {
      in.fail(what + ": triangle with a repeated vertex (" + triangle_text(bad, 0) + ")");
    }
    in.next_line();
  }
  return out.take();
}

}  // namespace io

TriangleSurface read_off(const std::string& path) {
  const io::FileText text = io::slurp(path);
  return io::parse_off(text.view(), path);
}

}  // namespace tessa
