// The image readers and writers (src/io/image*.cpp): the Image type, round
// trips of every written format and word type with their geometry, the
// formats' variants written by hand (the other byte order, NIfTI-2, the
// qform, .hdr/.img pairs, detached and compressed MetaImage and NRRD data),
// the bad-file corpus tests/io/bad_image and the fuzz seeds, and the CGAL
// images when TESSA_DATA_DIR holds them.
#include <gtest/gtest.h>
#include <nifti1.h>
#include <nifti2.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "corpus.hpp"
#include "tessa/error.hpp"
#include "tessa/image.hpp"

namespace tessa::test {
namespace {

namespace fs = std::filesystem;
using T = ImageWordType;

const std::string kBadDir = std::string(TESSA_SOURCE_DIR) + "/tests/io/bad_image";
const std::string kSeedDir = std::string(TESSA_SOURCE_DIR) + "/tests/fuzz/corpus/image";

const T kAllTypes[] = {T::u8,  T::i8,  T::u16, T::i16, T::u32,
                       T::i32, T::u64, T::i64, T::f32, T::f64};

fs::path scratch_dir() {
  return fs::temp_directory_path() / ("tessa_image_test_" + std::to_string(getpid()));
}

// A file in the scratch folder of this test process, removed at its end.
std::string scratch(const std::string& name) {
  struct Cleanup : ::testing::Environment {
    void TearDown() override {
      std::error_code ec;
      fs::remove_all(scratch_dir(), ec);
    }
  };
  static const bool registered = (::testing::AddGlobalTestEnvironment(new Cleanup), true);
  (void)registered;
  fs::create_directories(scratch_dir());
  return (scratch_dir() / name).string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_file(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string gzip_bytes(std::string_view in, int window_bits = 15 + 16) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, window_bits, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, uLong(in.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = uInt(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// A rotation whose axes are no coordinate axis: columns (0.6, 0.8, 0),
// (0, 0, 1), (0.8, -0.6, 0).
constexpr std::array<double, 9> kRotation{0.6, 0, 0.8, 0.8, 0, -0.6, 0, 1, 0};

// 3 x 4 x 5 voxels of type t, values filling much of the type's range.
Image sample(T t, bool rotated) {
  Image image({3, 4, 5}, t);
  const double scale = t == T::u8 || t == T::i8     ? 1
                       : t == T::u16 || t == T::i16 ? 1000
                       : t == T::u32 || t == T::i32 ? 1e7
                       : t == T::u64 || t == T::i64 ? 1e15
                                                    : 0.37;
  const bool is_signed = t == T::i8 || t == T::i16 || t == T::i32 || t == T::i64 || !is_integer(t);
  for (std::size_t v = 0; v < image.voxel_count(); ++v) {
    const double base = double((v * 37) % 101) - (is_signed ? 50 : 0);
    image.set(v, base * scale);
  }
  image.spacing = {0.5, 1.25, 2};
  image.origin = {-10.5, 3.25, 7};
  if (rotated) image.direction = kRotation;
  return image;
}

void expect_same(const Image& a, const Image& b, const std::string& what, double tol = 1e-6) {
  ASSERT_EQ(a.dims(), b.dims()) << what;
  ASSERT_EQ(a.word_type(), b.word_type()) << what;
  ASSERT_EQ(a.byte_size(), b.byte_size()) << what;
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byte_size()), 0) << what;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.spacing[i], b.spacing[i], tol) << what << " spacing " << i;
    EXPECT_NEAR(a.origin[i], b.origin[i], tol) << what << " origin " << i;
  }
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(a.direction[i], b.direction[i], tol) << what << " " << i;
}

void swap_words(char* p, std::size_t count, std::size_t size) {
  for (std::size_t i = 0; i < count; ++i, p += size) std::reverse(p, p + size);
}

TEST(ImageType, WordTypes) {
  const std::size_t sizes[] = {1, 1, 2, 2, 4, 4, 8, 8, 4, 8};
  const char* names[] = {"uint8", "int8",   "uint16", "int16",   "uint32",
                         "int32", "uint64", "int64",  "float32", "float64"};
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(word_size(kAllTypes[i]), sizes[i]);
    EXPECT_STREQ(word_type_name(kAllTypes[i]), names[i]);
    EXPECT_EQ(is_integer(kAllTypes[i]), i < 8);
  }
}

TEST(ImageType, SetRoundsAndClamps) {
  Image u8({2, 1, 1}, T::u8);
  u8.set(0, 2.5);
  EXPECT_EQ(u8.value(0), 3);
  u8.set(0, -7);
  EXPECT_EQ(u8.value(0), 0);
  u8.set(0, 1e9);
  EXPECT_EQ(u8.value(0), 255);
  u8.set(0, std::nan(""));
  EXPECT_EQ(u8.value(0), 0);
  Image i64({1, 1, 1}, T::i64);
  i64.set(0, 1e30);
  EXPECT_EQ(i64.value(0), double(std::numeric_limits<std::int64_t>::max()));
  i64.set(0, -1e30);
  EXPECT_EQ(i64.value(0), double(std::numeric_limits<std::int64_t>::min()));
  Image u64({1, 1, 1}, T::u64);
  u64.set(0, 1e30);
  EXPECT_EQ(u64.value(0), double(std::numeric_limits<std::uint64_t>::max()));
  Image f32({1, 1, 1}, T::f32);
  f32.set(0, 0.1);
  EXPECT_EQ(f32.value(0), double(0.1f));
  f32.set(0, 1e300);
  EXPECT_TRUE(std::isinf(f32.value(0)));
}

TEST(ImageType, IndexAndWorld) {
  Image image({3, 4, 5}, T::i16);
  EXPECT_EQ(image.index(1, 2, 3), 1u + 3 * (2 + 4 * 3));
  image.spacing = {0.5, 1.25, 2};
  image.origin = {1, 2, 3};
  image.direction = kRotation;
  const Vec3 p = image.world(1, 2, 3);
  // origin + 0.5 (0.6, 0.8, 0) + 2.5 (0, 0, 1) + 6 (0.8, -0.6, 0)
  EXPECT_NEAR(p.x, 1 + 0.3 + 4.8, 1e-12);
  EXPECT_NEAR(p.y, 2 + 0.4 - 3.6, 1e-12);
  EXPECT_NEAR(p.z, 3 + 2.5, 1e-12);
}

TEST(ImageType, ConstructorRefusesZeroAndTooLarge) {
  EXPECT_THROW(Image({0, 1, 1}, T::u8), InputError);
  EXPECT_THROW(Image({1000, 1000, 1000}, T::f64, 1 << 20), InputError);
  const std::size_t big = std::size_t{1} << 40;
  EXPECT_THROW(Image({big, big, big}, T::u8), InputError);
}

TEST(ImageReadWrite, RoundTripEveryFormatAndType) {
  const char* formats[] = {".inr", ".inr.gz", ".nii", ".nii.gz", ".mha", ".nrrd"};
  for (const char* ext : formats) {
    const bool rotated = std::string(ext).find("inr") == std::string::npos;
    for (const T t : kAllTypes) {
      const std::string what = std::string(word_type_name(t)) + ext;
      const std::string path = scratch("round_trip_" + std::string(word_type_name(t)) + ext);
      const Image image = sample(t, rotated);
      write_image(path, image);
      expect_same(read_image(path), image, what);
      const std::string bytes = read_file(path);
      expect_same(read_image_bytes("memory" + std::string(ext), bytes), image, what + " (memory)");
      if (std::string(ext).ends_with(".gz")) {
        EXPECT_EQ(std::uint8_t(bytes[0]), 0x1f) << what << " is not gzipped";
      }
    }
  }
}

TEST(ImageReadWrite, InrRefusesAnOrientation) {
  const std::string path = scratch("rotated.inr");
  EXPECT_EQ(error_of([&] { write_image(path, sample(T::u8, true)); }),
            "cannot write '" + path +
                "': Inrimage carries no orientation and the image's direction is not the identity");
}

TEST(ImageReadWrite, WriterErrors) {
  EXPECT_EQ(error_of([] { write_image("x.png", sample(T::u8, false)); }),
            "cannot write 'x.png': unknown image file extension (expected .inr, .inr.gz, .nii, "
            ".nii.gz, .mha or .nrrd)");
  EXPECT_EQ(error_of([] { write_image("x.nrrd", Image()); }),
            "cannot write 'x.nrrd': the image is empty");
  EXPECT_NE(error_of([] {
              write_image("/nonexistent/dir/x.nrrd", sample(T::u8, false));
            }).find("cannot write '/nonexistent/dir/x.nrrd'"),
            std::string::npos);
}

TEST(ImageReadWrite, NiftiReflectionThroughSformAndQform) {
  Image image = sample(T::i16, true);
  for (int r = 0; r < 3; ++r) image.direction[3 * r + 2] = -image.direction[3 * r + 2];
  const std::string path = scratch("reflected.nii");
  write_image(path, image);
  expect_same(read_image(path), image, "sform");
  // The same geometry from the quaternion and qfac alone.
  std::string bytes = read_file(path);
  const short zero = 0;
  std::memcpy(bytes.data() + offsetof(nifti_1_header, sform_code), &zero, 2);
  expect_same(read_image_bytes("q.nii", bytes), image, "qform");
  // Neither: pixdim along the identity.
  std::memcpy(bytes.data() + offsetof(nifti_1_header, qform_code), &zero, 2);
  const Image plain = read_image_bytes("p.nii", bytes);
  EXPECT_EQ(plain.direction, (std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(plain.origin, (Vec3{0, 0, 0}));
  EXPECT_EQ(plain.spacing, image.spacing);
}

TEST(ImageReadWrite, QformOfEveryQuadrant) {
  // Rotations whose largest diagonal entry is each of the four cases.
  const std::array<double, 9> rotations[] = {
      {1, 0, 0, 0, 1, 0, 0, 0, 1},   {1, 0, 0, 0, -1, 0, 0, 0, -1}, {-1, 0, 0, 0, 1, 0, 0, 0, -1},
      {-1, 0, 0, 0, -1, 0, 0, 0, 1}, {0, -1, 0, 1, 0, 0, 0, 0, 1},  kRotation};
  int n = 0;
  for (const auto& r : rotations) {
    Image image = sample(T::u8, false);
    image.direction = r;
    const std::string path = scratch("quadrant" + std::to_string(n++) + ".nii");
    write_image(path, image);
    std::string bytes = read_file(path);
    const short zero = 0;
    std::memcpy(bytes.data() + offsetof(nifti_1_header, sform_code), &zero, 2);
    expect_same(read_image_bytes("q.nii", bytes), image, "rotation " + std::to_string(n));
  }
}

// The NIfTI-1 file at `bytes` in the other byte order.
void swap_nifti1(std::string& bytes, std::size_t word) {
  char* h = bytes.data();
  const auto swap = [&](std::size_t offset, std::size_t size, std::size_t count) {
    swap_words(h + offset, count, size);
  };
  swap(offsetof(nifti_1_header, sizeof_hdr), 4, 1);
  swap(offsetof(nifti_1_header, dim), 2, 8);
  swap(offsetof(nifti_1_header, datatype), 2, 2);  // datatype, bitpix
  swap(offsetof(nifti_1_header, pixdim), 4, 8);
  swap(offsetof(nifti_1_header, vox_offset), 4, 3);  // vox_offset, scl_slope, scl_inter
  swap(offsetof(nifti_1_header, qform_code), 2, 2);  // qform_code, sform_code
  swap(offsetof(nifti_1_header, quatern_b), 4, 6 + 12);
  swap(352, word, (bytes.size() - 352) / word);
}

TEST(ImageReadWrite, NiftiBigEndian) {
  for (const T t : {T::i16, T::u32, T::f32, T::f64, T::i64}) {
    const Image image = sample(t, true);
    const std::string path = scratch("big.nii");
    write_image(path, image);
    std::string bytes = read_file(path);
    swap_nifti1(bytes, word_size(t));
    expect_same(read_image_bytes("big.nii", bytes), image, word_type_name(t));
    expect_same(read_image_bytes("big.nii.gz", gzip_bytes(bytes)), image, word_type_name(t));
  }
}

TEST(ImageReadWrite, Nifti2) {
  const Image image = sample(T::i16, true);
  nifti_2_header h;
  std::memset(&h, 0, sizeof h);
  h.sizeof_hdr = 540;
  std::memcpy(h.magic, "n+2\0\r\n\032\n", 8);
  h.datatype = DT_INT16;
  h.bitpix = 16;
  h.dim[0] = 4;
  for (int i = 0; i < 3; ++i) h.dim[i + 1] = std::int64_t(image.dims()[i]);
  h.dim[4] = 1;
  for (int i = 0; i < 8; ++i) h.pixdim[i] = 1;
  h.vox_offset = 544;
  h.sform_code = 2;
  double* rows[3] = {h.srow_x, h.srow_y, h.srow_z};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rows[r][c] = image.direction[3 * r + c] * image.spacing[c];
    rows[r][3] = image.origin[r];
  }
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  bytes.append(4, '\0');
  bytes.append(reinterpret_cast<const char*>(image.data()), image.byte_size());
  expect_same(read_image_bytes("two.nii", bytes), image, "nifti-2", 1e-12);
  expect_same(read_image_bytes("two.nii.gz", gzip_bytes(bytes)), image, "nifti-2 gz", 1e-12);
  const std::string path = scratch("two.nii");
  write_file(path, bytes);
  expect_same(read_image(path), image, "nifti-2 file", 1e-12);
  // The other byte order.
  char* p = bytes.data();
  swap_words(p + offsetof(nifti_2_header, sizeof_hdr), 1, 4);
  swap_words(p + offsetof(nifti_2_header, datatype), 2, 2);  // datatype, bitpix
  swap_words(p + offsetof(nifti_2_header, dim), 8, 8);
  swap_words(p + offsetof(nifti_2_header, pixdim), 8, 8);
  swap_words(p + offsetof(nifti_2_header, vox_offset), 3, 8);  // vox_offset, scl_slope, scl_inter
  swap_words(p + offsetof(nifti_2_header, qform_code), 2, 4);  // qform_code, sform_code
  swap_words(p + offsetof(nifti_2_header, quatern_b), 6 + 12, 8);
  swap_words(p + 544, image.voxel_count(), 2);
  expect_same(read_image_bytes("big2.nii", bytes), image, "nifti-2 big-endian", 1e-12);
}

TEST(ImageReadWrite, NearlyOrthogonalAxesAreMadeOrthonormal) {
  // Axes 1e-6 off a right angle (within the tolerance of float headers).
  const std::string header =
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n"
      "space directions: (2,0,0) (0.000001,3,0) (0,0,4)\nspace origin: (1,2,3)\n\n\x05";
  const Image image = read_image_bytes("skew.nrrd", header);
  const auto& d = image.direction;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const double dot = d[a] * d[b] + d[3 + a] * d[3 + b] + d[6 + a] * d[6 + b];
      EXPECT_NEAR(dot, a == b ? 1 : 0, 1e-15) << a << " " << b;
    }
  }
  EXPECT_NEAR(image.spacing.y, 3, 1e-12);
  EXPECT_EQ(image.value(0), 5);
}

