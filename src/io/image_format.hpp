// What the image readers share (io layer, private): the layout a header
// describes, the checks every reader makes of it, the voxel payload read from
// raw bytes or an incremental gzip/zlib stream, and the per-format parsers
// (image_inr.cpp, image_nifti.cpp, image_metaimage.cpp, image_nrrd.cpp).
#pragma once

#include <zlib.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "domain/image_bytes.hpp"
#include "tessa/image.hpp"

namespace tessa::io {

// Where a header that names a separate data file finds it: the header's
// folder, or none when reading from memory (the data file is then refused).
struct ImageSource {
  std::string name;    // the path, or the name given to read_image_bytes
  std::string folder;  // the header's folder ("" for the current one)
  bool from_memory = false;
  std::size_t max_bytes = kDefaultMaxImageBytes;
};

// "cannot read 'NAME': WHAT".
[[noreturn]] void image_fail(const ImageSource& src, const std::string& what);

// What a header says of the voxels.
struct ImageLayout {
  std::array<std::size_t, 3> dims{0, 0, 0};
  ImageWordType type = ImageWordType::u8;
  bool big_endian = false;
  Vec3 spacing{1, 1, 1};
  Vec3 origin{0, 0, 0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

using domain::checked_image_bytes;  // src/domain/image_bytes.hpp

// Checks spacing (positive, finite), origin (finite) and direction (finite;
// columns normalized, then orthogonal to 1e-4), then makes direction
// orthonormal to rounding (Gram-Schmidt).
void check_geometry(const ImageSource& src, ImageLayout& layout);

// An incremental inflater over an in-memory gzip or zlib stream (either,
// recognised by its first bytes; concatenated gzip members are read in turn).
// It never allocates more than zlib's own state: read() fills the caller's
// buffer.
class Inflater {
 public:
  Inflater(std::string_view in, const ImageSource& src);
  ~Inflater();
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;
  // Up to n bytes; fewer only at the end of the stream. InputError for
  // corrupt or truncated data.
  std::size_t read(void* out, std::size_t n);
  // Skips up to n bytes; returns how many were skipped.
  std::size_t skip(std::size_t n);
  // Whether the stream has ended (reads ahead one byte: true when none).
  bool at_end();
  // Most bytes the stream can inflate to: deflate's ratio is below 1032:1.
  std::size_t bound() const { return pending_.size() + (in_.size() + z_.avail_in) * 1032 + 1024; }
  // Makes the next reads return these bytes first.
  void unread(std::string_view bytes);

 private:
  z_stream z_{};
  std::string_view in_;
  const ImageSource& src_;
  bool ended_ = false;
  std::string pending_;
  std::size_t pending_pos_ = 0;
};

bool is_gzip(std::string_view bytes);

// The image of `layout` from raw bytes: exactly the payload's size, byte
// swapped to native order; InputError (truncated, too much data) otherwise.
Image image_from_raw(const ImageSource& src, const ImageLayout& layout, std::string_view data);
// The same from a compressed stream: the payload is inflated straight into
// the image after its declared size has passed max_bytes.
Image image_from_stream(const ImageSource& src, const ImageLayout& layout, Inflater& in);
// Raw or compressed (by the magic bytes, or `compressed` forcing it).
Image image_from_bytes(const ImageSource& src, const ImageLayout& layout, std::string_view data,
                       bool compressed);

// A separate data file's bytes (relative to the header's folder), or
// InputError naming it: missing, or reading from memory.
std::string read_data_file(const ImageSource& src, const std::string& file, const char* key);

// The parsers, each given the whole file's bytes.
Image parse_inr(const ImageSource& src, std::string_view bytes);
Image parse_nifti(const ImageSource& src, std::string_view bytes);
// A NIfTI-1 .hdr with its .img (the .img's bytes).
Image parse_nifti_pair(const ImageSource& src, std::string_view hdr, std::string_view img);
Image parse_metaimage(const ImageSource& src, std::string_view bytes);
Image parse_nrrd(const ImageSource& src, std::string_view bytes);

// Small text helpers of the header parsers.
std::string_view trim(std::string_view s);
std::string lower(std::string_view s);
// A number the way a header writes it (C locale; "nan", "inf" accepted so that
// they are refused by the geometry checks with their own message).
std::optional<double> parse_double(std::string_view s);
std::optional<long long> parse_integer(std::string_view s);
// "1 2 3" (whitespace or commas between): exactly n numbers, or nothing.
std::optional<std::array<double, 9>> parse_numbers(std::string_view s, std::size_t n);
std::string format_number(double v);
// A header value as messages quote it: io::quoted, but spaces kept as they are.
std::string value_quoted(std::string_view value);

}  // namespace tessa::io
