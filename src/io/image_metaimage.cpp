// The MetaImage reader (io layer, ITK's .mha/.mhd): "Key = Value" lines, keys
// case-insensitive, up to ElementDataFile, which is LOCAL (the voxels follow
// its line: .mha) or a file name relative to the header's folder (.mhd).
// CompressedData True: a zlib (or gzip) stream, CompressedDataSize bytes
// long when given. TransformMatrix (or Rotation, Orientation) lists the image
// axes one after another, as ITK reads it; coordinates are kept as stored
// (ITK's LPS). MET_LONG and MET_ULONG are 4 bytes, as in MetaIO.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/file_text.hpp"
#include "io/image_format.hpp"

namespace tessa::io {
namespace {

using Keys = std::map<std::string, std::string>;

const std::string* find(const Keys& keys, std::initializer_list<const char*> names,
                        std::string* which = nullptr) {
  for (const char* n : names) {
    const auto it = keys.find(lower(n));
    if (it != keys.end()) {
      if (which) *which = n;
      return &it->second;
    }
  }
  return nullptr;
}

bool flag(const ImageSource& src, const Keys& keys, std::initializer_list<const char*> names,
          bool fallback) {
  std::string which;
  const std::string* v = find(keys, names, &which);
  if (!v) return fallback;
  const std::string l = lower(*v);
  if (l == "true" || l == "1") return true;
  if (l == "false" || l == "0") return false;
  image_fail(src, "malformed " + which + " " + value_quoted(*v) + " (expected True or False)");
}

Vec3 vector(const ImageSource& src, const Keys& keys, std::initializer_list<const char*> names,
            Vec3 fallback) {
  std::string which;
  const std::string* v = find(keys, names, &which);
  if (!v) return fallback;
  const auto n = parse_numbers(*v, 3);
  if (!n) image_fail(src, "malformed " + which + " " + value_quoted(*v) + " (expected 3 numbers)");
  return {(*n)[0], (*n)[1], (*n)[2]};
}

ImageWordType element_type(const ImageSource& src, const std::string& name) {
  static const std::map<std::string, ImageWordType> kTypes = {
      {"MET_UCHAR", ImageWordType::u8},       {"MET_CHAR", ImageWordType::i8},
      {"MET_USHORT", ImageWordType::u16},     {"MET_SHORT", ImageWordType::i16},
      {"MET_UINT", ImageWordType::u32},       {"MET_INT", ImageWordType::i32},
      {"MET_ULONG", ImageWordType::u32},      {"MET_LONG", ImageWordType::i32},
      {"MET_ULONG_LONG", ImageWordType::u64}, {"MET_LONG_LONG", ImageWordType::i64},
      {"MET_FLOAT", ImageWordType::f32},      {"MET_DOUBLE", ImageWordType::f64}};
  const auto it = kTypes.find(name);
  if (it == kTypes.end()) image_fail(src, "unsupported ElementType " + value_quoted(name));
  return it->second;
}

}  // namespace

Image parse_metaimage(const ImageSource& src, ByteSource& file) {
  Keys keys;
  std::string data_file;
  bool found = false;
  // Where the voxels of a LOCAL file start.
  std::size_t data_at = 0;
  // The header is read in file.head(), again from the start with more of
  // the file when its last line is cut.
  for (bool more = true; more;) {
    keys.clear();
    data_file.clear();
    found = more = false;
    const std::string_view bytes = file.head();
    std::string_view rest = bytes;
    int line_number = 0;
    while (!rest.empty() && !found) {
      const std::size_t eol = rest.find('\n');
      if (eol == std::string_view::npos && !file.whole()) break;
      const std::string_view line = trim(rest.substr(0, eol));
      rest.remove_prefix(eol == std::string_view::npos ? rest.size() : eol + 1);
      ++line_number;
      if (line.empty()) continue;
      const std::size_t eq = line.find('=');
      if (eq == std::string_view::npos || trim(line.substr(0, eq)).empty()) {
        if (line_number == 1) {
          image_fail(src, "bad magic: line 1 is " + value_quoted(line) +
                              " (expected a MetaImage 'Key = Value' line)");
        }
        image_fail(src, "line " + std::to_string(line_number) + ": malformed header line " +
                            value_quoted(line));
      }
      const std::string key = lower(trim(line.substr(0, eq)));
      const std::string value(trim(line.substr(eq + 1)));
      if (key == "elementdatafile") {
        data_file = value;
        found = true;
      }
      keys[key] = value;
    }
    more = !found && !file.whole();
    if (more) file.extend();
    data_at = bytes.size() - rest.size();
  }
  if (!found) image_fail(src, "missing key ElementDataFile");

  if (const std::string* t = find(keys, {"ObjectType"}); t && lower(*t) != "image") {
    image_fail(src, "unsupported ObjectType " + value_quoted(*t) + " (expected Image)");
  }
  const std::string* ndims = find(keys, {"NDims"});
  if (!ndims) image_fail(src, "missing key NDims");
  if (parse_integer(*ndims) != 3) {
    image_fail(src, "NDims " + value_quoted(*ndims) + ": only 3D images are read (NDims 3)");
  }
  ImageLayout layout;
  const std::string* dims = find(keys, {"DimSize"});
  if (!dims) image_fail(src, "missing key DimSize");
  {
    const auto n = parse_numbers(*dims, 3);
    if (!n) image_fail(src, "malformed DimSize " + value_quoted(*dims) + " (expected 3 integers)");
    for (int i = 0; i < 3; ++i) {
      const double d = (*n)[i];
      if (!(d == std::floor(d)) || d < 0 || d > 1e15) {
        image_fail(src, "malformed DimSize " + value_quoted(*dims) + " (expected 3 integers)");
      }
      if (d < 1)
        image_fail(src, "bad DimSize " + value_quoted(*dims) + " (each must be at least 1)");
      layout.dims[i] = std::size_t(d);
    }
  }
  if (const std::string* c = find(keys, {"ElementNumberOfChannels"}); c && parse_integer(*c) != 1) {
    image_fail(src, "ElementNumberOfChannels " + value_quoted(*c) +
                        ": only scalar images are read (ElementNumberOfChannels 1)");
  }
  const std::string* type = find(keys, {"ElementType"});
  if (!type) image_fail(src, "missing key ElementType");
  layout.type = element_type(src, *type);
  if (!flag(src, keys, {"BinaryData"}, true)) {
    image_fail(src, "BinaryData False: text voxel data is not supported");
  }
  layout.big_endian =
      flag(src, keys, {"BinaryDataByteOrderMSB", "ElementByteOrderMSB", "ByteOrderMSB"}, false);
  layout.spacing = vector(src, keys, {"ElementSpacing", "ElementSize"}, {1, 1, 1});
  layout.origin = vector(src, keys, {"Offset", "Origin", "Position"}, {0, 0, 0});
  std::string which;
  if (const std::string* m = find(keys, {"TransformMatrix", "Rotation", "Orientation"}, &which)) {
    const auto n = parse_numbers(*m, 9);
    if (!n)
      image_fail(src, "malformed " + which + " " + value_quoted(*m) + " (expected 9 numbers)");
    // Axis c is the file's numbers 3c, 3c + 1, 3c + 2: column c.
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) layout.direction[3 * r + c] = (*n)[3 * c + r];
    }
  }
  check_geometry(src, layout);
  const bool compressed = flag(src, keys, {"CompressedData"}, false);

  // The voxels: [at, data.size()) of the header's file or of the data file.
  std::optional<ByteSource> data_file_bytes;
  ByteSource* data = &file;
  std::size_t at = data_at;
  const std::string l = lower(data_file);
  if (l != "local") {
    if (l == "list" || data_file.find('%') != std::string::npos || data_file.empty()) {
      image_fail(src, "unsupported ElementDataFile " + value_quoted(data_file) +
                          " (expected LOCAL or one file name)");
    }
    data = &data_file_bytes.emplace(data_file_path(src, data_file, "ElementDataFile"));
    at = 0;
  }
  const std::size_t available = data->size() - std::min(at, data->size());
  if (compressed) {
    std::size_t size = available;
    if (const std::string* s = find(keys, {"CompressedDataSize"})) {
      const auto n = parse_integer(*s);
      if (!n || *n < 0) image_fail(src, "malformed CompressedDataSize " + value_quoted(*s));
      if (std::size_t(*n) > available) {
        image_fail(src, "CompressedDataSize " + std::to_string(*n) + " is more than the " +
                            std::to_string(available) + " bytes of data");
      }
      size = std::size_t(*n);
    }
    Inflater in(data->view(at, size), src);
    return image_from_stream(src, layout, in);
  }
  if (const std::string* h = find(keys, {"HeaderSize"})) {
    const auto n = parse_integer(*h);
    if (!n || *n < -1) image_fail(src, "malformed HeaderSize " + value_quoted(*h));
    if (*n == -1) {
      // The voxels are the data's last bytes.
      const std::size_t need =
          checked_image_bytes(layout.dims, layout.type, src.max_bytes, read_context(src.name));
      at += available > need ? available - need : 0;
    } else {
      at += std::min(std::size_t(*n), available);
    }
  }
  return image_from_raw(src, layout, *data, at);
}

}  // namespace tessa::io
