// Medit .mesh input (io layer): the mesh that `tessa optimize` starts from, as
// write_medit or another tool wrote it. The file is read in one piece and
// tokenized by hand (std::from_chars); what medit does not store (vertex
// dimensions, tetrahedron orientation, triangle sides) is recovered after.
#include "io/medit_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/file_text.hpp"
#include "tessa/error.hpp"
#include "tessa/io.hpp"

namespace tessa {
namespace {

using io::quoted;
using io::read_context;

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

bool is_space(char c) {
  return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

bool same_keyword(std::string_view token, std::string_view keyword) {
  if (token.size() != keyword.size()) return false;
  for (size_t i = 0; i < token.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(token[i])) !=
        std::tolower(static_cast<unsigned char>(keyword[i]))) {
      return false;
    }
  }
  return true;
}

// Sections Tessa does not use: a count, then records of this many numbers.
struct SkippedSection {
  const char* keyword;
  int record_size;
};
constexpr SkippedSection kSkipped[] = {
    {"RequiredVertices", 1},
    {"Ridges", 1},
    {"RequiredEdges", 1},
    {"RequiredTriangles", 1},
    {"Quadrilaterals", 5},
    {"Hexahedra", 9},
    {"Prisms", 7},
    {"Normals", 3},
    {"NormalAtVertices", 2},
    {"Tangents", 3},
    {"TangentAtVertices", 2},
    {"TangentAtEdges", 3},
};

// Where a number is, for the error messages: a section's count (record ==
// kCount), a record of a section, or a keyword's value. Built for every
// number, so it holds no string.
struct Where {
  static constexpr size_t kCount = std::numeric_limits<size_t>::max();
  const char* section;
  size_t record = 0, records = 0;  // 0-based; out of `records`
  bool value = false;              // the value after a keyword (Dimension 3)

  std::string text() const {
    if (value) return section;
    if (record == kCount) return std::string(section) + " count";
    return std::string(section) + " record " + std::to_string(record + 1) + " of " +
           std::to_string(records);
  }
};

// Medit's free-format text: tokens separated by any white space, `#` to the
// end of the line a comment. Errors name the path and the current line.
class Tokenizer {
 public:
  Tokenizer(std::string_view text, const std::string& path) : s_(text), path_(path) {}

  bool at_end() {
    skip();
    return pos_ == s_.size();
  }

  // The next token (empty at the end of the file).
  std::string_view word() {
    skip();
    if (pos_ != s_.size()) token_line_ = line_;
    const size_t start = pos_;
    while (pos_ < s_.size() && !is_space(s_[pos_]) && s_[pos_] != '#') ++pos_;
    return s_.substr(start, pos_ - start);
  }

  // The next token as a number of type T; `where` names it in errors.
  // A token that is not a number means a truncated section when it is a
  // word, a bad number otherwise.
  template <class T>
  T number(const Where& where) {
    skip();
    const char* first = s_.data() + pos_;
    const char* const last = s_.data() + s_.size();
    // At the end, the line of the last token: where the section stops.
    if (first == last) fail_at(token_line_, "truncated: the file ends in " + where.text());
    token_line_ = line_;
    if (*first == '+' && last - first > 1 &&
        (std::isdigit(static_cast<unsigned char>(first[1])) || first[1] == '.')) {
      ++first;
    }
    T value{};
    const auto [end, ec] = std::from_chars(first, last, value);
    if (ec == std::errc() && (end == last || is_space(*end) || *end == '#')) {
      pos_ = size_t(end - s_.data());
      return value;
    }
    const std::string_view token = word();
    if (std::isalpha(static_cast<unsigned char>(token[0])) && !is_float_word(token)) {
      fail("truncated: " + quoted(token) + " in " + where.text());
    }
    if (ec == std::errc::result_out_of_range) {
      fail("number out of range " + quoted(token) + " in " + where.text());
    }
    fail("bad number " + quoted(token) + " in " + where.text());
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(line_, what); }