TEST(ImageReadWrite, HeaderSizeAndByteSkip) {
  // MetaImage HeaderSize -1: the voxels are the data file's last bytes.
  const std::string mhd = scratch("skip.mhd");
  write_file(scratch("skip.raw"), "junk\x01\x02");
  write_file(mhd,
             "NDims = 3\nDimSize = 2 1 1\nElementType = MET_UCHAR\nHeaderSize = -1\n"
             "ElementDataFile = skip.raw\n");
  Image image = read_image(mhd);
  EXPECT_EQ(image.value(0), 1);
  EXPECT_EQ(image.value(1), 2);
  // NRRD line skip and byte skip in a detached file.
  const std::string nhdr = scratch("skip.nhdr");
  write_file(scratch("skip2.raw"), "line one\nline two\nXY\x07\x08");
  write_file(nhdr,
             "NRRD0005\ntype: uchar\ndimension: 3\nsizes: 1 2 1\nencoding: raw\n"
             "line skip: 2\nbyte skip: 2\ndata file: skip2.raw\n");
  image = read_image(nhdr);
  EXPECT_EQ(image.value(0), 7);
  EXPECT_EQ(image.value(1), 8);
}

TEST(ImageReadWrite, NiftiPair) {
  const Image image = sample(T::u16, true);
  const std::string nii = scratch("pair.nii");
  write_image(nii, image);
  std::string bytes = read_file(nii);
  std::string hdr = bytes.substr(0, 348);
  std::memcpy(hdr.data() + offsetof(nifti_1_header, magic), "ni1\0", 4);
  const float zero = 0;
  std::memcpy(hdr.data() + offsetof(nifti_1_header, vox_offset), &zero, 4);
  write_file(scratch("pair.hdr"), hdr);
  write_file(scratch("pair.img"), bytes.substr(352));
  expect_same(read_image(scratch("pair.hdr")), image, ".hdr");
  expect_same(read_image(scratch("pair.img")), image, ".img");
  EXPECT_EQ(error_of([&] { read_image_bytes("pair.hdr", hdr); }),
            "cannot read 'pair.hdr': a NIfTI .hdr needs its .img: there is no folder to find it "
            "in");
}

