// STL input (io layer): a triangle surface for the polyhedral domains, from
// the ASCII or the binary form. STL repeats each corner in every facet, so
// corners are merged by their exact coordinates into shared points.
#include <array>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>

#include "io/surface_reader.hpp"
#include "io/surface_text.hpp"
#include "tessa/surface.hpp"

namespace tessa {
namespace {

using io::quoted;

// One point per distinct corner: bitwise-equal coordinates after adding +0.0,
// which turns -0.0 into 0.0 and changes nothing else (the readers refuse NaN
// first, whose bits could differ between equal-looking corners).
class PointMerger {
 public:
  explicit PointMerger(io::SurfaceBuilder& out) : out_(out) {}
  void reserve(size_t corners) { ids_.reserve(corners); }

  uint32_t id(Vec3 p) {
    const Key key{bits(p.x), bits(p.y), bits(p.z)};
    const auto [it, added] = ids_.try_emplace(key, uint32_t(out_.points()));
    if (added) out_.add_point(p + Vec3{0, 0, 0});
    return it->second;
  }

 private:
  using Key = std::array<uint64_t, 3>;
  static uint64_t bits(double c) { return std::bit_cast<uint64_t>(c + 0.0); }
  // A full 64-bit mix of all three words: coordinates of a grid differ in a
  // few mantissa bits only, and the map must not degrade to long chains.
  struct Hash {
    size_t operator()(const Key& k) const {
      uint64_t h = 0x9E3779B97F4A7C15ull;
      for (const uint64_t w : k) {
        h ^= w + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
        h ^= h >> 33;
        h *= 0xFF51AFD7ED558CCDull;
        h ^= h >> 33;
      }
      return size_t(h);
    }
  };
  io::SurfaceBuilder& out_;
  std::unordered_map<Key, uint32_t, Hash> ids_;
};

bool same_word(std::string_view token, std::string_view keyword) {
  if (token.size() != keyword.size()) return false;
  for (size_t i = 0; i < token.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(token[i])) != keyword[i]) return false;
  }
  return true;
}

bool starts_with_solid(std::string_view bytes) {
  size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return same_word(bytes.substr(i, 5), "solid");
}

// No control byte but white space: text (UTF-8 names included), not floats,
// whose bytes (the count's, a 0.0f's) include NUL and other control bytes.
bool is_text(std::string_view bytes) {
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 || u == 0x7f) && !std::isspace(u)) return false;
  }
  return true;
}

template <class T>
T load_le(const char* p) {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  return std::bit_cast<T>(b);
}

void add_triangle(io::SurfaceBuilder& out, const std::array<uint32_t, 3>& t, int patch,
                  const auto& fail) {
  std::array<uint32_t, 3> bad{};
  if (!out.add_face(t.data(), 3, patch, bad)) {
    fail("two corners are the same point (points " + io::triangle_text(bad, 1) + ")");
  }
}

// 80 bytes of header, the triangle count, then per triangle a normal, three
// corners (12 little-endian floats) and two attribute bytes.
TriangleSurface parse_binary(std::string_view bytes, const std::string& name, uint64_t n) {
  io::SurfaceBuilder out;
  out.reserve(size_t(n) / 2 + 3, size_t(n));
  PointMerger merge(out);
  merge.reserve(size_t(n) / 2 + 3);
  for (uint64_t i = 0; i < n; ++i) {
    const char* rec = bytes.data() + 84 + 50 * i;
    const auto fail = [&](const std::string& what) {
      io::fail_file(name,
                    "triangle " + std::to_string(i + 1) + " of " + std::to_string(n) + ": " + what);
    };
    std::array<uint32_t, 3> t{};
    for (int c = 0; c < 3; ++c) {
      const char* q = rec + 12 + 12 * c;
      const Vec3 p{load_le<float>(q), load_le<float>(q + 4), load_le<float>(q + 8)};
      if (!is_finite(p)) fail("non-finite coordinate");
      t[c] = merge.id(p);
    }
    add_triangle(out, t, 1, fail);
  }
  return out.take();
}