  size_t remaining() const { return s_.size() - pos_; }

 private:
  [[noreturn]] void fail_at(size_t line, const std::string& what) const {
    throw InputError(read_context(path_) + ": line " + std::to_string(line) + ": " + what);
  }

  static bool is_float_word(std::string_view t) {
    return same_keyword(t, "inf") || same_keyword(t, "infinity") || same_keyword(t, "nan");
  }

  void skip() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (c == '#') {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
        continue;
      } else if (!is_space(c)) {
        return;
      }
      ++pos_;
    }
  }

  std::string_view s_;
  const std::string& path_;
  size_t pos_ = 0;
  size_t line_ = 1;
  size_t token_line_ = 1;  // of the last token read
};

// The elements as the file gives them, before the labels are worked out.
struct RawMesh {
  std::vector<Vec3> vertices;
  std::vector<int32_t> vertex_ref;
  std::vector<std::array<uint32_t, 2>> edges;
  std::vector<int32_t> edge_ref;
  std::vector<uint32_t> corners;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<int32_t> triangle_ref;
  std::vector<std::array<uint32_t, 4>> tetrahedra;
  std::vector<int32_t> tetrahedron_ref;
};

class MeditParser {
 public:
  MeditParser(std::string_view text, const std::string& path) : in_(text, path) {}

  RawMesh parse() {
    header();
    while (!in_.at_end()) {
      const std::string_view key = in_.word();
      if (same_keyword(key, "End")) break;
      if (same_keyword(key, "Dimension")) {
        dimension();
      } else if (same_keyword(key, "Vertices")) {
        vertices();
      } else if (same_keyword(key, "Edges")) {
        elements<2>("Edges", "edge", raw_.edges, raw_.edge_ref);
      } else if (same_keyword(key, "Corners")) {
        corners();
      } else if (same_keyword(key, "Triangles")) {
        elements<3>("Triangles", "triangle", raw_.triangles, raw_.triangle_ref);
      } else if (same_keyword(key, "Tetrahedra")) {
        elements<4>("Tetrahedra", "tetrahedron", raw_.tetrahedra, raw_.tetrahedron_ref);
      } else {
        skip_section(key);
      }
    }
    return std::move(raw_);
  }

 private:
  void header() {
    const std::string_view key = in_.word();
    if (!same_keyword(key, "MeshVersionFormatted")) {
      in_.fail("not a medit file (expected 'MeshVersionFormatted', found " + quoted(key) + ")");
    }
    const int version = in_.number<int>(Where{"MeshVersionFormatted", 0, 0, true});
    if (version < 1 || version > 4) {
      in_.fail("unsupported MeshVersionFormatted " + std::to_string(version));
    }
  }

  void dimension() {
    const int d = in_.number<int>(Where{"Dimension", 0, 0, true});
    if (d == 2) in_.fail("Dimension 2: a 2D mesh, Tessa reads 3D meshes only");
    if (d != 3) in_.fail("bad Dimension " + std::to_string(d) + " (expected 3)");
  }

  // The record count of a section; the arrays get room for no more records
  // than the rest of the file could hold (two characters a number), so that a
  // bad count cannot exhaust memory. Room grows at least twofold, as
  // push_back's does: reserving just enough for each of many small sections
  // would copy the arrays every time, quadratic in the sections.
  template <class... V>
  size_t count(const char* section, int record_size, V&... arrays) {
    const auto n = in_.number<uint64_t>(Where{section, Where::kCount});
    if constexpr (sizeof...(V) != 0) {
      const uint64_t room = std::min<uint64_t>(n, in_.remaining() / (2 * size_t(record_size)));
      (grow(arrays, size_t(room)), ...);
    }
    return size_t(n);
  }

