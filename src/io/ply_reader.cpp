// PLY input (io layer): a triangle surface for the polyhedral domains, from
// the ASCII and both binary encodings. The header is read first and every
// element count checked against the bytes after it; then the elements are
// read in header order by one loop over a source of typed values.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/surface_reader.hpp"
#include "io/surface_text.hpp"
#include "tessa/surface.hpp"

namespace tessa {
namespace {

using io::quoted;

enum class Type : uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Type> type_named(std::string_view t) {
  if (t == "char" || t == "int8") return Type::i8;
  if (t == "uchar" || t == "uint8") return Type::u8;
  if (t == "short" || t == "int16") return Type::i16;
  if (t == "ushort" || t == "uint16") return Type::u16;
  if (t == "int" || t == "int32") return Type::i32;
  if (t == "uint" || t == "uint32") return Type::u32;
  if (t == "float" || t == "float32") return Type::f32;
  if (t == "double" || t == "float64") return Type::f64;
  return std::nullopt;
}

size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 8;
}

bool is_real(Type t) {
  return t == Type::f32 || t == Type::f64;
}

struct Property {
  std::string name;
  Type type = Type::f32;  // of a list: of its items
  bool list = false;
  Type count_type = Type::u8;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

enum class Format { ascii, little, big };

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  size_t body = 0;  // offset of the first byte after end_header's line
};

Header read_header(io::TextCursor& in) {
  Header h;
  if (in.line_word() != "ply") in.fail("not a PLY file (expected 'ply')");
  in.next_line();
  bool have_format = false;
  for (;;) {
    if (in.remaining() == 0) in.fail("truncated: the file ends in the header (no 'end_header')");
    const std::string_view key = in.line_word();
    if (key == "end_header") {
      in.next_line();
      break;
    }
    if (key == "format") {
      const std::string_view f = in.line_word();
      if (f == "ascii") {
        h.format = Format::ascii;
      } else if (f == "binary_little_endian") {
        h.format = Format::little;
      } else if (f == "binary_big_endian") {
        h.format = Format::big;
      } else {
        in.fail("unknown format " + quoted(f));
      }
      const std::string_view version = in.line_word();
      if (version != "1.0") in.fail("unsupported PLY version " + quoted(version));
      have_format = true;
    } else if (key == "element") {
      Element e;
      e.name = std::string(in.line_word());
      if (e.name.empty()) in.fail("element without a name");
      e.count = in.line_number<uint64_t>("the count of element " + quoted(e.name));
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) in.fail("property before any element");
      Property p;
      std::string_view t = in.line_word();
      if (t == "list") {
        p.list = true;
        const std::string_view ct = in.line_word();
        const auto c = type_named(ct);
        if (!c || is_real(*c)) in.fail("bad list count type " + quoted(ct));
        p.count_type = *c;
        t = in.line_word();
      }
      const auto type = type_named(t);
      if (!type) in.fail("unknown property type " + quoted(t));
      p.type = *type;
      p.name = std::string(in.line_word());
      if (p.name.empty()) in.fail("property without a name");
      h.elements.back().properties.push_back(std::move(p));
    } else if (key != "comment" && key != "obj_info" && !key.empty()) {
      in.fail("unknown header keyword " + quoted(key));
    }
    in.next_line();
  }
  if (!have_format) in.fail("no 'format' line in the header");
  h.body = in.position();
  return h;
}

// An element's name as messages give it: as it is when it is a plain word
// ("vertex 3 of 8"), else quoted, escapes and all (the header is the
// file's, and the message must stay one printable line).
std::string name_text(const std::string& name) {
  const bool plain =
      !name.empty() && name.size() <= 40 &&
      std::all_of(name.begin(), name.end(), [](char c) { return c > 0x20 && c < 0x7f; });
  return plain ? name : quoted(name);
}

// Where a value is, for the messages: record `record` (0-based) of `count`.
struct Where {
  const Element* element = nullptr;
  uint64_t record = 0;
  std::string text() const {
    return name_text(element->name) + " " + std::to_string(record + 1) + " of " +
           std::to_string(element->count);
  }
};

