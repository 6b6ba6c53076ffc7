// The Inrimage reader (io layer): "#INRIMAGE-4#{" then KEY=VALUE lines,
// '#' comments and newline padding up to "##}\n" (the header is a multiple
// of 256 bytes when written by the tools; the voxels follow "##}\n" here
// whatever its length), then the voxels, x fastest. The whole file may be
// gzip-compressed (.inr.gz): the header is then inflated in 256-byte blocks
// and the voxels straight into the image; otherwise the voxels are read from
// the file into the image. Inrimage carries no orientation.
#include <map>
#include <string>

#include "io/file_text.hpp"
#include "io/image_format.hpp"

namespace tessa::io {
namespace {

constexpr std::string_view kMagic = "#INRIMAGE-4#{";
constexpr std::string_view kEnd = "##}\n";
// Longest header read from a compressed file.
constexpr std::size_t kMaxHeader = 1 << 16;

std::size_t dimension(const ImageSource& src, const std::map<std::string, std::string>& keys,
                      const std::string& key) {
  const auto it = keys.find(key);
  if (it == keys.end()) image_fail(src, "missing key " + key);
  const auto v = parse_integer(it->second);
  if (!v) image_fail(src, "malformed " + key + " " + value_quoted(it->second));
  if (*v < 1) image_fail(src, "bad " + key + " " + std::to_string(*v) + " (must be at least 1)");
  return std::size_t(*v);
}

double number(const ImageSource& src, const std::map<std::string, std::string>& keys,
              const std::string& key, double fallback) {
  const auto it = keys.find(key);
  if (it == keys.end()) return fallback;
  const auto v = parse_double(it->second);
  if (!v) image_fail(src, "malformed " + key + " " + value_quoted(it->second));
  return *v;
}

ImageLayout parse_header(const ImageSource& src, std::string_view header) {
  std::map<std::string, std::string> keys;
  header.remove_prefix(kMagic.size());
  while (!header.empty()) {
    const std::size_t eol = header.find('\n');
    const std::string_view line = header.substr(0, eol);
    header.remove_prefix(eol == std::string_view::npos ? header.size() : eol + 1);
    if (line.empty() || line[0] == '#') continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos)
      image_fail(src, "malformed header line " + value_quoted(line));
    keys[std::string(trim(line.substr(0, eq)))] = std::string(trim(line.substr(eq + 1)));
  }
  ImageLayout layout;
  layout.dims = {dimension(src, keys, "XDIM"), dimension(src, keys, "YDIM"),
                 dimension(src, keys, "ZDIM")};
  if (keys.count("VDIM") && dimension(src, keys, "VDIM") != 1) {
    image_fail(src, "VDIM=" + keys["VDIM"] + ": vector images are not supported (VDIM must be 1)");
  }
  const auto type = keys.find("TYPE");
  if (type == keys.end()) image_fail(src, "missing key TYPE");
  const auto pixsize = keys.find("PIXSIZE");
  if (pixsize == keys.end()) image_fail(src, "missing key PIXSIZE");
  const std::string_view ps = pixsize->second;
  const std::size_t bits_at = ps.find(" bits");
  const auto bits = parse_integer(ps.substr(0, bits_at));
  if (bits_at == std::string_view::npos || trim(ps.substr(bits_at)) != "bits" || !bits) {
    image_fail(src, "malformed PIXSIZE " + value_quoted(ps) + " (expected 'N bits')");
  }
  const std::string t = lower(type->second);
  bool ok = true;
  if (t == "unsigned fixed") {
    layout.type = *bits == 8    ? ImageWordType::u8
                  : *bits == 16 ? ImageWordType::u16
                  : *bits == 32 ? ImageWordType::u32
                                : ImageWordType::u64;
    ok = *bits == 8 || *bits == 16 || *bits == 32 || *bits == 64;
  } else if (t == "signed fixed") {
    layout.type = *bits == 8    ? ImageWordType::i8
                  : *bits == 16 ? ImageWordType::i16
                  : *bits == 32 ? ImageWordType::i32
                                : ImageWordType::i64;
    ok = *bits == 8 || *bits == 16 || *bits == 32 || *bits == 64;
  } else if (t == "float") {
    layout.type = *bits == 32 ? ImageWordType::f32 : ImageWordType::f64;
    ok = *bits == 32 || *bits == 64;
  } else {
    image_fail(src, "unsupported TYPE " + value_quoted(type->second) +
                        " (expected 'unsigned fixed', 'signed fixed' or 'float')");
  }
  if (!ok) {
    image_fail(
        src, "unsupported PIXSIZE " + value_quoted(ps) + " for TYPE " + value_quoted(type->second));
  }
  if (const auto cpu = keys.find("CPU"); cpu != keys.end()) {
    const std::string c = lower(cpu->second);
    if (c == "decm" || c == "alpha" || c == "pc") {
      layout.big_endian = false;
    } else if (c == "sun" || c == "sgi") {
      layout.big_endian = true;
    } else {
      image_fail(src, "unsupported CPU " + value_quoted(cpu->second) +
                          " (expected decm, alpha, pc, sun or sgi)");
    }
  }
  layout.spacing = {number(src, keys, "VX", 1), number(src, keys, "VY", 1),
                    number(src, keys, "VZ", 1)};
  layout.origin = {number(src, keys, "TX", 0), number(src, keys, "TY", 0),
                   number(src, keys, "TZ", 0)};
  check_geometry(src, layout);
  return layout;
}

void check_magic(const ImageSource& src, std::string_view head) {
  if (head.substr(0, kMagic.size()) != kMagic) {
    image_fail(src, "bad magic " + value_quoted(head.substr(0, kMagic.size())) + " (expected '" +
                        std::string(kMagic) + "')");
  }
}

}  // namespace

Image parse_inr(const ImageSource& src, ByteSource& file) {
  if (!is_gzip(file.head())) {
    check_magic(src, file.head());
    std::size_t end = std::string_view::npos;
    while ((end = file.head().find(kEnd)) == std::string_view::npos && file.extend()) {
    }
    if (end == std::string_view::npos) image_fail(src, "no end of header '##}'");
    const ImageLayout layout = parse_header(src, file.head().substr(0, end));
    return image_from_raw(src, layout, file, end + kEnd.size());
  }
  Inflater in(file.view(0, file.size()), src);
  std::string header;
  std::size_t end = std::string::npos;
  while (end == std::string::npos) {
    if (header.size() >= kMaxHeader) {
      image_fail(src,
                 "no end of header '##}' in the first " + std::to_string(kMaxHeader) + " bytes");
    }
    char block[256];
    const std::size_t got = in.read(block, sizeof block);
    // The end marker may straddle two blocks: search from a little before.
    const std::size_t from = header.size() < kEnd.size() ? 0 : header.size() - kEnd.size();
    header.append(block, got);
    if (header.size() >= kMagic.size() || got < sizeof block) check_magic(src, header);
    end = header.find(kEnd, from);
    if (end == std::string::npos && got < sizeof block) {
      image_fail(src, "no end of header '##}'");
    }
  }
  const ImageLayout layout = parse_header(src, std::string_view(header).substr(0, end));
  // The block read past the header holds the first voxels.
  in.unread(std::string_view(header).substr(end + kEnd.size()));
  return image_from_stream(src, layout, in);
}

}  // namespace tessa::io