TEST(ImageReadWrite, NiftiRefusesScaling) {
  const std::string path = scratch("scaled.nii");
  write_image(path, sample(T::i16, false));
  std::string bytes = read_file(path);
  const float two = 2;
  std::memcpy(bytes.data() + offsetof(nifti_1_header, scl_slope), &two, 4);
  EXPECT_EQ(error_of([&] { read_image_bytes("s.nii", bytes); }),
            "cannot read 's.nii': scl_slope 2 and scl_inter 0: scaled voxel values are not "
            "supported (scl_slope must be 0, or 1 with scl_inter 0)");
  const float zero = 0;
  std::memcpy(bytes.data() + offsetof(nifti_1_header, scl_slope), &zero, 4);
  EXPECT_NO_THROW(read_image_bytes("s.nii", bytes));
  // NaN, as nibabel writes for no scaling, is no scaling.
  const float nan = std::nanf("");
  std::memcpy(bytes.data() + offsetof(nifti_1_header, scl_slope), &nan, 4);
  std::memcpy(bytes.data() + offsetof(nifti_1_header, scl_inter), &nan, 4);
  EXPECT_NO_THROW(read_image_bytes("s.nii", bytes));
}

TEST(ImageReadWrite, InrBigEndianAndGzip) {
  const Image image = sample(T::u16, false);
  const std::string path = scratch("big.inr");
  write_image(path, image);
  std::string bytes = read_file(path);
  const std::size_t cpu = bytes.find("CPU=decm");
  ASSERT_NE(cpu, std::string::npos);
  bytes.replace(cpu, 8, "CPU=sgi\n");
  swap_words(bytes.data() + 256, image.voxel_count(), 2);
  expect_same(read_image_bytes("big.inr", bytes), image, "inr sgi");
  expect_same(read_image_bytes("big.inr.gz", gzip_bytes(bytes)), image, "inr sgi gz");
  // Two gzip members, as `cat a.gz b.gz` makes.
  const std::string two = gzip_bytes(bytes.substr(0, 100)) + gzip_bytes(bytes.substr(100));
  expect_same(read_image_bytes("two.inr.gz", two), image, "two members");
}