// ASCII values: one token each, records need not be lines.
class AsciiSource {
 public:
  explicit AsciiSource(io::TextCursor& in) : in_(in) {}
  void begin(const Where& w) { what_ = w.text(); }
  double real(Type t) {
    return is_real(t) ? in_.number<double>(what_) : double(in_.number<int64_t>(what_));
  }
  int64_t integer(Type t) {
    if (is_real(t)) return int64_t(in_.number<double>(what_));  // never asked: see read_body
    return in_.number<int64_t>(what_);
  }
  void skip(Type t) { is_real(t) ? void(in_.number<double>(what_)) : void(integer(t)); }
  [[noreturn]] void fail(const std::string& what) const { in_.fail(what_ + ": " + what); }

 private:
  io::TextCursor& in_;
  std::string what_;
};

// Binary values in the file's byte order.
class BinarySource {
 public:
  BinarySource(std::string_view bytes, size_t pos, bool big, const std::string& name)
      : s_(bytes),
        pos_(pos),
        swap_(big != (std::endian::native == std::endian::big)),
        name_(name) {}
  void begin(const Where& w) { where_ = w; }
  double real(Type t) {
    switch (t) {
      case Type::f32:
        return load<float>();
      case Type::f64:
        return load<double>();
      default:
        return double(integer(t));
    }
  }
  int64_t integer(Type t) {
    switch (t) {
      case Type::i8:
        return load<int8_t>();
      case Type::u8:
        return load<uint8_t>();
      case Type::i16:
        return load<int16_t>();
      case Type::u16:
        return load<uint16_t>();
      case Type::i32:
        return load<int32_t>();
      case Type::u32:
        return load<uint32_t>();
      default:
        return int64_t(real(t));  // never asked: see read_body
    }
  }
  void skip(Type t) {
    need(size_of(t));
    pos_ += size_of(t);
  }
  [[noreturn]] void fail(const std::string& what) const {
    io::fail_file(name_, where_.text() + ": " + what);
  }

