// write_image (io layer): Inrimage (.inr, .inr.gz), NIfTI-1 (.nii, .nii.gz),
// MetaImage (.mha, inline raw) and NRRD (.nrrd, attached raw), each read back
// by read_image to the same voxels, word type and geometry (NIfTI-1 stores
// the geometry in float32: spacing, origin and axes come back rounded to
// float). The voxels are written in the machine's byte order, which each
// header states.
#include <nifti1.h>

#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "io/image_format.hpp"
#include "io/output.hpp"
#include "tessa/error.hpp"
#include "tessa/image.hpp"

namespace tessa {
namespace {

constexpr bool kBigEndian = std::endian::native == std::endian::big;

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix.data(), suffix.size()) == 0;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(io::write_context(path) + ": " + what);
}

std::string num(double v) {
  return io::format_number(v);
}

std::string gzip(const std::string& path, std::string_view in) {
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    fail(path, "cannot start zlib");
  }
  std::string out;
  char buf[1 << 16];
  int ret = Z_OK;
  while (ret != Z_STREAM_END) {
    if (z.avail_in == 0 && !in.empty()) {
      const std::size_t piece = std::min<std::size_t>(in.size(), std::size_t{1} << 30);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
      z.avail_in = uInt(piece);
      in.remove_prefix(piece);
    }
    z.next_out = reinterpret_cast<Bytef*>(buf);
    z.avail_out = sizeof buf;
    ret = deflate(&z, in.empty() ? Z_FINISH : Z_NO_FLUSH);
    if (ret == Z_STREAM_ERROR) {
      deflateEnd(&z);
      fail(path, "zlib failed");
    }
    out.append(buf, sizeof buf - z.avail_out);
  }
  deflateEnd(&z);
  return out;
}

std::string_view voxels(const Image& image) {
  return {reinterpret_cast<const char*>(image.data()), image.byte_size()};
}

bool is_identity(const std::array<double, 9>& d) {
  for (int i = 0; i < 9; ++i) {
    if (std::fabs(d[i] - (i % 4 == 0 ? 1.0 : 0.0)) > 1e-12) return false;
  }
  return true;
}

std::string inr(const std::string& path, const Image& image) {
  if (!is_identity(image.direction)) {
    fail(path, "Inrimage carries no orientation and the image's direction is not the identity");
  }
  const ImageWordType t = image.word_type();
  const char* type = !is_integer(t) ? "float"
                     : (t == ImageWordType::i8 || t == ImageWordType::i16 ||
                        t == ImageWordType::i32 || t == ImageWordType::i64)
                         ? "signed fixed"
                         : "unsigned fixed";
  const auto& d = image.dims();
  std::string h = "#INRIMAGE-4#{\nXDIM=" + std::to_string(d[0]) + "\nYDIM=" + std::to_string(d[1]) +
                  "\nZDIM=" + std::to_string(d[2]) + "\nVDIM=1\nTYPE=" + type +
                  "\nPIXSIZE=" + std::to_string(8 * word_size(t)) +
                  " bits\nSCALE=2**0\nCPU=" + (kBigEndian ? "sun" : "decm") +
                  "\nVX=" + num(image.spacing.x) + "\nVY=" + num(image.spacing.y) +
                  "\nVZ=" + num(image.spacing.z) + "\n";
  if (!(image.origin == Vec3{0, 0, 0})) {
    h += "TX=" + num(image.origin.x) + "\nTY=" + num(image.origin.y) +
         "\nTZ=" + num(image.origin.z) + "\n";
  }
  const std::size_t total = (h.size() + 4 + 255) / 256 * 256;
  h.append(total - 4 - h.size(), '\n');
  h += "##}\n";
  h.append(voxels(image));
  return h;
}

