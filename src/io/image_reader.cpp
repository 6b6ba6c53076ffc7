// read_image and read_image_bytes (io layer): the format by the extension,
// and what every image parser shares: the checks of a header's layout, the
// payload from raw bytes or from an incremental inflater. The formats are in
// image_inr.cpp, image_nifti.cpp, image_metaimage.cpp and image_nrrd.cpp.
#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/file_text.hpp"
#include "io/image_format.hpp"
#include "tessa/error.hpp"
#include "tessa/image.hpp"

namespace tessa::io {

void image_fail(const ImageSource& src, const std::string& what) {
  throw InputError(read_context(src.name) + ": " + what);
}

namespace {

std::string triple(Vec3 v) {
  return format_number(v.x) + " " + format_number(v.y) + " " + format_number(v.z);
}

void swap_words(std::byte* p, std::size_t count, std::size_t size) {
  if (size == 1) return;
  for (std::size_t i = 0; i < count; ++i, p += size) std::reverse(p, p + size);
}

void to_native(Image& image, bool big_endian) {
  if (big_endian != (std::endian::native == std::endian::big)) {
    swap_words(image.data(), image.voxel_count(), word_size(image.word_type()));
  }
}

Image empty_image(const ImageSource& src, const ImageLayout& layout) {
  Image image(layout.dims, layout.type, src.max_bytes);
  image.spacing = layout.spacing;
  image.origin = layout.origin;
  image.direction = layout.direction;
  return image;
}

std::string data_sizes(std::size_t have, std::size_t need) {
  return "holds " + std::to_string(have) + " bytes of voxel data, the header needs " +
         std::to_string(need);
}

}  // namespace

void check_geometry(const ImageSource& src, ImageLayout& layout) {
  const Vec3 s = layout.spacing;
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.z)) {
    image_fail(src, "non-finite voxel size (" + triple(s) + ")");
  }
  if (s.x <= 0 || s.y <= 0 || s.z <= 0) {
    image_fail(src, "non-positive voxel size (" + triple(s) + ")");
  }
  const Vec3 o = layout.origin;
  if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.z)) {
    image_fail(src, "non-finite origin (" + triple(o) + ")");
  }
  // The image's box must be finite too: the domains work in world
  // coordinates.
  double reach = std::fabs(o.x) + std::fabs(o.y) + std::fabs(o.z);
  for (int c = 0; c < 3; ++c) reach += s[c] * double(layout.dims[c]);
  if (!std::isfinite(reach) || reach > 1e300) {
    image_fail(src, "the image's extent is too large (voxel size " + triple(s) + ", origin " +
                        triple(o) + ")");
  }
  auto& d = layout.direction;
  for (const double v : d) {
    if (!std::isfinite(v)) image_fail(src, "non-finite orientation");
  }
  Vec3 axis[3];
  for (int c = 0; c < 3; ++c) {
    axis[c] = {d[c], d[3 + c], d[6 + c]};
    // Scaled by its largest entry first: 1e308 or 1e-300 squared would not
    // be a number.
    const double m = std::max({std::fabs(axis[c].x), std::fabs(axis[c].y), std::fabs(axis[c].z)});
    if (!(m > 0)) image_fail(src, "image axis " + std::to_string(c + 1) + " has length 0");
    axis[c] = axis[c] / m;
    axis[c] = axis[c] / norm(axis[c]);
    d[c] = axis[c].x;
    d[3 + c] = axis[c].y;
    d[6 + c] = axis[c].z;
  }
  // Stored in float by NIfTI-1: a tolerance well above float's rounding.
  constexpr double kTolerance = 1e-4;
  if (std::fabs(dot(axis[0], axis[1])) > kTolerance ||
      std::fabs(dot(axis[0], axis[2])) > kTolerance ||
      std::fabs(dot(axis[1], axis[2])) > kTolerance) {
    image_fail(src, "the image axes are not orthogonal (axes " + triple(axis[0]) + ", " +
                        triple(axis[1]) + ", " + triple(axis[2]) + ")");
  }
  // Orthonormal to rounding (Gram-Schmidt, keeping the handedness), so that
  // the transpose is the inverse.
  axis[1] = axis[1] - dot(axis[0], axis[1]) * axis[0];
  axis[1] = axis[1] / norm(axis[1]);
  axis[2] = axis[2] - dot(axis[0], axis[2]) * axis[0] - dot(axis[1], axis[2]) * axis[1];
  axis[2] = axis[2] / norm(axis[2]);
  for (int c = 0; c < 3; ++c) {
    d[c] = axis[c].x;
    d[3 + c] = axis[c].y;
    d[6 + c] = axis[c].z;
  }
}