 private:
  void need(size_t n) const {
    if (s_.size() - pos_ < n) io::fail_file(name_, "truncated: the file ends in " + where_.text());
  }
  template <class T>
  T load() {
    need(sizeof(T));
    std::array<char, sizeof(T)> b;
    std::memcpy(b.data(), s_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (swap_) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    return std::bit_cast<T>(b);
  }

  std::string_view s_;
  size_t pos_;
  bool swap_;
  const std::string& name_;
  Where where_;
};

// Which property of the vertex and face elements means what; -1 for none.
struct Layout {
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  int xyz[3] = {-1, -1, -1};
  int indices = -1, patch = -1;
};

Layout find_layout(const Header& h, io::TextCursor& header) {
  Layout l;
  for (const Element& e : h.elements) {
    if (e.name == "vertex" && !l.vertex) l.vertex = &e;
    if (e.name == "face" && !l.face) l.face = &e;
  }
  if (!l.vertex) header.fail("no 'vertex' element in the header");
  for (int i = 0; i < int(l.vertex->properties.size()); ++i) {
    const Property& p = l.vertex->properties[size_t(i)];
    for (int k = 0; k < 3; ++k) {
      if (p.name == std::string(1, char('x' + k)) && !p.list && l.xyz[k] < 0) l.xyz[k] = i;
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (l.xyz[k] < 0) {
      header.fail(std::string("the vertex element has no scalar property '") + char('x' + k) + "'");
    }
  }
  if (!l.face) return l;
  int rank = 3;  // of the patch property found so far: 0 patch, 1 label, 2 region
  for (int i = 0; i < int(l.face->properties.size()); ++i) {
    const Property& p = l.face->properties[size_t(i)];
    if ((p.name == "vertex_indices" || p.name == "vertex_index") && l.indices < 0) {
      if (!p.list || is_real(p.type)) {
        header.fail("face property '" + p.name + "' is not a list of integers");
      }
      l.indices = i;
    }
    const int r = p.name == "patch" ? 0 : p.name == "label" ? 1 : p.name == "region" ? 2 : 3;
    if (r < rank && !p.list && !is_real(p.type)) {
      rank = r;
      l.patch = i;
    }
  }
  if (l.indices < 0) header.fail("the face element has no list property 'vertex_indices'");
  return l;
}

// Refuses counts the bytes after the header cannot hold: a binary record
// takes at least its scalars' and list counts' bytes, an ASCII one two
// characters a property ("0 "). Nothing is allocated from a count before.
void check_counts(const Header& h, size_t body_bytes, io::TextCursor& header) {
  uint64_t used = 0;
  for (const Element& e : h.elements) {
    uint64_t least = 0;
    for (const Property& p : e.properties) {
      least += h.format == Format::ascii ? 2 : size_of(p.list ? p.count_type : p.type);
    }
    if (least == 0) continue;
    const uint64_t room = body_bytes + 1 - used;  // the last value may lack its separator
    if (e.count > room / least) {
      header.fail("element " + quoted(e.name) + " count " + std::to_string(e.count) +
                  " does not fit in the " + std::to_string(body_bytes) + " bytes after the header");
    }
    used += e.count * least;
  }
}

template <class Source>
TriangleSurface read_body(const Header& h, const Layout& l, Source& in) {
  io::SurfaceBuilder out;
  // check_counts bounded both counts by the file size.
  out.reserve(size_t(l.vertex->count), l.face ? size_t(l.face->count) : 0);
  const uint64_t nv = l.vertex->count;
  std::vector<uint32_t> face;
  for (const Element& e : h.elements) {
    if (e.properties.empty()) continue;
    const bool is_vertex = &e == l.vertex, is_face = &e == l.face;
    for (uint64_t r = 0; r < e.count; ++r) {
      in.begin(Where{&e, r});
      Vec3 p;
      int patch = 1;
      face.clear();
      for (int i = 0; i < int(e.properties.size()); ++i) {
        const Property& q = e.properties[size_t(i)];
        if (q.list) {
          const int64_t k = in.integer(q.count_type);
          if (k < 0) in.fail("negative list count " + std::to_string(k));
          if (is_face && i == l.indices) {
            if (k < 3) in.fail(std::to_string(k) + " vertices (at least 3)");
            for (int64_t j = 0; j < k; ++j) {
              const int64_t v = in.integer(q.type);
              if (v < 0 || uint64_t(v) >= nv) {
                in.fail("vertex index " + std::to_string(v) + " out of range " +
                        io::index_range(0, nv));
              }
              face.push_back(uint32_t(v));
            }
          } else {
            for (int64_t j = 0; j < k; ++j) in.skip(q.type);
          }
        } else if (is_vertex && (i == l.xyz[0] || i == l.xyz[1] || i == l.xyz[2])) {
          p[i == l.xyz[0] ? 0 : i == l.xyz[1] ? 1 : 2] = in.real(q.type);
        } else if (is_face && i == l.patch) {
          const int64_t v = in.integer(q.type);
          if (v > std::numeric_limits<int>::max()) {
            in.fail("patch " + std::to_string(v) + " out of range (above 2147483647)");
          }
          patch = v <= 0 ? 1 : int(v);
        } else {
          in.skip(q.type);
        }
      }
      if (is_vertex) {
        if (!is_finite(p)) in.fail("non-finite coordinate");
        out.add_point(p);
      }
      if (is_face) {
        std::array<uint32_t, 3> bad{};
        if (!out.add_face(face.data(), face.size(), patch, bad)) {
          in.fail("triangle with a repeated vertex (" + io::triangle_text(bad, 0) + ")");
        }
      }
    }
  }
  return out.take();
}

}  // namespace

namespace io {

TriangleSurface parse_ply(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) fail_file(name, "empty file");
  TextCursor in(bytes, name, 0);
  const Header h = read_header(in);
  const Layout l = find_layout(h, in);
  if (l.vertex->count > std::numeric_limits<uint32_t>::max()) {
    in.fail("more than 2^32 - 1 vertices");
  }
  check_counts(h, bytes.size() - h.body, in);
  if (h.format == Format::ascii) {
    AsciiSource source(in);
    return read_body(h, l, source);
  }
  BinarySource source(bytes, h.body, h.format == Format::big, name);
  return read_body(h, l, source);
}

}  // namespace io

TriangleSurface read_ply(const std::string& path) {
  const io::FileText text = io::slurp(path);
  return io::parse_ply(text.view(), path);
}

}  // namespace tessa