TriangleSurface parse_ascii(std::string_view bytes, const std::string& name) {
  io::SurfaceBuilder out;
  PointMerger merge(out);
  io::TextCursor in(bytes, name, 0);
  const auto expect = [&](std::string_view keyword, const std::string& where) {
    const std::string_view w = in.word();
    if (w.empty()) in.fail("truncated: the file ends in " + where);
    if (!same_word(w, keyword)) {
      in.fail("expected '" + std::string(keyword) + "' in " + where + ", found " + quoted(w));
    }
  };
  uint64_t facets = 0;
  int solids = 0;
  while (!in.at_end()) {
    expect("solid", "solid " + std::to_string(solids + 1));
    if (solids == std::numeric_limits<int>::max()) in.fail("too many solids");
    const int patch = ++solids;
    in.rest_of_line();  // the solid's name
    for (;;) {
      const std::string_view w = in.word();
      if (w.empty()) {
        in.fail("truncated: the file ends in solid " + std::to_string(patch) + " (no 'endsolid')");
      }
      if (same_word(w, "endsolid")) {
        in.rest_of_line();
        break;
      }
      const std::string what = "facet " + std::to_string(facets + 1);
      if (!same_word(w, "facet")) {
        in.fail("expected 'facet' or 'endsolid' in solid " + std::to_string(patch) + ", found " +
                quoted(w));
      }
      expect("normal", what);
      for (int k = 0; k < 3; ++k) in.number<double>(what + " normal");
      expect("outer", what);
      expect("loop", what);
      std::array<uint32_t, 3> t{};
      for (int c = 0; c < 3; ++c) {
        const std::string_view v = in.word();
        if (same_word(v, "endloop")) {
          in.fail(what + ": " + std::to_string(c) + " vertices (expected 3)");
        }
        if (v.empty()) in.fail("truncated: the file ends in " + what);
        if (!same_word(v, "vertex")) {
          in.fail("expected 'vertex' in " + what + ", found " + quoted(v));
        }
        Vec3 p;
        p.x = in.number<double>(what);
        p.y = in.number<double>(what);
        p.z = in.number<double>(what);
        if (!is_finite(p)) in.fail(what + ": non-finite coordinate");
        t[c] = merge.id(p);
      }
      const std::string_view end = in.word();
      if (same_word(end, "vertex")) in.fail(what + ": more than 3 vertices");
      if (end.empty()) in.fail("truncated: the file ends in " + what);
      if (!same_word(end, "endloop")) {
        in.fail("expected 'endloop' in " + what + ", found " + quoted(end));
      }
      expect("endfacet", what);
      ++facets;
      add_triangle(out, t, patch, [&](const std::string& m) { in.fail(what + ": " + m); });
    }
  }
  return out.take();
}

}  // namespace

namespace io {

TriangleSurface parse_stl(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) fail_file(name, "empty file");
  // "solid" starts many binary headers too: text decides, then the size.
  if (starts_with_solid(bytes) && is_text(bytes)) return parse_ascii(bytes, name);
  if (bytes.size() < 84) {
    fail_file(name, "not an STL file (not text starting with 'solid', and " +
                        std::to_string(bytes.size()) + " bytes, too short for binary STL)");
  }
  const uint64_t n = load_le<uint32_t>(bytes.data() + 80);
  const uint64_t need = 84 + 50 * n;
  if (bytes.size() != need) {
    fail_file(name, "binary STL of " + std::to_string(n) + " triangles needs " +
                        std::to_string(need) + " bytes, the file has " +
                        std::to_string(bytes.size()));
  }
  return parse_binary(bytes, name, n);
}

}  // namespace io

TriangleSurface read_stl(const std::string& path) {
  const io::FileText text = io::slurp(path);
  return io::parse_stl(text.view(), path);
}

}  // namespace tessa