  template <class V>
  static void grow(V& array, size_t more) {
    const size_t want = array.size() + more;
    if (want > array.capacity()) array.reserve(std::max(want, 2 * array.capacity()));
  }

  void vertices() {
    const size_t n = count("Vertices", 4, raw_.vertices, raw_.vertex_ref);
    for (size_t i = 0; i < n; ++i) {
      Vec3 p;
      const Where where{"Vertices", i, n};
      p.x = in_.number<double>(where);
      p.y = in_.number<double>(where);
      p.z = in_.number<double>(where);
      if (!is_finite(p)) {
        in_.fail("vertex " + std::to_string(raw_.vertices.size() + 1) +
                 " has a non-finite coordinate");
      }
      raw_.vertices.push_back(p);
      raw_.vertex_ref.push_back(in_.number<int32_t>(where));
    }
  }

  template <size_t N>
  void elements(const char* section, const char* kind, std::vector<std::array<uint32_t, N>>& out,
                std::vector<int32_t>& refs) {
    const size_t n = count(section, int(N) + 1, out, refs);
    for (size_t i = 0; i < n; ++i) {
      std::array<uint32_t, N> e{};
      for (size_t k = 0; k < N; ++k) e[k] = vertex(Where{section, i, n}, kind, out.size() + 1);
      // An edge or a tetrahedron with a repeated vertex is no element (and
      // check_mesh refuses such an edge); triangles are read as they are.
      if constexpr (N != 3) {
        bool repeated = false;
        for (size_t a = 0; a < N; ++a) {
          for (size_t b = a + 1; b < N; ++b) repeated = repeated || e[a] == e[b];
        }
        if (repeated) {
          std::string list;
          for (size_t k = 0; k < N; ++k) {
            if (k != 0) list += ' ';
            list += std::to_string(e[k] + 1);
          }
          in_.fail(std::string(kind) + " " + std::to_string(out.size() + 1) +
                   " has a repeated vertex (" + list + ")");
        }
      }
      out.push_back(e);
      refs.push_back(in_.number<int32_t>(Where{section, i, n}));
    }
  }

  // Corners: one vertex index a record, no reference.
  void corners() {
    const size_t n = count("Corners", 1, raw_.corners);
    for (size_t i = 0; i < n; ++i) {
      raw_.corners.push_back(vertex(Where{"Corners", i, n}, "corner", raw_.corners.size() + 1));
    }
  }

  // A 1-based vertex index of element `element` (1-based) of that kind, as
  // a 0-based vertex; it must name a vertex read so far.
  uint32_t vertex(const Where& where, const char* kind, size_t element) {
    const auto v = in_.number<int64_t>(where);
    const uint64_t nv = raw_.vertices.size();
    if (v < 1 || uint64_t(v) > nv) {
      in_.fail(std::string(kind) + " " + std::to_string(element) + ": vertex index " +
               std::to_string(v) + " out of range 1.." + std::to_string(nv));
    }
    return uint32_t(v - 1);
  }

  void skip_section(std::string_view key) {
    for (const SkippedSection& s : kSkipped) {
      if (!same_keyword(key, s.keyword)) continue;
      const size_t n = count(s.keyword, s.record_size);
      for (size_t i = 0; i < n; ++i) {
        for (int k = 0; k < s.record_size; ++k) in_.number<double>(Where{s.keyword, i, n});
      }
      return;
    }
    in_.fail("unknown keyword " + quoted(key));
  }

  Tokenizer in_;
  RawMesh raw_;
};

// Triangles keyed by their sorted vertices, open addressing. Triangles with
// the same vertices form a group, named by its first triangle in file order.
class TriangleTable {
 public:
  explicit TriangleTable(const std::vector<std::array<uint32_t, 3>>& triangles)
      : keys_(triangles.size()), first_(triangles.size()) {
    size_t capacity = 16;
    while (capacity < 2 * triangles.size()) capacity *= 2;
    slots_.assign(capacity, kNone);
    for (size_t i = 0; i < triangles.size(); ++i) {
      keys_[i] = sorted(triangles[i]);
      uint32_t& slot = slots_[slot_of(keys_[i])];
      if (slot == kNone) slot = uint32_t(i);
      first_[i] = slot;
    }
  }

