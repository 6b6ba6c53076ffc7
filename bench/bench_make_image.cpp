// The synthetic labeled image of the image benchmark (run_mesh_image.sh): an
// abdomen-like uint8 volume of 512 x 512 x 172 voxels of 0.78 x 0.78 x 1.6 mm,
// the size and spacing of the 3D-IRCADb scans of the CGAL manual's
// performance table, written with tessa::write_image (.inr: both
// bench_mesh_image and bench_cgal_mesh_image read it). Deterministic from the
// seed: the shapes are drawn with bench_points.hpp's SplitMix64 and the
// voxels classified with +, -, *, / and sqrt only, so every build writes the same
// bytes.
//
//   bench_make_image --out F.inr [--seed 1] [--dims 512,512,172]
//
// --dims changes the voxel count but not the volume's extent (399.36 x
// 399.36 x 275.2 mm; the spacing follows), for quick runs. Voxel (0,0,0)'s
// centre is at the origin. The labels, each shape's centre, semi-axes and a
// small rotation jittered by the seed (lengths in mm from the volume's
// centre; later shapes win where they overlap):
//   1    body: ellipsoid (165, 120, 160) at (0, 10, 0), cut by the volume's
//        top and bottom faces (its z semi-axis exceeds 137.6): the label that
//        touches the image boundary, as a CT scan's body does;
//   4    a lobed blob (three metaballs) on the front of the body, half out
//        of it: touches 0 and 1 (a triple line 0/1/4);
//   2    liver: ellipsoid (80, 58, 52) at (-50, -10, 30);
//   3    spleen: ellipsoid (48, 42, 46) at (58, -12, 40), overlapping the
//        liver: an interface 2/3 and triple lines 1/2/3;
//   127  kidneys: ellipsoids (26, 21, 44) at (-48, 42, -16) and (60, 56, -34),
//        the left one against the liver (triple lines 1/2/127).
// It prints one key=value line: the voxels of each label, the face-adjacent
// voxel pairs of each pair of labels and the voxels of each label on the
// image's faces, to show the contacts above.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bench_points.hpp"
#include "tessa/image.hpp"

namespace {

using V3 = std::array<double, 3>;

struct Ellipsoid {
  int label = 0;
  V3 centre{}, axes{};
  std::array<double, 9> rot{};  // row-major rotation; its rows map world to local axes
};

// A rotation close to the identity, from a unit quaternion (1, e) normalised,
// each component of e uniform in [-tilt, tilt]: products, sums and one sqrt.
std::array<double, 9> small_rotation(tessa_bench::SplitMix64& rng, double tilt) {
  double w = 1, x = tilt * (2 * rng.uniform() - 1), y = tilt * (2 * rng.uniform() - 1),
         z = tilt * (2 * rng.uniform() - 1);
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Ellipsoid make_ellipsoid(tessa_bench::SplitMix64& rng, int label, V3 centre, V3 axes) {
  Ellipsoid e;
  e.label = label;
  for (int a = 0; a < 3; ++a) {
    e.centre[a] = centre[a] + 4 * (2 * rng.uniform() - 1);       // +-4 mm
    e.axes[a] = axes[a] * (1 + 0.05 * (2 * rng.uniform() - 1));  // +-5%
  }
  e.rot = small_rotation(rng, 0.15);  // up to about 17 degrees
  return e;
}

bool inside(const Ellipsoid& e, const V3& p) {
  const V3 d{p[0] - e.centre[0], p[1] - e.centre[1], p[2] - e.centre[2]};
  double s = 0;
  for (int a = 0; a < 3; ++a) {
    const double q =
        (e.rot[3 * a] * d[0] + e.rot[3 * a + 1] * d[1] + e.rot[3 * a + 2] * d[2]) / e.axes[a];
    s += q * q;
  }
  return s <= 1;
}

// Metaballs with the polynomial falloff (1 - d^2 / R^2)^3: inside where the
// sum exceeds 0.3.
struct Blob {
  int label = 0;
  std::vector<std::pair<V3, double>> balls;  // centre, radius
};

bool inside(const Blob& b, const V3& p) {
  double f = 0;
  for (const auto& [c, r] : b.balls) {
    const double d2 = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) +
                      (p[2] - c[2]) * (p[2] - c[2]);
    const double t = 1 - d2 / (r * r);
    if (t > 0) f += t * t * t;
  }
  return f > 0.3;
}

[[noreturn]] void usage(const char* prog, const std::string& error) {
  if (!error.empty()) std::fprintf(stderr, "%s: %s\n", prog, error.c_str());
  std::fprintf(stderr, "usage: %s --out F.inr [--seed 1] [--dims 512,512,172]\n", prog);
  std::exit(error.empty() ? 0 : 2);
}

}  // namespace