bool is_gzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

Inflater::Inflater(std::string_view in, const ImageSource& src) : in_(in), src_(src) {
  // 15 + 32: a zlib or a gzip header, recognised by zlib.
  if (inflateInit2(&z_, 15 + 32) != Z_OK) image_fail(src_, "cannot start zlib");
  z_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z_.avail_in = 0;
}

Inflater::~Inflater() {
  inflateEnd(&z_);
}

std::size_t Inflater::read(void* out, std::size_t n) {
  auto* dst = static_cast<unsigned char*>(out);
  std::size_t done = 0;
  if (pending_pos_ < pending_.size()) {
    done = std::min(n, pending_.size() - pending_pos_);
    std::memcpy(dst, pending_.data() + pending_pos_, done);
    pending_pos_ += done;
    if (pending_pos_ == pending_.size()) pending_.clear(), pending_pos_ = 0;
  }
  while (done < n && !ended_) {
    // Feed the input in pieces that fit zlib's 32-bit counters.
    if (z_.avail_in == 0 && !in_.empty()) {
      const std::size_t piece = std::min<std::size_t>(in_.size(), std::size_t{1} << 30);
      z_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in_.data()));
      z_.avail_in = uInt(piece);
      in_.remove_prefix(piece);
    }
    const std::size_t want = std::min<std::size_t>(n - done, std::size_t{1} << 30);
    z_.next_out = dst + done;
    z_.avail_out = uInt(want);
    const int ret = inflate(&z_, Z_NO_FLUSH);
    done += want - z_.avail_out;
    if (ret == Z_STREAM_END) {
      const std::string_view rest(reinterpret_cast<const char*>(z_.next_in), z_.avail_in);
      // Another gzip member follows: read it too, as gzip does.
      if (rest.size() + in_.size() == 0) {
        ended_ = true;
      } else if (is_gzip(rest) || (rest.size() < 2 && !in_.empty())) {
        if (inflateReset(&z_) != Z_OK) image_fail(src_, "cannot restart zlib");
      } else {
        image_fail(src_, "corrupt compressed data (" + std::to_string(rest.size() + in_.size()) +
                             " bytes after the end of the stream)");
      }
    } else if (ret == Z_BUF_ERROR ||
               (ret == Z_OK && z_.avail_in == 0 && in_.empty() && z_.avail_out != 0)) {
      if (z_.avail_in == 0 && in_.empty()) {
        image_fail(src_, "truncated compressed data (the stream ends early)");
      }
    } else if (ret == Z_MEM_ERROR) {
      image_fail(src_, "out of memory in zlib");
    } else if (ret != Z_OK) {
      image_fail(src_,
                 std::string("corrupt compressed data (") + (z_.msg ? z_.msg : "zlib error") + ")");
    }
  }
  return done;
}

std::size_t Inflater::skip(std::size_t n) {
  char buf[16384];
  std::size_t done = 0;
  while (done < n) {
    const std::size_t want = std::min(n - done, sizeof buf);
    const std::size_t got = read(buf, want);
    done += got;
    if (got < want) break;
  }
  return done;
}

void Inflater::unread(std::string_view bytes) {
  std::string joined(bytes);
  joined.append(pending_, pending_pos_);
  pending_ = std::move(joined);
  pending_pos_ = 0;
}

bool Inflater::at_end() {
  if (pending_pos_ < pending_.size()) return false;
  char c;
  if (read(&c, 1) == 0) return true;
  unread(std::string_view(&c, 1));
  return false;
}

namespace {

// First bytes a file source holds, and its smallest growth.
constexpr std::size_t kHeadBytes = std::size_t{1} << 16;

[[noreturn]] void file_fail(const std::string& path, const char* what, int error) {
  throw InputError(read_context(path) + ": " + what + " (" +
                   std::generic_category().message(error) + ")");
}

}  // namespace

ByteSource::ByteSource(std::string_view bytes) : bytes_(bytes), size_(bytes.size()) {}

ByteSource::ByteSource(const std::string& path) : memory_(false), path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) file_fail(path_, "cannot open", errno);
  struct stat st {};
  if (fstat(fd_, &st) == 0 && S_ISREG(st.st_mode)) {
    size_ = std::size_t(st.st_size);
    grow_to(kHeadBytes);
    return;
  }
  // Not a regular file (a pipe): its size is known once it is all read.
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) file_fail(path_, "read failed", errno);
    if (n == 0) break;
    buffer_.append(buf, std::size_t(n));
  }
  size_ = buffer_.size();
}