  // The first triangle with these (sorted) vertices, or kNone; first(i) that
  // of triangle i's group.
  uint32_t find(const std::array<uint32_t, 3>& key) const { return slots_[slot_of(key)]; }
  uint32_t first(size_t i) const { return first_[i]; }

  static std::array<uint32_t, 3> sorted(std::array<uint32_t, 3> f) {
    if (f[0] > f[1]) std::swap(f[0], f[1]);
    if (f[1] > f[2]) std::swap(f[1], f[2]);
    if (f[0] > f[1]) std::swap(f[0], f[1]);
    return f;
  }

 private:
  // The slot holding `key`, or the empty slot where it would go.
  size_t slot_of(const std::array<uint32_t, 3>& key) const {
    uint64_t h = (uint64_t(key[0]) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(key[1]) << 21) ^
                 (uint64_t(key[2]) * 0xC2B2AE3D27D4EB4Full);
    h ^= h >> 31;
    const size_t mask = slots_.size() - 1;
    for (size_t s = size_t(h) & mask;; s = (s + 1) & mask) {
      if (slots_[s] == kNone || keys_[slots_[s]] == key) return s;
    }
  }

  std::vector<std::array<uint32_t, 3>> keys_;
  std::vector<uint32_t> first_;
  std::vector<uint32_t> slots_;
};

// Whether (a, b, c) and (p, q, r), the same three vertices, go round the same
// way.
bool same_turn(const std::array<uint32_t, 3>& t, const std::array<uint32_t, 3>& f) {
  if (t[0] == f[0]) return t[1] == f[1];
  if (t[0] == f[1]) return t[1] == f[2];
  return t[1] == f[0];
}

// The faces of a positively oriented tetrahedron (v0, v1, v2, v3), each
// turned so that its right-hand normal points out of it.
constexpr int kOutwardFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