TEST(ImageReadWrite, MetaImageVariants) {
  const Image image = sample(T::f32, true);
  const std::string mha = scratch("variants.mha");
  write_image(mha, image);
  const std::string bytes = read_file(mha);
  const std::size_t local = bytes.find("ElementDataFile = LOCAL\n");
  ASSERT_NE(local, std::string::npos);
  const std::string header = bytes.substr(0, local);
  std::string data = bytes.substr(local + 24);
  // Detached raw data beside the header.
  write_file(scratch("variants.raw"), data);
  write_file(scratch("variants.mhd"), header + "ElementDataFile = variants.raw\n");
  expect_same(read_image(scratch("variants.mhd")), image, ".mhd");
  // Compressed, inline with its size and detached without.
  const std::string z = gzip_bytes(data, 15);
  expect_same(
      read_image_bytes("z.mha", header + "CompressedData = True\nCompressedDataSize = " +
                                    std::to_string(z.size()) + "\nElementDataFile = LOCAL\n" + z),
      image, "compressed .mha");
  write_file(scratch("variants.zraw"), z);
  write_file(scratch("z.mhd"), header + "CompressedData = True\nElementDataFile = variants.zraw\n");
  expect_same(read_image(scratch("z.mhd")), image, "compressed .mhd");
  // Most significant byte first, and the other key spellings.
  std::string big = data;
  swap_words(big.data(), image.voxel_count(), 4);
  std::string h2 = header;
  const std::size_t msb = h2.find("BinaryDataByteOrderMSB = False");
  h2.replace(msb, 30, "ElementByteOrderMSB = True");
  const std::size_t tm = h2.find("TransformMatrix");
  h2.replace(tm, 15, "Orientation");
  const std::size_t off = h2.find("Offset");
  h2.replace(off, 6, "Origin");
  expect_same(read_image_bytes("big.mha", h2 + "ElementDataFile = LOCAL\n" + big), image,
              "big-endian .mha");
  EXPECT_EQ(
      error_of([&] { read_image_bytes("d.mhd", header + "ElementDataFile = variants.raw\n"); }),
      "cannot read 'd.mhd': the data file 'variants.raw' (ElementDataFile) cannot be read "
      "from memory: there is no folder to find it in");
}