ByteSource::~ByteSource() {
  if (fd_ >= 0) ::close(fd_);
}

void ByteSource::read_file(std::size_t offset, char* out, std::size_t n) {
  while (n > 0) {
    const ssize_t got =
        ::pread(fd_, out, std::min<std::size_t>(n, std::size_t{1} << 30), off_t(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) file_fail(path_, "read failed", errno);
    if (got == 0) {
      throw InputError(read_context(path_) + ": read failed (the file became shorter: " +
                       std::to_string(offset) + " of " + std::to_string(size_) + " bytes)");
    }
    out += got, offset += std::size_t(got), n -= std::size_t(got);
  }
}

void ByteSource::grow_to(std::size_t n) {
  n = std::min(n, size_);
  const std::size_t have = buffer_.size();
  if (memory_ || n <= have) return;
  buffer_.resize(n);
  try {
    read_file(have, buffer_.data() + have, n - have);
  } catch (...) {
    buffer_.resize(have);
    throw;
  }
}

bool ByteSource::extend() {
  if (whole()) return false;
  grow_to(std::max(2 * buffer_.size(), kHeadBytes));
  return true;
}

std::string_view ByteSource::view(std::size_t offset, std::size_t n) {
  offset = std::min(offset, size_);
  n = std::min(n, size_ - offset);
  grow_to(offset + n);
  return head().substr(offset, n);
}

void ByteSource::read(std::size_t offset, void* out, std::size_t n) {
  const std::string_view h = head();
  if (offset <= h.size() && n <= h.size() - offset) {
    std::memcpy(out, h.data() + offset, n);
    return;
  }
  read_file(offset, static_cast<char*>(out), n);
}

Image image_from_raw(const ImageSource& src, const ImageLayout& layout, ByteSource& in,
                     std::size_t offset) {
  const std::size_t have = in.size() - std::min(offset, in.size());
  const std::size_t need =
      checked_image_bytes(layout.dims, layout.type, src.max_bytes, read_context(src.name));
  if (have < need) image_fail(src, data_sizes(have, need));
  if (have > need) image_fail(src, "too much data: " + data_sizes(have, need));
  Image image = empty_image(src, layout);
  in.read(in.size() - have, image.data(), need);
  to_native(image, layout.big_endian);
  return image;
}

// Builds an image whose buffer is no larger than what the stream can inflate
// to: a small stream claiming gigabytes makes the reader allocate a thousand
// times its size, not what the header claims.
struct ImageBuilder {
  static Image shaped(const ImageLayout& layout) {
    Image image;
    image.dims_ = layout.dims;
    image.type_ = layout.type;
    image.spacing = layout.spacing;
    image.origin = layout.origin;
    image.direction = layout.direction;
    return image;
  }
  static std::vector<std::byte>& data(Image& image) { return image.data_; }
};

Image image_from_stream(const ImageSource& src, const ImageLayout& layout, Inflater& in) {
  const std::size_t need =
      checked_image_bytes(layout.dims, layout.type, src.max_bytes, read_context(src.name));
  Image image = ImageBuilder::shaped(layout);
  std::vector<std::byte>& data = ImageBuilder::data(image);
  std::size_t got = 0;
  while (got < need) {
    // At first what the stream can hold at most, then twice as much (never
    // reached by a sound stream).
    const std::size_t size =
        std::min(need, data.empty() ? in.bound() : std::max<std::size_t>(2 * data.size(), 1 << 20));
    data.resize(size);
    got += in.read(data.data() + got, size - got);
    if (got < size) break;
  }
  if (got < need) image_fail(src, data_sizes(got, need));
  if (!in.at_end()) {
    image_fail(src, "too much data: the compressed stream holds more than the " +
                        std::to_string(need) + " bytes of voxel data the header needs");
  }
  to_native(image, layout.big_endian);
  return image;
}

Image image_from_bytes(const ImageSource& src, const ImageLayout& layout, ByteSource& in,
                       std::size_t offset, bool compressed) {
  offset = std::min(offset, in.size());
  if (!compressed && !is_gzip(in.view(offset, 2))) return image_from_raw(src, layout, in, offset);
  Inflater inflater(in.view(offset, in.size() - offset), src);
  return image_from_stream(src, layout, inflater);
}

std::string data_file_path(const ImageSource& src, const std::string& file, const char* key) {
  if (src.from_memory) {
    image_fail(src, "the data file " + value_quoted(file) + " (" + key +
                        ") cannot be read from memory: there is no folder to find it in");
  }
  std::filesystem::path p(file);
  if (p.is_relative() && !src.folder.empty()) p = std::filesystem::path(src.folder) / p;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    // Named as the header names it, beside the header.
    image_fail(src, "the data file " + value_quoted(file) + " (" + key + ") does not exist");
  }
  return p.string();
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::optional<double> parse_double(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<std::array<double, 9>> parse_numbers(std::string_view s, std::size_t n) {
  std::array<double, 9> out{};
  std::size_t count = 0;
  std::size_t i = 0;
  const auto sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (true) {
    while (i < s.size() && sep(s[i])) ++i;
    if (i == s.size()) break;
    std::size_t j = i;
    while (j < s.size() && !sep(s[j])) ++j;
    if (count == n || count == out.size()) return std::nullopt;
    const auto v = parse_double(s.substr(i, j - i));
    if (!v) return std::nullopt;
    out[count++] = *v;
    i = j;
  }
  if (count != n) return std::nullopt;
  return out;
}

std::string value_quoted(std::string_view value) {
  const std::string q = io::quoted(value);
  std::string out;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.compare(i, 4, "\\x20") == 0) {
      out += ' ';
      i += 3;
    } else {
      out += q[i];
    }
  }
  return out;
}