// The NIfTI quaternion (b, c, d) and qfac of a rotation or reflection R.
void quaternion(const std::array<double, 9>& direction, double q[3], double& qfac) {
  std::array<double, 9> r = direction;
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  qfac = det < 0 ? -1 : 1;
  if (det < 0) r[2] = -r[2], r[5] = -r[5], r[8] = -r[8];
  const auto R = [&](int i, int j) { return r[3 * i + j]; };
  double a, b, c, d;
  const double trace = R(0, 0) + R(1, 1) + R(2, 2);
  if (trace > 0) {
    const double s = 0.5 / std::sqrt(trace + 1);
    a = 0.25 / s, b = (R(2, 1) - R(1, 2)) * s, c = (R(0, 2) - R(2, 0)) * s,
    d = (R(1, 0) - R(0, 1)) * s;
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    const double s = 2 * std::sqrt(1 + R(0, 0) - R(1, 1) - R(2, 2));
    a = (R(2, 1) - R(1, 2)) / s, b = 0.25 * s, c = (R(0, 1) + R(1, 0)) / s,
    d = (R(0, 2) + R(2, 0)) / s;
  } else if (R(1, 1) > R(2, 2)) {
    const double s = 2 * std::sqrt(1 + R(1, 1) - R(0, 0) - R(2, 2));
    a = (R(0, 2) - R(2, 0)) / s, b = (R(0, 1) + R(1, 0)) / s, c = 0.25 * s,
    d = (R(1, 2) + R(2, 1)) / s;
  } else {
    const double s = 2 * std::sqrt(1 + R(2, 2) - R(0, 0) - R(1, 1));
    a = (R(1, 0) - R(0, 1)) / s, b = (R(0, 2) + R(2, 0)) / s, c = (R(1, 2) + R(2, 1)) / s,
    d = 0.25 * s;
  }
  if (a < 0) b = -b, c = -c, d = -d;
  q[0] = b, q[1] = c, q[2] = d;
}

short nifti_datatype(ImageWordType t) {
  switch (t) {
    case ImageWordType::u8:
      return DT_UINT8;
    case ImageWordType::i8:
      return DT_INT8;
    case ImageWordType::u16:
      return DT_UINT16;
    case ImageWordType::i16:
      return DT_INT16;
    case ImageWordType::u32:
      return DT_UINT32;
    case ImageWordType::i32:
      return DT_INT32;
    case ImageWordType::u64:
      return DT_UINT64;
    case ImageWordType::i64:
      return DT_INT64;
    case ImageWordType::f32:
      return DT_FLOAT32;
    case ImageWordType::f64:
      return DT_FLOAT64;
  }
  return DT_UNKNOWN;
}

std::string nifti(const std::string& path, const Image& image) {
  const auto& dims = image.dims();
  for (const std::size_t d : dims) {
    if (d > 32767) fail(path, "NIfTI-1 holds at most 32767 voxels along an axis");
  }
  nifti_1_header h;
  std::memset(&h, 0, sizeof h);
  h.sizeof_hdr = 348;
  h.dim[0] = 3;
  for (int i = 0; i < 3; ++i) h.dim[i + 1] = short(dims[i]);
  for (int i = 4; i < 8; ++i) h.dim[i] = 1;
  h.datatype = nifti_datatype(image.word_type());
  h.bitpix = short(8 * word_size(image.word_type()));
  double q[3], qfac;
  quaternion(image.direction, q, qfac);
  h.pixdim[0] = float(qfac);
  for (int i = 0; i < 3; ++i) h.pixdim[i + 1] = float(image.spacing[i]);
  for (int i = 4; i < 8; ++i) h.pixdim[i] = 1;
  h.vox_offset = 352;
  h.scl_slope = 1;
  h.scl_inter = 0;
  h.xyzt_units = NIFTI_UNITS_MM;
  std::strncpy(h.descrip, "Tessa", sizeof h.descrip);
  h.qform_code = NIFTI_XFORM_SCANNER_ANAT;
  h.sform_code = NIFTI_XFORM_SCANNER_ANAT;
  h.quatern_b = float(q[0]);
  h.quatern_c = float(q[1]);
  h.quatern_d = float(q[2]);
  h.qoffset_x = float(image.origin.x);
  h.qoffset_y = float(image.origin.y);
  h.qoffset_z = float(image.origin.z);
  float* rows[3] = {h.srow_x, h.srow_y, h.srow_z};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rows[r][c] = float(image.direction[3 * r + c] * image.spacing[c]);
    rows[r][3] = float(image.origin[r]);
  }
  std::memcpy(h.magic, "n+1\0", 4);
  std::string out(reinterpret_cast<const char*>(&h), sizeof h);
  out.append(4, '\0');  // no extension
  out.append(voxels(image));
  return out;
}

