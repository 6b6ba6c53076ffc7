// The NIfTI-1 and NIfTI-2 reader (io layer), through the header structs of
// Debian's libnifti2-dev (nifti1.h, nifti2.h: the field offsets only; the
// library itself is not linked). The version and the byte order come from
// sizeof_hdr (348 or 540, either byte order); the whole file may be gzipped.
// World coordinates are the file's (RAS, as NIfTI stores them, not flipped
// to ITK's LPS): the sform when sform_code > 0, else the qform (quaternion,
// qfac in pixdim[0]) when qform_code > 0, else pixdim along the identity.
// Scaled values (scl_slope other than 0, or 1 with scl_inter 0; NaN is 0)
// are refused: the image keeps the stored words, and applying the scaling
// would change their type.
#include <nifti1.h>
#include <nifti2.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <type_traits>

#include "io/file_text.hpp"
#include "io/image_format.hpp"

static_assert(sizeof(nifti_1_header) == 348);
static_assert(sizeof(nifti_2_header) == 540);

namespace tessa::io {
namespace {

// What the reader uses of either header, in native types.
struct Header {
  int version = 1;
  std::string magic;
  std::int64_t dim[8]{};
  int datatype = 0;
  double pixdim[8]{};
  double vox_offset = 0;
  double slope = 0, inter = 0;
  int qform_code = 0, sform_code = 0;
  double quatern[3]{}, qoffset[3]{};
  double srow[12]{};
};

template <class T>
T get(std::string_view b, std::size_t offset, bool swap) {
  char raw[sizeof(T)];
  std::memcpy(raw, b.data() + offset, sizeof(T));
  if (swap) std::reverse(raw, raw + sizeof(T));
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}

// Field `f` (element i of an array field) of header struct H in `b`.
#define TESSA_NIFTI_RAW(H, f, i)                  \
  get<std::remove_all_extents_t<decltype(H::f)>>( \
      b, offsetof(H, f) + (i) * sizeof(std::remove_all_extents_t<decltype(H::f)>), swap)
#define TESSA_NIFTI_AT(H, f, i) double(TESSA_NIFTI_RAW(H, f, i))

template <class H>
Header decode(std::string_view b, bool swap, int version) {
  Header h;
  h.version = version;
  const std::size_t magic_at = offsetof(H, magic);
  h.magic = std::string(b.substr(magic_at, sizeof(H::magic)));
  for (int i = 0; i < 8; ++i) {
    h.dim[i] = std::int64_t(TESSA_NIFTI_RAW(H, dim, i));
    h.pixdim[i] = TESSA_NIFTI_AT(H, pixdim, i);
  }
  h.datatype = int(TESSA_NIFTI_AT(H, datatype, 0));
  h.vox_offset = TESSA_NIFTI_AT(H, vox_offset, 0);
  h.slope = TESSA_NIFTI_AT(H, scl_slope, 0);
  h.inter = TESSA_NIFTI_AT(H, scl_inter, 0);
  h.qform_code = int(TESSA_NIFTI_AT(H, qform_code, 0));
  h.sform_code = int(TESSA_NIFTI_AT(H, sform_code, 0));
  h.quatern[0] = TESSA_NIFTI_AT(H, quatern_b, 0);
  h.quatern[1] = TESSA_NIFTI_AT(H, quatern_c, 0);
  h.quatern[2] = TESSA_NIFTI_AT(H, quatern_d, 0);
  h.qoffset[0] = TESSA_NIFTI_AT(H, qoffset_x, 0);
  h.qoffset[1] = TESSA_NIFTI_AT(H, qoffset_y, 0);
  h.qoffset[2] = TESSA_NIFTI_AT(H, qoffset_z, 0);
  for (int i = 0; i < 4; ++i) {
    h.srow[i] = TESSA_NIFTI_AT(H, srow_x, i);
    h.srow[4 + i] = TESSA_NIFTI_AT(H, srow_y, i);
    h.srow[8 + i] = TESSA_NIFTI_AT(H, srow_z, i);
  }
  return h;
}

#undef TESSA_NIFTI_AT
#undef TESSA_NIFTI_RAW

std::int32_t swapped(std::int32_t v) {
  char raw[4];
  std::memcpy(raw, &v, 4);
  std::reverse(raw, raw + 4);
  std::memcpy(&v, raw, 4);
  return v;
}

// The header's size from its first 4 bytes (348, 540), and whether it is in
// the other byte order.
std::size_t header_size(const ImageSource& src, std::string_view first4, bool& swap) {
  if (first4.size() < 4) {
    image_fail(src, "truncated header: " + std::to_string(first4.size()) + " bytes");
  }
  const std::int32_t n = get<std::int32_t>(first4, 0, false);
  swap = false;
  if (n == 348 || n == 540) return std::size_t(n);
  swap = true;
  if (swapped(n) == 348 || swapped(n) == 540) return std::size_t(swapped(n));
  image_fail(src, "bad magic: sizeof_hdr is " + std::to_string(n) + " (expected 348 or 540)");
}

Header decode_header(const ImageSource& src, std::string_view b, bool swap, bool pair) {
  Header h =
      b.size() == 348 ? decode<nifti_1_header>(b, swap, 1) : decode<nifti_2_header>(b, swap, 2);
  const std::string expected = h.version == 1
                                   ? (pair ? std::string("ni1\0", 4) : std::string("n+1\0", 4))
                                   : std::string("n+2\0\r\n\032\n", 8);
  if (h.magic != expected) {
    image_fail(src,
               "bad magic " + value_quoted(h.magic) + " (expected " + value_quoted(expected) + ")");
  }
  if (pair && h.version != 1) image_fail(src, "a NIfTI-2 header in a .hdr/.img pair");
  return h;
}

ImageWordType word_type(const ImageSource& src, int datatype) {
  switch (datatype) {
    case DT_UINT8:
      return ImageWordType::u8;
    case DT_INT8:
      return ImageWordType::i8;
    case DT_UINT16:
      return ImageWordType::u16;
    case DT_INT16:
      return ImageWordType::i16;
    case DT_UINT32:
      return ImageWordType::u32;
    case DT_INT32:
      return ImageWordType::i32;
    case DT_UINT64:
      return ImageWordType::u64;
    case DT_INT64:
      return ImageWordType::i64;
    case DT_FLOAT32:
      return ImageWordType::f32;
    case DT_FLOAT64:
      return ImageWordType::f64;
  }
  const char* name = datatype == DT_BINARY       ? " (binary)"
                     : datatype == DT_COMPLEX64  ? " (complex64)"
                     : datatype == DT_RGB24      ? " (rgb24)"
                     : datatype == DT_FLOAT128   ? " (float128)"
                     : datatype == DT_COMPLEX128 ? " (complex128)"
                     : datatype == DT_COMPLEX256 ? " (complex256)"
                     : datatype == DT_RGBA32     ? " (rgba32)"
                                                 : "";
  image_fail(src, "unsupported datatype " + std::to_string(datatype) + name);
}

ImageLayout layout_of(const ImageSource& src, const Header& h, bool swap) {
  ImageLayout layout;
  layout.big_endian = (std::endian::native == std::endian::big) != swap;
  const std::int64_t rank = h.dim[0];
  if (rank < 3 || rank > 7) {
    image_fail(src, "dim[0] is " + std::to_string(rank) + " (expected 3 for a 3D image)");
  }
  for (int i = 1; i <= 3; ++i) {
    if (h.dim[i] < 1) {
      image_fail(src, "dim[" + std::to_string(i) + "] is " + std::to_string(h.dim[i]) +
                          " (must be at least 1)");
    }
    layout.dims[i - 1] = std::size_t(h.dim[i]);
  }
  for (int i = 4; i <= rank; ++i) {
    if (h.dim[i] != 1) {
      image_fail(src, "dim[" + std::to_string(i) + "] is " + std::to_string(h.dim[i]) +
                          ": only 3D images are read (no time series or vector images)");
    }
  }
  layout.type = word_type(src, h.datatype);
  // Non-finite values count as 0, as nifti1_io reads them (nibabel writes
  // NaN for "no scaling").
  const double slope = std::isfinite(h.slope) ? h.slope : 0;
  const double inter = std::isfinite(h.inter) ? h.inter : 0;
  if (slope != 0 && !(slope == 1 && inter == 0)) {
    image_fail(src, "scl_slope " + format_number(slope) + " and scl_inter " + format_number(inter) +
                        ": scaled voxel values are not supported (scl_slope must be 0, or 1 "
                        "with scl_inter 0)");
  }
  if (h.sform_code > 0) {
    // The columns of the 3x3 block are the image axes times the voxel size.
    Vec3 col[3];
    for (int c = 0; c < 3; ++c) col[c] = {h.srow[c], h.srow[4 + c], h.srow[8 + c]};
    // hypot: no overflow for entries near the largest double.
    layout.spacing = {std::hypot(col[0].x, col[0].y, col[0].z),
                      std::hypot(col[1].x, col[1].y, col[1].z),
                      std::hypot(col[2].x, col[2].y, col[2].z)};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) layout.direction[3 * r + c] = h.srow[4 * r + c];
    }
    layout.origin = {h.srow[3], h.srow[7], h.srow[11]};
    for (const double v : h.srow) {
      if (!std::isfinite(v)) image_fail(src, "non-finite sform");
    }
  } else {
    layout.spacing = {h.pixdim[1], h.pixdim[2], h.pixdim[3]};
    if (h.qform_code > 0) {
      double b = h.quatern[0], c = h.quatern[1], d = h.quatern[2];
      double a2 = 1 - (b * b + c * c + d * d);
      if (!std::isfinite(a2)) image_fail(src, "non-finite quaternion");
      double a = 0;
      if (a2 < 1e-7) {
        // A 180-degree turn: b, c, d are the axis (normalized).
        const double n = std::sqrt(b * b + c * c + d * d);
        b /= n, c /= n, d /= n;
      } else {
        a = std::sqrt(a2);
      }
      const double qfac = h.pixdim[0] < 0 ? -1 : 1;
      layout.direction = {a * a + b * b - c * c - d * d,
                          2 * (b * c - a * d),
                          qfac * 2 * (b * d + a * c),
                          2 * (b * c + a * d),
                          a * a + c * c - b * b - d * d,
                          qfac * 2 * (c * d - a * b),
                          2 * (b * d - a * c),
                          2 * (c * d + a * b),
                          qfac * (a * a + d * d - c * c - b * b)};
      layout.origin = {h.qoffset[0], h.qoffset[1], h.qoffset[2]};
    }
  }
  check_geometry(src, layout);
  return layout;
}

