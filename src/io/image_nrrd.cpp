// The NRRD reader (io layer): "NRRD000X", then "field: value" lines ('#'
// comments, "key:=value" pairs ignored) up to a blank line, then the voxels
// (.nrrd), or a "data file:" relative to the header's folder (.nhdr).
// Encodings raw and gzip; dimension 3. "space directions" give the voxel
// size (the vectors' lengths) and the axes (the vectors normalized), else
// "spacings" along the identity; "space origin" the origin, kept in the
// file's space (no LPS/RAS flip). Raw voxels are read from the file into the
// image.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "io/file_text.hpp"
#include "io/image_format.hpp"

namespace tessa::io {
namespace {

ImageWordType nrrd_type(const ImageSource& src, const std::string& value) {
  static const std::map<std::string, ImageWordType> kTypes = {
      {"signed char", ImageWordType::i8},
      {"int8", ImageWordType::i8},
      {"int8_t", ImageWordType::i8},
      {"uchar", ImageWordType::u8},
      {"unsigned char", ImageWordType::u8},
      {"uint8", ImageWordType::u8},
      {"uint8_t", ImageWordType::u8},
      {"short", ImageWordType::i16},
      {"short int", ImageWordType::i16},
      {"signed short", ImageWordType::i16},
      {"signed short int", ImageWordType::i16},
      {"int16", ImageWordType::i16},
      {"int16_t", ImageWordType::i16},
      {"ushort", ImageWordType::u16},
      {"unsigned short", ImageWordType::u16},
      {"unsigned short int", ImageWordType::u16},
      {"uint16", ImageWordType::u16},
      {"uint16_t", ImageWordType::u16},
      {"int", ImageWordType::i32},
      {"signed int", ImageWordType::i32},
      {"int32", ImageWordType::i32},
      {"int32_t", ImageWordType::i32},
      {"uint", ImageWordType::u32},
      {"unsigned int", ImageWordType::u32},
      {"uint32", ImageWordType::u32},
      {"uint32_t", ImageWordType::u32},
      {"longlong", ImageWordType::i64},
      {"long long", ImageWordType::i64},
      {"long long int", ImageWordType::i64},
      {"signed long long", ImageWordType::i64},
      {"signed long long int", ImageWordType::i64},
      {"int64", ImageWordType::i64},
      {"int64_t", ImageWordType::i64},
      {"ulonglong", ImageWordType::u64},
      {"unsigned long long", ImageWordType::u64},
      {"unsigned long long int", ImageWordType::u64},
      {"uint64", ImageWordType::u64},
      {"uint64_t", ImageWordType::u64},
      {"float", ImageWordType::f32},
      {"double", ImageWordType::f64}};
  const auto it = kTypes.find(lower(value));
  if (it == kTypes.end()) image_fail(src, "unsupported type " + value_quoted(value));
  return it->second;
}

// "(x,y,z)": the vector, or nothing. `s` loses what was read.
std::optional<Vec3> take_vector(std::string_view& s) {
  s = trim(s);
  if (s.empty() || s.front() != '(') return std::nullopt;
  const std::size_t close = s.find(')');
  if (close == std::string_view::npos) return std::nullopt;
  const auto n = parse_numbers(s.substr(1, close - 1), 3);
  s.remove_prefix(close + 1);
  if (!n) return std::nullopt;
  return Vec3{(*n)[0], (*n)[1], (*n)[2]};
}

}  // namespace

Image parse_nrrd(const ImageSource& src, ByteSource& file) {
  const std::string_view magic = file.head().substr(0, 8);
  if (magic.size() < 8 || magic.substr(0, 7) != "NRRD000" || magic[7] < '1' || magic[7] > '9') {
    image_fail(src, "bad magic " + value_quoted(magic) + " (expected 'NRRD0001' to 'NRRD0005')");
  }
  std::map<std::string, std::string> fields;
  bool blank = false;
  // Where the voxels of an attached header start.
  std::size_t data_at = 0;
  // The header is read in file.head(), again from the start with more of
  // the file when its last line is cut.
  for (bool more = true; more;) {
    fields.clear();
    blank = more = false;
    const std::string_view bytes = file.head();
    std::string_view rest = bytes;
    int line_number = 0;
    while (true) {
      if (rest.empty()) {
        more = !file.whole();
        break;
      }
      const std::size_t eol = rest.find('\n');
      if (eol == std::string_view::npos && !file.whole()) {
        more = true;
        break;
      }
      std::string_view line = rest.substr(0, eol);
      rest.remove_prefix(eol == std::string_view::npos ? rest.size() : eol + 1);
      ++line_number;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line_number == 1) continue;
      if (line.empty()) {
        blank = true;
        break;
      }
      if (line[0] == '#') continue;
      const std::size_t kv = line.find(":=");
      const std::size_t colon = line.find(": ");
      if (kv != std::string_view::npos && (colon == std::string_view::npos || kv < colon)) continue;
      if (colon == std::string_view::npos) {
        image_fail(src, "line " + std::to_string(line_number) + ": malformed field " +
                            value_quoted(line) + " (expected 'field: value')");
      }
      std::string key = lower(trim(line.substr(0, colon)));
      if (key == "datafile") key = "data file";
      fields[key] = std::string(trim(line.substr(colon + 2)));
      // A list of data files follows "data file: LIST": not read.
      if (key == "data file" && lower(fields[key]) == "list") {
        image_fail(src, "unsupported data file 'LIST' (expected one file name)");
      }
    }
    if (more) file.extend();
    data_at = bytes.size() - rest.size();
  }
  const auto field = [&](const char* name) -> const std::string* {
    const auto it = fields.find(name);
    return it == fields.end() ? nullptr : &it->second;
  };
  const auto required = [&](const char* name) -> const std::string& {
    const std::string* v = field(name);
    if (!v) image_fail(src, std::string("missing field ") + name);
    return *v;
  };