std::string format_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace tessa::io

namespace tessa {
namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix.data(), suffix.size()) == 0;
}

enum class Format { inr, nifti, nifti_pair, metaimage, nrrd };

Format format_of(const io::ImageSource& src) {
  const std::string name = io::lower(src.name);
  if (ends_with(name, ".inr") || ends_with(name, ".inr.gz")) return Format::inr;
  if (ends_with(name, ".nii") || ends_with(name, ".nii.gz")) return Format::nifti;
  if (ends_with(name, ".hdr") || ends_with(name, ".img")) return Format::nifti_pair;
  if (ends_with(name, ".mha") || ends_with(name, ".mhd")) return Format::metaimage;
  if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) return Format::nrrd;
  io::image_fail(src,
                 "unknown image file extension (expected .inr, .inr.gz, .nii, .nii.gz, .hdr, "
                 ".mha, .mhd, .nrrd or .nhdr)");
}

// One file's image (not a NIfTI pair, read by read_image itself).
Image parse(const io::ImageSource& src, io::ByteSource& in, Format format) {
  if (in.size() == 0) io::image_fail(src, "empty file");
  switch (format) {
    case Format::inr:
      return io::parse_inr(src, in);
    case Format::nifti:
      return io::parse_nifti(src, in);
    case Format::nifti_pair:
      // read_image reads a pair itself; from memory only an empty one gets here.
      io::image_fail(src, "a NIfTI .hdr needs its .img: there is no folder to find it in");
    case Format::metaimage:
      return io::parse_metaimage(src, in);
    case Format::nrrd:
      return io::parse_nrrd(src, in);
  }
  return {};
}

}  // namespace

Image read_image(const std::string& path, const ImageReadOptions& options) {
  io::ImageSource src{path, std::filesystem::path(path).parent_path().string(), false,
                      options.max_bytes};
  const Format format = format_of(src);
  try {
    if (format == Format::nifti_pair) {
      // The header is the .hdr beside the .img, whichever was named.
      std::string hdr = path, img = path;
      const std::string ext = io::lower(path.substr(path.size() - 4));
      if (ext == ".img") {
        hdr.replace(hdr.size() - 4, 4, path.back() == 'G' ? ".HDR" : ".hdr");
      } else {
        img.replace(img.size() - 4, 4, path.back() == 'R' ? ".IMG" : ".img");
      }
      const io::FileText header = io::slurp(hdr);
      src.name = hdr;
      if (header.size == 0) io::image_fail(src, "empty file");
      io::ByteSource data(io::data_file_path(src, std::filesystem::path(img).filename().string(),
                                             "the .img of the pair"));
      return io::parse_nifti_pair(src, header.view(), data);
    }
    io::ByteSource in(path);
    return parse(src, in, format);
  } catch (const std::bad_alloc&) {
    io::image_fail(src, "out of memory");
  }
}

Image read_image_bytes(std::string_view name, std::string_view bytes,
                       const ImageReadOptions& options) {
  const io::ImageSource src{std::string(name), "", true, options.max_bytes};
  const Format format = format_of(src);
  if (format == Format::nifti_pair && !bytes.empty()) {
    io::image_fail(src, "a NIfTI .hdr needs its .img: there is no folder to find it in");
  }
  try {
    io::ByteSource in(bytes);
    return parse(src, in, format);
  } catch (const std::bad_alloc&) {
    io::image_fail(src, "out of memory");
  }
}

}  // namespace tessa
