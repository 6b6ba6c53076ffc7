// What the image readers share (io layer, private): the layout a header
// describes, the checks every reader makes of it, the voxel payload read from
// a file or memory (a ByteSource: the header in memory, the voxels read into
// the image) or an incremental gzip/zlib stream, and the per-format parsers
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

// The bytes a parser reads: a file's, or memory's (read_image_bytes). Headers
// are scanned in head(), the first bytes held in memory (all of them from
// memory, or from a file that is not a regular one); the voxels are read from
// their offset straight into the image, so that a file's voxels are never in
// memory twice. size() is the whole size, known before anything is read.
class ByteSource {
 public:
  explicit ByteSource(std::string_view bytes);
  // InputError as io::slurp's ("cannot read 'PATH': cannot open (...)").
  explicit ByteSource(const std::string& path);
  ~ByteSource();
  ByteSource(const ByteSource&) = delete;
  ByteSource& operator=(const ByteSource&) = delete;

  std::size_t size() const { return size_; }
  std::string_view head() const { return memory_ ? bytes_ : std::string_view(buffer_); }
  bool whole() const { return head().size() == size_; }
  // Holds twice as many first bytes in head() (all at most); false when it
  // holds them all already.
  bool extend();
  // Bytes [offset, offset + n) (cut at the end) in memory, head() grown to
  // them: for compressed data, which is small.
  std::string_view view(std::size_t offset, std::size_t n);
  // Copies exactly bytes [offset, offset + n) to out; InputError when the
  // file has become shorter.
  void read(std::size_t offset, void* out, std::size_t n);

 private:
  void grow_to(std::size_t n);
  void read_file(std::size_t offset, char* out, std::size_t n);

  bool memory_ = true;
  std::string_view bytes_;  // from memory
  std::string path_;        // from a file
  int fd_ = -1;
  std::string buffer_;  // the file's first bytes
  std::size_t size_ = 0;
};

// The image of `layout` from the raw bytes of `in` from `offset` (at most its
// size) to its end: exactly the payload's size (InputError otherwise:
// truncated, too much data), checked before allocating, read into the image
// and byte swapped to native order.
Image image_from_raw(const ImageSource& src, const ImageLayout& layout, ByteSource& in,
                     std::size_t offset);
// The same from a compressed stream: the payload is inflated straight into
// the image after its declared size has passed max_bytes.
Image image_from_stream(const ImageSource& src, const ImageLayout& layout, Inflater& in);
// Raw or compressed (by the magic bytes, or `compressed` forcing it).
Image image_from_bytes(const ImageSource& src, const ImageLayout& layout, ByteSource& in,
                       std::size_t offset, bool compressed);

// The path of a separate data file (relative to the header's folder), or
// InputError naming it: missing, or reading from memory.
std::string data_file_path(const ImageSource& src, const std::string& file, const char* key);

// The parsers, each given the whole file.
Image parse_inr(const ImageSource& src, ByteSource& in);
Image parse_nifti(const ImageSource& src, ByteSource& in);
// A NIfTI-1 .hdr with its .img.
Image parse_nifti_pair(const ImageSource& src, std::string_view hdr, ByteSource& img);
Image parse_metaimage(const ImageSource& src, ByteSource& in);
Image parse_nrrd(const ImageSource& src, ByteSource& in);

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