  ImageLayout layout;
  layout.type = nrrd_type(src, required("type"));
  const std::string& dimension = required("dimension");
  if (parse_integer(dimension) != 3) {
    image_fail(src,
               "dimension " + value_quoted(dimension) + ": only 3D images are read (dimension 3)");
  }
  if (const std::string* sd = field("space dimension"); sd && parse_integer(*sd) != 3) {
    image_fail(src, "space dimension " + value_quoted(*sd) + " (expected 3)");
  }
  const std::string& sizes = required("sizes");
  {
    const auto n = parse_numbers(sizes, 3);
    if (!n) image_fail(src, "malformed sizes " + value_quoted(sizes) + " (expected 3 integers)");
    for (int i = 0; i < 3; ++i) {
      const double d = (*n)[i];
      if (!(d == std::floor(d)) || d < 0 || d > 1e15) {
        image_fail(src, "malformed sizes " + value_quoted(sizes) + " (expected 3 integers)");
      }
      if (d < 1) image_fail(src, "bad sizes " + value_quoted(sizes) + " (each must be at least 1)");
      layout.dims[i] = std::size_t(d);
    }
  }
  const std::string encoding = lower(required("encoding"));
  const bool gzip = encoding == "gzip" || encoding == "gz";
  if (!gzip && encoding != "raw") {
    image_fail(src, "unsupported encoding " + value_quoted(encoding) + " (expected raw or gzip)");
  }
  if (word_size(layout.type) > 1) {
    const std::string endian = lower(required("endian"));
    if (endian != "little" && endian != "big") {
      image_fail(src, "malformed endian " + value_quoted(endian) + " (expected little or big)");
    }
    layout.big_endian = endian == "big";
  }
  if (const std::string* d = field("space directions")) {
    std::string_view s = *d;
    for (int c = 0; c < 3; ++c) {
      const auto v = take_vector(s);
      if (!v) {
        image_fail(src, "malformed space directions " + value_quoted(*d) +
                            " (expected 3 vectors '(x,y,z)')");
      }
      const double n = std::hypot(v->x, v->y, v->z);
      layout.spacing[c] = n;
      layout.direction[c] = v->x;
      layout.direction[3 + c] = v->y;
      layout.direction[6 + c] = v->z;
    }
    if (!trim(s).empty()) {
      image_fail(src, "malformed space directions " + value_quoted(*d) +
                          " (expected 3 vectors '(x,y,z)')");
    }
  } else if (const std::string* sp = field("spacings")) {
    const auto n = parse_numbers(*sp, 3);
    if (!n) image_fail(src, "malformed spacings " + value_quoted(*sp) + " (expected 3 numbers)");
    layout.spacing = {(*n)[0], (*n)[1], (*n)[2]};
  }
  if (const std::string* o = field("space origin")) {
    std::string_view s = *o;
    const auto v = take_vector(s);
    if (!v || !trim(s).empty()) {
      image_fail(src, "malformed space origin " + value_quoted(*o) + " (expected '(x,y,z)')");
    }
    layout.origin = *v;
  }
  check_geometry(src, layout);

  // The voxels: [at, data.size()) of the header's file or of the data file.
  std::optional<ByteSource> data_file;
  ByteSource* data = &file;
  std::size_t at = data_at;
  if (const std::string* name = field("data file")) {
    if (name->find(' ') != std::string::npos && name->find('%') != std::string::npos) {
      image_fail(src, "unsupported data file " + value_quoted(*name) + " (expected one file name)");
    }
    data = &data_file.emplace(data_file_path(src, *name, "data file"));
    at = 0;
  } else if (!blank) {
    image_fail(src, "no blank line ending the header (and no data file field)");
  }
  if (const std::string* ls = field("line skip")) {
    const auto n = parse_integer(*ls);
    if (!n || *n < 0) image_fail(src, "malformed line skip " + value_quoted(*ls));
    for (long long i = 0; i < *n && at < data->size(); ++i) {
      std::size_t eol = std::string_view::npos;
      while ((eol = data->head().find('\n', at)) == std::string_view::npos && data->extend()) {
      }
      at = eol == std::string_view::npos ? data->size() : eol + 1;
    }
  }
  long long byte_skip = 0;
  if (const std::string* bs = field("byte skip")) {
    const auto n = parse_integer(*bs);
    if (!n || *n < -1 || (*n == -1 && gzip))
      image_fail(src, "malformed byte skip " + value_quoted(*bs));
    byte_skip = *n;
  }
  at = std::min(at, data->size());
  const std::size_t available = data->size() - at;
  if (!gzip) {
    if (byte_skip == -1) {
      const std::size_t need =
          checked_image_bytes(layout.dims, layout.type, src.max_bytes, read_context(src.name));
      at += available > need ? available - need : 0;
    } else {
      at += std::min(std::size_t(byte_skip), available);
    }
    return image_from_raw(src, layout, *data, at);
  }
  // The byte skip of a compressed encoding counts decompressed bytes.
  checked_image_bytes(layout.dims, layout.type, src.max_bytes, read_context(src.name));
  Inflater in(data->view(at, available), src);
  in.skip(std::size_t(byte_skip));
  return image_from_stream(src, layout, in);
}

}  // namespace tessa::io