// vox_offset as a byte count: at least the header's size in a single file.
std::size_t data_offset(const ImageSource& src, const Header& h, std::size_t minimum) {
  const double v = h.vox_offset;
  if (!(v >= double(minimum) && v <= 1e15 && v == std::floor(v))) {
    image_fail(src, "bad vox_offset " + format_number(v) +
                        " (expected a whole number of at least " + std::to_string(minimum) + ")");
  }
  return std::size_t(v);
}

}  // namespace

Image parse_nifti(const ImageSource& src, ByteSource& file) {
  bool swap = false;
  if (!is_gzip(file.head())) {
    // The longest header; the voxels are read from the file.
    const std::string_view bytes = file.view(0, 540);
    const std::size_t size = header_size(src, bytes.substr(0, 4), swap);
    if (bytes.size() < size) {
      image_fail(src, "truncated header: " + std::to_string(bytes.size()) + " of " +
                          std::to_string(size) + " bytes");
    }
    const Header h = decode_header(src, bytes.substr(0, size), swap, false);
    const ImageLayout layout = layout_of(src, h, swap);
    const std::size_t offset = data_offset(src, h, size);
    return image_from_raw(src, layout, file, offset);
  }
  Inflater in(file.view(0, file.size()), src);
  char head[540];
  const std::size_t got4 = in.read(head, 4);
  const std::size_t size = header_size(src, std::string_view(head, got4), swap);
  const std::size_t got = 4 + in.read(head + 4, size - 4);
  if (got < size) {
    image_fail(
        src, "truncated header: " + std::to_string(got) + " of " + std::to_string(size) + " bytes");
  }
  const Header h = decode_header(src, std::string_view(head, size), swap, false);
  const ImageLayout layout = layout_of(src, h, swap);
  const std::size_t offset = data_offset(src, h, size);
  in.skip(offset - size);
  return image_from_stream(src, layout, in);
}

Image parse_nifti_pair(const ImageSource& src, std::string_view hdr, ByteSource& img) {
  bool swap = false;
  const std::size_t size = header_size(src, hdr.substr(0, 4), swap);
  if (hdr.size() < size) {
    image_fail(src, "truncated header: " + std::to_string(hdr.size()) + " of " +
                        std::to_string(size) + " bytes");
  }
  const Header h = decode_header(src, hdr.substr(0, size), swap, true);
  const ImageLayout layout = layout_of(src, h, swap);
  const std::size_t offset = data_offset(src, h, 0);
  return image_from_bytes(src, layout, img, offset, false);
}

}  // namespace tessa::io