const char* met_type(ImageWordType t) {
  switch (t) {
    case ImageWordType::u8:
      return "MET_UCHAR";
    case ImageWordType::i8:
      return "MET_CHAR";
    case ImageWordType::u16:
      return "MET_USHORT";
    case ImageWordType::i16:
      return "MET_SHORT";
    case ImageWordType::u32:
      return "MET_UINT";
    case ImageWordType::i32:
      return "MET_INT";
    case ImageWordType::u64:
      return "MET_ULONG_LONG";
    case ImageWordType::i64:
      return "MET_LONG_LONG";
    case ImageWordType::f32:
      return "MET_FLOAT";
    case ImageWordType::f64:
      return "MET_DOUBLE";
  }
  return "";
}

std::string triple(Vec3 v, const char* sep = " ") {
  return num(v.x) + sep + num(v.y) + sep + num(v.z);
}

Vec3 column(const Image& image, int c) {
  return {image.direction[c], image.direction[3 + c], image.direction[6 + c]};
}

std::string metaimage(const Image& image) {
  const auto& d = image.dims();
  std::string h = "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = ";
  h += kBigEndian ? "True" : "False";
  h += "\nCompressedData = False\nTransformMatrix = " + triple(column(image, 0)) + " " +
       triple(column(image, 1)) + " " + triple(column(image, 2)) +
       "\nOffset = " + triple(image.origin) + "\nElementSpacing = " + triple(image.spacing) +
       "\nDimSize = " + std::to_string(d[0]) + " " + std::to_string(d[1]) + " " +
       std::to_string(d[2]) + "\nElementType = " + met_type(image.word_type()) +
       "\nElementDataFile = LOCAL\n";
  h.append(voxels(image));
  return h;
}

const char* nrrd_type(ImageWordType t) {
  switch (t) {
    case ImageWordType::u8:
      return "uint8";
    case ImageWordType::i8:
      return "int8";
    case ImageWordType::u16:
      return "uint16";
    case ImageWordType::i16:
      return "int16";
    case ImageWordType::u32:
      return "uint32";
    case ImageWordType::i32:
      return "int32";
    case ImageWordType::u64:
      return "uint64";
    case ImageWordType::i64:
      return "int64";
    case ImageWordType::f32:
      return "float";
    case ImageWordType::f64:
      return "double";
  }
  return "";
}

std::string nrrd(const Image& image) {
  const auto& d = image.dims();
  std::string h = std::string("NRRD0004\n# written by Tessa\ntype: ") +
                  nrrd_type(image.word_type()) +
                  "\ndimension: 3\nspace dimension: 3\nsizes: " + std::to_string(d[0]) + " " +
                  std::to_string(d[1]) + " " + std::to_string(d[2]) + "\nspace directions:";
  for (int c = 0; c < 3; ++c) h += " (" + triple(column(image, c) * image.spacing[c], ",") + ")";
  h += "\nspace origin: (" + triple(image.origin, ",") + ")\nendian: ";
  h += kBigEndian ? "big" : "little";
  h += "\nencoding: raw\n\n";
  h.append(voxels(image));
  return h;
}

}  // namespace

void write_image(const std::string& path, const Image& image) {
  const std::string name = io::lower(path);
  std::string bytes;
  const bool gz = ends_with(name, ".gz");
  if (!ends_with(name, ".inr") && !ends_with(name, ".inr.gz") && !ends_with(name, ".nii") &&
      !ends_with(name, ".nii.gz") && !ends_with(name, ".mha") && !ends_with(name, ".nrrd")) {
    fail(path,
         "unknown image file extension (expected .inr, .inr.gz, .nii, .nii.gz, .mha or "
         ".nrrd)");
  }
  if (image.empty()) fail(path, "the image is empty");
  if (ends_with(name, ".inr") || ends_with(name, ".inr.gz")) {
    bytes = inr(path, image);
  } else if (ends_with(name, ".nii") || ends_with(name, ".nii.gz")) {
    bytes = nifti(path, image);
  } else if (ends_with(name, ".mha")) {
    bytes = metaimage(image);
  } else {
    bytes = nrrd(image);
  }
  if (gz) bytes = gzip(path, bytes);
  io::OutputFile out(path);
  out.bytes(bytes.data(), bytes.size());
  out.close();
}

}  // namespace tessa