TEST(ImageReadWrite, NrrdVariants) {
  const Image image = sample(T::i16, true);
  const std::string path = scratch("variants.nrrd");
  write_image(path, image);
  const std::string bytes = read_file(path);
  const std::size_t blank = bytes.find("\n\n");
  ASSERT_NE(blank, std::string::npos);
  std::string header = bytes.substr(0, blank + 1);
  const std::string data = bytes.substr(blank + 2);
  const auto replace = [](std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  // Attached gzip, a type's other spelling, comments and key-value pairs.
  const std::string gz = replace(replace(header, "encoding: raw", "encoding: gzip"), "type: int16",
                                 "type: signed short int") +
                         "# a comment\nfoo:=bar\n\n" + gzip_bytes(data);
  expect_same(read_image_bytes("gz.nrrd", gz), image, "gzip .nrrd");
  // Detached gzip data.
  write_file(scratch("variants.raw.gz"), gzip_bytes(data));
  write_file(scratch("variants.nhdr"),
             replace(header, "encoding: raw", "encoding: gz") + "data file: variants.raw.gz\n");
  expect_same(read_image(scratch("variants.nhdr")), image, ".nhdr gz");
  // Big-endian raw.
  std::string big = data;
  swap_words(big.data(), image.voxel_count(), 2);
  expect_same(
      read_image_bytes("big.nrrd", replace(header, "endian: little", "endian: big") + "\n" + big),
      image, "big-endian .nrrd");
  // Spacings without directions: the identity.
  const std::string plain =
      "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 2 1 1\nspacings: 0.5 2 3\n"
      "encoding: raw\n\n\x07\x09";
  const Image p = read_image_bytes("plain.nrrd", plain);
  EXPECT_EQ(p.spacing, (Vec3{0.5, 2, 3}));
  EXPECT_EQ(p.value(1), 9);
}

// A file's header is read in pieces (64 KiB first) and its voxels straight
// into the image: a header longer than the first piece, lines cut at its end,
// and a truncated or oversized file read as from memory, with the same
// messages.
TEST(ImageReadWrite, FilesReadAsMemory) {
  const Image image = sample(T::u16, false);
  const auto padded = [](std::string bytes, std::size_t at, const std::string& line) {
    std::string pad;
    while (pad.size() < 200000) pad += line;
    return bytes.insert(at, pad);
  };
  std::vector<std::pair<std::string, std::string>> files;
  for (const char* ext : {".inr", ".nrrd", ".mha", ".nii"}) {
    const std::string path = scratch(std::string("long") + ext);
    write_image(path, image);
    std::string bytes = read_file(path);
    const std::string e = ext;
    if (e == ".inr") bytes = padded(bytes, bytes.find("##}\n"), "#a comment line\n");
    if (e == ".nrrd") bytes = padded(bytes, bytes.find('\n') + 1, "# a comment line\n");
    if (e == ".mha") bytes = padded(bytes, 0, "Comment = a comment line\n");
    files.emplace_back(path, bytes);
  }
  for (const auto& [path, bytes] : files) {
    write_file(path, bytes);
    expect_same(read_image(path), image, path);
    for (const std::string& changed : {bytes.substr(0, bytes.size() - 1), bytes + "x"}) {
      write_file(path, changed);
      const std::string from_file = error_of([&] { read_image(path); });
      EXPECT_NE(from_file, "") << path;
      EXPECT_EQ(from_file, error_of([&] { read_image_bytes(path, changed); })) << path;
    }
  }
}

TEST(ImageReadWrite, HugeClaimsAreRefusedBeforeAllocating) {
  // 10^12 voxels in a few bytes of gzip: refused by the limit.
  const std::string header =
      "#INRIMAGE-4#{\nXDIM=10000\nYDIM=10000\nZDIM=10000\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n";
  std::string h = header;
  h.append(252 - h.size(), '\n');
  h += "##}\n";
  EXPECT_EQ(error_of([&] { read_image_bytes("huge.inr.gz", gzip_bytes(h + "abc")); }),
            "cannot read 'huge.inr.gz': the image needs 1000000000000 bytes (10000 x 10000 x "
            "10000 voxels of uint8), more than the limit of 8589934592");
  // 1 GB allowed by the limit but absent from the stream: the buffer grows
  // with what arrives only.
  std::string g =
      "#INRIMAGE-4#{\nXDIM=1000\nYDIM=1000\nZDIM=1000\nTYPE=unsigned fixed\n"
      "PIXSIZE=8 bits\n";
  g.append(252 - g.size(), '\n');
  g += "##}\n";
  EXPECT_EQ(error_of([&] { read_image_bytes("g.inr.gz", gzip_bytes(g + "abc")); }),
            "cannot read 'g.inr.gz': holds 3 bytes of voxel data, the header needs 1000000000");
  ImageReadOptions small;
  small.max_bytes = 100;
  EXPECT_EQ(error_of([&] {
              read_image_bytes("s.nrrd",
                               "NRRD0004\ntype: uint8\ndimension: 3\n"
                               "sizes: 10 10 10\nencoding: raw\n\n",
                               small);
            }),
            "cannot read 's.nrrd': the image needs 1000 bytes (10 x 10 x 10 voxels of uint8), more "
            "than the limit of 100");
}

TEST(ImageReadWrite, UnknownExtensionAndMissingFile) {
  EXPECT_EQ(error_of([] { read_image_bytes("x.png", "abc"); }),
            "cannot read 'x.png': unknown image file extension (expected .inr, .inr.gz, .nii, "
            ".nii.gz, .hdr, .mha, .mhd, .nrrd or .nhdr)");
  EXPECT_EQ(error_of([] { read_image("/nonexistent/x.nrrd"); }),
            "cannot read '/nonexistent/x.nrrd': cannot open (No such file or directory)");
}

// The in-memory reader gives the file's message, except where the file
// names a data file beside it (then refused from memory).
bool names_a_data_file(const std::string& name) {
  return name.ends_with(".mhd") || name.ends_with(".nhdr") || name.ends_with(".hdr");
}

TEST(ImageCorpus, BadFilesGiveTheirMessage) {
  const auto expected = expected_messages(kBadDir);
  EXPECT_GE(expected.size(), 15u);
  for (const auto& [name, message] : expected) {
    const std::string path = kBadDir + "/" + name;
    ASSERT_TRUE(fs::is_regular_file(path)) << "expected.tsv lists a missing " << name;
    EXPECT_EQ(error_of([&] { read_image(path); }), "cannot read '" + path + "': " + message)
        << name;
    const std::string bytes = read_file(path);
    const std::string in_memory = error_of([&] { read_image_bytes(name, bytes); });
    if (names_a_data_file(name)) {
      EXPECT_EQ(in_memory.rfind("cannot read '" + name + "': ", 0), 0u) << in_memory;
    } else {
      EXPECT_EQ(in_memory, "cannot read '" + name + "': " + message) << name;
    }
  }
  for (const auto& entry : fs::directory_iterator(kBadDir)) {
    const std::string name = entry.path().filename().string();
    if (name != "expected.tsv" && !name.ends_with(".raw")) {
      EXPECT_TRUE(expected.count(name)) << name << " is not in expected.tsv";
    }
  }
}

// The fuzz seeds: a selector byte (its value modulo 6 choosing the format,
// as image_fuzz.cpp does), then a valid file.
TEST(ImageCorpus, FuzzSeedsKeepThePromise) {
  static const char* const kNames[] = {"seed.inr",    "seed.inr.gz", "seed.nii",
                                       "seed.nii.gz", "seed.mha",    "seed.nrrd"};
  std::size_t images = 0;
  for (const auto& entry : fs::directory_iterator(kSeedDir)) {
    const std::string bytes = read_file(entry.path().string());
    ASSERT_FALSE(bytes.empty()) << entry.path();
    const std::string name = kNames[static_cast<unsigned char>(bytes[0]) % 6];
    const Image image = read_image_bytes(name, std::string_view(bytes).substr(1));
    EXPECT_EQ(image.byte_size(), image.voxel_count() * word_size(image.word_type()))
        << entry.path();
    EXPECT_LE(bytes.size(), 1024u) << entry.path() << ": keep the seeds small";
    ++images;
  }
  EXPECT_GE(images, 12u);
}

// Files written by nibabel 5.0 (Debian 12): an int16 2 x 3 x 4 image whose
// data[i, j, k] is i + 2 j + 6 k, affine rows (0 -0.5 0 10), (0.75 0 0 -20),
// (0 0 1.5 5), scl_slope and scl_inter NaN; in the sform and qform, the
// qform only, and NIfTI-2.
TEST(ImageReadWrite, NibabelFiles) {
  const std::string dir = std::string(TESSA_SOURCE_DIR) + "/tests/io/good_image/";
  for (const char* name :
       {"nibabel_sform.nii", "nibabel_sform.nii.gz", "nibabel_qform.nii", "nibabel_nifti2.nii"}) {
    const Image image = read_image(dir + name);
    EXPECT_EQ(image.dims(), (std::array<std::size_t, 3>{2, 3, 4})) << name;
    EXPECT_EQ(image.word_type(), T::i16) << name;
    EXPECT_EQ(image.value(1, 2, 3), 23) << name;
    const Vec3 spacing{0.75, 0.5, 1.5}, origin{10, -20, 5};
    const std::array<double, 9> direction{0, -1, 0, 1, 0, 0, 0, 0, 1};
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(image.spacing[i], spacing[i], 1e-7) << name;
      EXPECT_NEAR(image.origin[i], origin[i], 1e-7) << name;
    }
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(image.direction[i], direction[i], 1e-7) << name;
  }
}