Mesh build(RawMesh&& raw) {
  Mesh m;
  const size_t nv = raw.vertices.size();
  m.vertices = std::move(raw.vertices);
  m.vertex_weight.assign(nv, 0);
  m.vertex_dimension.assign(nv, 3);
  m.vertex_index = raw.vertex_ref;

  // Tetrahedra: subdomain from the reference, turned positive (a plain
  // determinant; an exactly flat one is left as it is).
  m.tetrahedra = std::move(raw.tetrahedra);
  m.tetrahedron_subdomain = std::move(raw.tetrahedron_ref);
  for (size_t t = 0; t < m.tetrahedra.size(); ++t) {
    auto& q = m.tetrahedra[t];
    const Vec3 &a = m.vertices[q[0]], &b = m.vertices[q[1]], &c = m.vertices[q[2]],
               &d = m.vertices[q[3]];
    if (dot(cross(b - a, c - a), d - a) < 0) std::swap(q[2], q[3]);
    int32_t& s = m.tetrahedron_subdomain[t];
    if (s <= 0) s = 1;
  }

  // Vertices: the dimension of the lowest feature that lists them. On the
  // surface when a triangle uses them (index: their reference), on a curve
  // when an edge does (index: the smallest curve of their edges), a corner
  // when Corners lists them (index: their reference again). A volume vertex
  // without a reference takes the subdomain of a tetrahedron around it.
  std::vector<uint8_t> on_triangle(nv, 0);
  for (const auto& f : raw.triangles) {
    for (uint32_t v : f) {
      m.vertex_dimension[v] = 2;
      on_triangle[v] = 1;
    }
  }
  for (size_t e = 0; e < raw.edges.size(); ++e) {
    for (uint32_t v : raw.edges[e]) {
      int32_t& index = m.vertex_index[v];
      if (m.vertex_dimension[v] != 1 || raw.edge_ref[e] < index) index = raw.edge_ref[e];
      m.vertex_dimension[v] = 1;
    }
  }
  for (uint32_t v : raw.corners) {
    m.vertex_dimension[v] = 0;
    m.vertex_index[v] = raw.vertex_ref[v];
  }
  for (size_t t = 0; t < m.tetrahedra.size(); ++t) {
    for (uint32_t v : m.tetrahedra[t]) {
      if (m.vertex_dimension[v] == 3 && m.vertex_index[v] == 0)
        m.vertex_index[v] = m.tetrahedron_subdomain[t];
    }
  }
  m.edges = std::move(raw.edges);
  m.edge_curve = std::move(raw.edge_ref);

  // Triangle sides: the tetrahedron behind each triangle (its normal points
  // away from it) and the one in front. Triangles with the same vertices have
  // the same two, swapped for those that go round the other way: they are
  // found once, for the first triangle of the group, so that a file repeating
  // a triangle or a tetrahedron many times is still read in linear time.
  m.triangles = std::move(raw.triangles);
  m.triangle_patch = std::move(raw.triangle_ref);
  const size_t nt = m.triangles.size();
  std::vector<uint32_t> behind(nt, kNone), front(nt, kNone);
  if (nt != 0) {
    const TriangleTable table(m.triangles);
    // Only a face with every vertex on a triangle can be one: most
    // tetrahedra need no look-up at all.
    for (size_t t = 0; t < m.tetrahedra.size(); ++t) {
      const auto& q = m.tetrahedra[t];
      const bool on[4] = {on_triangle[q[0]] != 0, on_triangle[q[1]] != 0, on_triangle[q[2]] != 0,
                          on_triangle[q[3]] != 0};
      if (on[0] + on[1] + on[2] + on[3] < 3) continue;
      for (const auto& face : kOutwardFace) {
        if (!on[face[0]] || !on[face[1]] || !on[face[2]]) continue;
        const std::array<uint32_t, 3> f{q[face[0]], q[face[1]], q[face[2]]};
        const uint32_t g = table.find(TriangleTable::sorted(f));
        if (g == kNone) continue;
        uint32_t& side = same_turn(m.triangles[g], f) ? behind[g] : front[g];
        if (side == kNone) side = uint32_t(t);
      }
    }
    // The rest of each group from its first triangle (found before it). A
    // triangle with a repeated vertex is no face of a tetrahedron: its group
    // has neither side, whichever way it is said to turn.
    for (size_t i = 0; i < nt; ++i) {
      const uint32_t g = table.first(i);
      if (g == i) continue;
      const bool same = same_turn(m.triangles[i], m.triangles[g]);
      behind[i] = same ? behind[g] : front[g];
      front[i] = same ? front[g] : behind[g];
    }
  }
  m.triangle_sides.resize(nt);
  for (size_t i = 0; i < nt; ++i) {
    const int32_t back = behind[i] == kNone ? 0 : m.tetrahedron_subdomain[behind[i]];
    const int32_t ahead = front[i] == kNone ? 0 : m.tetrahedron_subdomain[front[i]];
    // As make_mesh gives them: seen from the side with the larger label, the
    // normal pointing to the other side (out of the domain on the boundary).
    if (ahead > back) {
      std::swap(m.triangles[i][1], m.triangles[i][2]);
      m.triangle_sides[i] = {ahead, back};
    } else {
      m.triangle_sides[i] = {back, ahead};
    }
  }
  return m;
}

}  // namespace

namespace io {

Mesh parse_medit(std::string_view text, const std::string& name) {
  return build(MeditParser(text, name).parse());
}

}  // namespace io

Mesh read_medit(const std::string& path) {
  const io::FileText text = io::slurp(path);
  return io::parse_medit(text.view(), path);
}

}  // namespace tessa
