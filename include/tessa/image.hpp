// 3D images (public API; the Image type and the domains in src/domain, the
// readers and writers in src/io): the voxels of a segmented (labeled) or gray-level scan, held
// once in memory in the file's own word type, and the two domains made from
// them. docs/images.md is the user's guide.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tessa/domain.hpp"
#include "tessa/vec3.hpp"

namespace tessa {

namespace io {
struct ImageBuilder;  // the readers' access to the voxel buffer (src/io)
}

// The word type of the voxels, as stored.
enum class ImageWordType : std::uint8_t { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64 };

// Bytes per voxel: 1, 1, 2, 2, 4, 4, 8, 8, 4, 8.
std::size_t word_size(ImageWordType type);
// "uint8", "int8", "uint16", "int16", "uint32", "int32", "uint64", "int64",
// "float32", "float64".
const char* word_type_name(ImageWordType type);
bool is_integer(ImageWordType type);

// Most bytes an image may hold unless the caller allows more (8 GiB): a
// header asking for more is refused before anything is allocated.
inline constexpr std::size_t kDefaultMaxImageBytes = std::size_t{8} << 30;

// A regular grid of nx x ny x nz voxels. Voxel (i, j, k) is stored at
// i + nx (j + ny k) (x fastest) and its centre is at
//   origin + direction * (i spacing.x, j spacing.y, k spacing.z)
// in world coordinates (direction: orthonormal, row-major, the identity by
// default; its columns are the image axes in world space, and its transpose
// is its inverse; a reader gives a rotation, or a reflection (determinant -1)
// when the file's axes are left-handed). Readers fill spacing, origin and
// direction from the file; the domains honour all three.
class Image {
 public:
  Image() = default;
  // Zero-filled. Throws InputError for a dimension of 0 or an image larger
  // than max_bytes.
  Image(std::array<std::size_t, 3> dims, ImageWordType type,
        std::size_t max_bytes = kDefaultMaxImageBytes);

  const std::array<std::size_t, 3>& dims() const { return dims_; }
  std::size_t voxel_count() const { return dims_[0] * dims_[1] * dims_[2]; }
  ImageWordType word_type() const { return type_; }
  bool empty() const { return data_.empty(); }

  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return i + dims_[0] * (j + dims_[1] * k);
  }
  // The voxel's value converted to double: the stored integer or float as it
  // is, no scaling (64-bit integers above 2^53 lose their low bits).
  double value(std::size_t voxel) const;
  double value(std::size_t i, std::size_t j, std::size_t k) const { return value(index(i, j, k)); }
  // Stores v converted to the word type: rounded to nearest and clamped to
  // its range for integer types (NaN stores 0).
  void set(std::size_t voxel, double v);
  void set(std::size_t i, std::size_t j, std::size_t k, double v) { set(index(i, j, k), v); }

  // The raw words, voxel_count() * word_size(word_type()) bytes, native
  // byte order, aligned for the word type.
  const std::byte* data() const { return data_.data(); }
  std::byte* data() { return data_.data(); }
  std::size_t byte_size() const { return data_.size(); }

  // World position of the centre of voxel (i, j, k) (fractional indices
  // allowed).
  Vec3 world(double i, double j, double k) const;

  Vec3 spacing{1, 1, 1};  // voxel size along the image axes; each positive and finite
  Vec3 origin{0, 0, 0};   // world position of voxel (0, 0, 0)'s centre
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};

 private:
  friend struct io::ImageBuilder;
  std::array<std::size_t, 3> dims_{0, 0, 0};
  ImageWordType type_ = ImageWordType::u8;
  std::vector<std::byte> data_;
};

struct ImageReadOptions {
  std::size_t max_bytes = kDefaultMaxImageBytes;
};