int main(int argc, char** argv) {
  const char* prog = argv[0];
  std::string out;
  uint64_t seed = 1;
  // The 512 x 512 x 172 volume of 0.78 x 0.78 x 1.6 mm voxels. Other dims
  // keep its extent: spacing = nominal * (nominal dims / dims), exactly the
  // nominal spacing at the nominal dims.
  const V3 nominal_spacing{0.78, 0.78, 1.6};
  const std::array<size_t, 3> nominal_dims{512, 512, 172};
  std::array<size_t, 3> dims = nominal_dims;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc && a != "--help" && a != "-h") usage(prog, a + " needs a value");
    if (a == "--out") {
      out = argv[++i];
    } else if (a == "--seed") {
      const char* s = argv[++i];
      char* end = nullptr;
      seed = std::strtoull(s, &end, 10);
      if (end == s || *end) usage(prog, std::string("bad seed '") + s + "'");
    } else if (a == "--dims") {
      const char* s = argv[++i];
      unsigned long x = 0, y = 0, z = 0;
      char tail = 0;
      if (std::sscanf(s, "%lu,%lu,%lu%c", &x, &y, &z, &tail) != 3 || !x || !y || !z || x > 4096 ||
          y > 4096 || z > 4096)
        usage(prog, std::string("bad dims '") + s + "'");
      dims = {x, y, z};
    } else if (a == "--help" || a == "-h") {
      usage(prog, "");
    } else {
      usage(prog, "unknown argument '" + a + "'");
    }
  }
  if (out.empty()) usage(prog, "--out is required");

  tessa_bench::SplitMix64 rng(seed * 0x2545F4914F6CDD1Dull + 17);
  std::vector<Ellipsoid> ellipsoids;  // in order of priority, lowest first
  ellipsoids.push_back(make_ellipsoid(rng, 1, {0, 10, 0}, {165, 120, 160}));
  Blob blob;
  blob.label = 4;
  for (const V3 c : {V3{-20, -104, 10}, V3{8, -110, 30}, V3{25, -98, -5}}) {
    V3 jittered = c;
    for (double& x : jittered) x += 3 * (2 * rng.uniform() - 1);
    blob.balls.push_back({jittered, 26 * (1 + 0.05 * (2 * rng.uniform() - 1))});
  }
  ellipsoids.push_back(make_ellipsoid(rng, 2, {-50, -10, 30}, {80, 58, 52}));
  ellipsoids.push_back(make_ellipsoid(rng, 3, {58, -12, 40}, {48, 42, 46}));
  ellipsoids.push_back(make_ellipsoid(rng, 127, {-48, 42, -16}, {26, 21, 44}));
  ellipsoids.push_back(make_ellipsoid(rng, 127, {60, 56, -34}, {26, 21, 44}));

  try {
    const auto t0 = std::chrono::steady_clock::now();
    tessa::Image image(dims, tessa::ImageWordType::u8);
    V3 spacing{};
    for (int a = 0; a < 3; ++a)
      spacing[a] = nominal_spacing[a] * (double(nominal_dims[a]) / double(dims[a]));
    image.spacing = {spacing[0], spacing[1], spacing[2]};
    // Shapes are placed about the centre of the volume.
    V3 centre{};
    for (int a = 0; a < 3; ++a) centre[a] = 0.5 * double(dims[a] - 1) * spacing[a];
    std::byte* data = image.data();
    std::map<int, uint64_t> voxels;
    for (size_t k = 0; k < dims[2]; ++k)
      for (size_t j = 0; j < dims[1]; ++j)
        for (size_t i = 0; i < dims[0]; ++i) {
          const V3 p{double(i) * spacing[0] - centre[0], double(j) * spacing[1] - centre[1],
                     double(k) * spacing[2] - centre[2]};
          int label = 0;
          if (inside(ellipsoids[0], p)) label = ellipsoids[0].label;
          if (inside(blob, p)) label = blob.label;
          for (size_t e = 1; e < ellipsoids.size(); ++e)
            if (inside(ellipsoids[e], p)) label = ellipsoids[e].label;
          data[image.index(i, j, k)] = std::byte(label);
          ++voxels[label];
        }

    // Contacts: face-adjacent pairs of different labels, and voxels on the
    // image's faces.
    std::map<std::pair<int, int>, uint64_t> pairs;
    std::map<int, uint64_t> on_boundary;
    const auto label_at = [&](size_t i, size_t j, size_t k) {
      return int(data[image.index(i, j, k)]);
    };
    for (size_t k = 0; k < dims[2]; ++k)
      for (size_t j = 0; j < dims[1]; ++j)
        for (size_t i = 0; i < dims[0]; ++i) {
          const int l = label_at(i, j, k);
          if (i == 0 || j == 0 || k == 0 || i + 1 == dims[0] || j + 1 == dims[1] ||
              k + 1 == dims[2])
            ++on_boundary[l];
          const std::array<std::array<size_t, 3>, 3> next{
              {{i + 1, j, k}, {i, j + 1, k}, {i, j, k + 1}}};
          for (const auto& n : next) {
            if (n[0] >= dims[0] || n[1] >= dims[1] || n[2] >= dims[2]) continue;
            const int m = label_at(n[0], n[1], n[2]);
            if (m != l) ++pairs[{std::min(l, m), std::max(l, m)}];
          }
        }

    tessa::write_image(out, image);
    const double seconds = tessa_bench::seconds_since(t0);

    std::string line = "out=" + out + " seed=" + std::to_string(seed) +
                       " dims=" + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                       std::to_string(dims[2]);
    char buf[128];
    std::snprintf(buf, sizeof buf, " spacing=%g,%g,%g seconds=%.3f", spacing[0], spacing[1],
                  spacing[2], seconds);
    line += buf;
    std::string field = " voxels=";
    for (const auto& [l, n] : voxels) field += std::to_string(l) + ":" + std::to_string(n) + ",";
    line += field.substr(0, field.size() - 1);
    field = " contacts=";
    for (const auto& [lm, n] : pairs)
      field += std::to_string(lm.first) + "/" + std::to_string(lm.second) + ":" +
               std::to_string(n) + ",";
    line += field.substr(0, field.size() - 1);
    field = " on_image_faces=";
    for (const auto& [l, n] : on_boundary)
      field += std::to_string(l) + ":" + std::to_string(n) + ",";
    line += field.substr(0, field.size() - 1);
    std::printf("%s\n", line.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_make_image: %s\n", e.what());
    return 2;
  }
}
