// libFuzzer target of the image readers (io layer): the first byte chooses
// the format (its value modulo 6: .inr, .inr.gz, .nii, .nii.gz, .mha, .nrrd)
// and the rest goes to read_image_bytes under that name, with a 64 MiB
// limit. The reader must keep the promise of include/tessa/image.hpp: a sound
// Image (its buffer the size of its voxels, a positive finite voxel size, a
// finite origin, orthonormal axes), or an InputError of one printable line
// naming the input. Anything else is a finding: this target aborts, and
// sanitizer reports, crashes, hangs and too much memory end the run anyway.
//
// The seeds (tests/fuzz/corpus/image) are small valid files written by
// write_image, each after its selector byte; a gzip format given a raw file
// (or the reverse) is read too, the readers recognising gzip by its magic.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "tessa/error.hpp"
#include "tessa/image.hpp"

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "image_fuzz: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

void check_message(const std::string& message, const std::string& name) {
  const std::string prefix = "cannot read '" + name + "': ";
  if (message.compare(0, prefix.size(), prefix) != 0 || message.size() == prefix.size()) {
    finding("InputError without the name and a reason: " + message);
  }
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7e) finding("InputError message with a non-printable byte: " + message);
  }
}

void check_image(const tessa::Image& image, const std::string& name) {
  const auto& d = image.dims();
  if (d[0] == 0 || d[1] == 0 || d[2] == 0) finding(name + ": a dimension of 0");
  if (image.byte_size() != image.voxel_count() * tessa::word_size(image.word_type())) {
    finding(name + ": the buffer is not the voxels' size");
  }
  for (int i = 0; i < 3; ++i) {
    if (!(image.spacing[i] > 0) || !std::isfinite(image.spacing[i])) finding(name + ": spacing");
    if (!std::isfinite(image.origin[i])) finding(name + ": origin");
  }
  const auto& r = image.direction;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const double dot = r[a] * r[b] + r[3 + a] * r[3 + b] + r[6 + a] * r[6 + b];
      if (!(std::fabs(dot - (a == b ? 1 : 0)) < 1e-3)) finding(name + ": axes not orthonormal");
    }
  }
  // Every voxel is readable.
  double sum = 0;
  for (std::size_t v = 0; v < image.voxel_count(); ++v) sum += image.value(v);
  (void)sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kNames[] = {"fuzz.inr",    "fuzz.inr.gz", "fuzz.nii",
                                       "fuzz.nii.gz", "fuzz.mha",    "fuzz.nrrd"};
  const std::string name = kNames[data[0] % 6];
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  tessa::ImageReadOptions options;
  options.max_bytes = std::size_t{64} << 20;
  try {
    check_image(tessa::read_image_bytes(name, bytes, options), name);
  } catch (const tessa::InputError& e) {
    check_message(e.what(), name);
  } catch (const std::exception& e) {
    finding(name + ": an exception other than InputError: " + e.what());
  } catch (...) {
    finding(name + ": a non-standard exception");
  }
  return 0;
}