#ifdef TESSA_DATA_DIR
const std::string kDataDir = TESSA_DATA_DIR;
#else
const std::string kDataDir;
#endif

TEST(ImageCgalData, LiverAndSkull) {
  const std::string liver = kDataDir + "/images/liver.inr.gz";
  if (kDataDir.empty() || !fs::exists(liver)) {
    GTEST_SKIP() << "TESSA_DATA_DIR does not hold images/liver.inr.gz";
  }
  const Image image = read_image(liver);
  EXPECT_EQ(image.dims(), (std::array<std::size_t, 3>{438, 353, 165}));
  EXPECT_EQ(image.word_type(), T::u8);
  EXPECT_NEAR(image.spacing.x, 0.617188, 1e-9);
  EXPECT_NEAR(image.spacing.z, 1.33333, 1e-9);
  double most = 0;
  for (std::size_t v = 0; v < image.voxel_count(); ++v) most = std::max(most, image.value(v));
  EXPECT_GT(most, 0);
  const Image skull = read_image(kDataDir + "/images/skull_2.9.inr");
  EXPECT_EQ(skull.dims(), (std::array<std::size_t, 3>{64, 64, 64}));
  EXPECT_EQ(skull.word_type(), T::f32);
  EXPECT_NEAR(skull.spacing.z, 3.65079, 1e-9);
  // The tiny test images, when the whole archive was extracted
  // (scripts/cgal-data.sh takes liver and skull only).
  for (const char* name :
       {"420.inr", "40420.inr", "12323.inr", "20012323.inr", "small-scalar.inr"}) {
    if (!fs::exists(kDataDir + "/images/" + name)) continue;
    const Image small = read_image(kDataDir + "/images/" + name);
    EXPECT_EQ(small.dims(), (std::array<std::size_t, 3>{2, 2, 2})) << name;
  }
}

}  // namespace
}  // namespace tessa::test