// Reads the image in the format its extension names (case-insensitive):
//   .inr, .inr.gz        INRIA Inrimage (a 256-byte-multiple text header, then
//                        the voxels), gzip-compressed or not;
//   .nii, .nii.gz        NIfTI-1 or NIfTI-2, single file (through the header
//                        structs of Debian's libnifti2);
//   .hdr + .img          NIfTI-1 pair;
//   .mha, .mhd (+ data)  MetaImage, inline or a separate raw (or zlib) data file;
//   .nrrd, .nhdr (+ data) NRRD, raw or gzip encoding, attached or detached.
// Every integer and float word type of 1 to 8 bytes, either byte order.
// Voxel size, origin and orientation are honoured, in the file's own world
// coordinates (NIfTI's RAS, ITK's LPS for MetaImage: nothing is flipped); the
// axes must be orthogonal (direction is then orthonormal: a rotation, or a
// reflection where the file has one). NIfTI scaling is refused unless
// scl_slope is 0 (or NaN), or 1 with scl_inter 0: the voxels keep their
// stored words. docs/formats.md ("3D images") lists the keys each reader
// accepts. Throws InputError, one line starting "cannot read 'PATH': ", for
// a file that cannot be opened, a malformed header (the key or field named),
// an unsupported word type or encoding, a size that does not match the data
// (truncated file, too much data), corrupt compressed data, a non-positive or
// non-finite voxel size, a non-finite origin or direction, axes that are not
// orthogonal, a missing data file, or an image larger than max_bytes.
Image read_image(const std::string& path, const ImageReadOptions& options = {});

// The same from bytes in memory, `name` standing for the path in messages and
// choosing the format by its extension as above (a detached data file is
// then refused: there is no folder to find it in). Gzip is recognised by its
// magic bytes. For the fuzz targets and the Python module.
Image read_image_bytes(std::string_view name, std::string_view bytes,
                       const ImageReadOptions& options = {});

// Writes the image in the format its extension names: .inr, .inr.gz, .nii,
// .nii.gz, .mha, .nrrd (attached data; gzip for .nii.gz and .inr.gz, raw
// otherwise), so that read_image reads back the same voxels, word type,
// spacing, origin and direction (NIfTI-1 rounds the geometry to float32).
// Throws InputError naming the path for an unknown extension, an empty image,
// a direction other than the identity in .inr (Inrimage has no orientation),
// more than 32767 voxels along an axis in .nii, or a file that cannot be
// written.
void write_image(const std::string& path, const Image& image);

// A labeled (segmented) image: every voxel value is a tissue label, and the
// label 0 (or `outside_label`) is outside the domain. Subdomain indices are the
// image's own values, so the output's labels are the image's.
struct LabeledImageOptions {
  // The voxel value meaning "outside"; points outside the image are outside
  // too. When it is not 0, no voxel may be 0 (0 is the mesher's "outside").
  int outside_label = 0;
  // Smooth boundaries: each label's indicator is blurred by a Gaussian of
  // `label_weights_sigma` voxels and, in a cell whose 8 voxels do not all
  // agree, a point takes the label whose blurred indicator, trilinearly
  // interpolated, is largest (exact where two labels meet; where more do,
  // a voxel's remainder is shared evenly among the other labels of the
  // cell); the surfaces then show no voxel stairs, and a curved one moves
  // inwards by about sigma^2 / R voxels (docs/images.md). Off: the label
  // whose voxels have the largest trilinear weight at the point.
  bool label_weights = false;
  double label_weights_sigma = 1.0;  // voxels, in (0, 2]
  // Bisection stops when the bracket is shorter than relative_error times the
  // image box's diagonal.
  double relative_error = 1e-3;
};

// Throws DomainError for an empty image, a float word type, a value outside
// 0..65535 (naming the first such voxel), a 0 voxel with a non-zero
// outside_label, an image with no voxel inside, or options out of range.
std::unique_ptr<Domain> make_labeled_image_domain(std::shared_ptr<const Image> image,
                                                  const LabeledImageOptions& options = {});

// A gray-level image: the domain is where the trilinear interpolation of the
// voxel values is above iso_value (or below, with inside_above = false), as
// one subdomain (1) bounded by patch 1. The voxels just beyond the image have
// value_outside (interpolated with the image's own in the layer around it);
// farther out everything is outside, so the image box closes the domain.
struct GrayImageOptions {
  double iso_value = 0;
  bool inside_above = true;
  double value_outside = 0;
  double relative_error = 1e-3;
};

// Throws DomainError for an empty image, a non-finite iso value, value
// outside or relative error, a NaN or infinite voxel (named), or an image with
// no voxel on the inside side of the iso value (when value_outside is not
// either).
std::unique_ptr<Domain> make_gray_image_domain(std::shared_ptr<const Image> image,
                                               const GrayImageOptions& options);

}  // namespace tessa
