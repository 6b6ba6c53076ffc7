// The surface readers: small surfaces written here in each format come back
// exactly (a tetrahedron, a cube with a patch per side), the encodings of one
// format agree, STL corners merge, OBJ indices and groups, PLY properties and
// element orders are read as documented, and read_surface dispatches on the
// extension. Malformed files are the corpus test's (surface_corpus_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "corpus.hpp"
#include "io/surface_reader.hpp"
#include "process.hpp"
#include "tessa/error.hpp"
#include "tessa/io.hpp"
#include "tessa/surface.hpp"
#include "test_mesh.hpp"

namespace tessa::test {
namespace {

void write_bytes(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr) << path;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string point_text(const Vec3& p) {
  return num(p.x) + " " + num(p.y) + " " + num(p.z);
}

// A tetrahedron turned outward, patch 1; coordinates that are no short
// decimals, so that a reader that rounds is caught.
TriangleSurface tetrahedron() {
  TriangleSurface s;
  s.points = {{0.1, 0.2, 0.3}, {1.0 / 3, 0, 0}, {0, 2.0 / 3, 1e-7}, {-0.0, 0, 5e300}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  s.patch = {1, 1, 1, 1};
  return s;
}

// The unit cube, two triangles a side, patch 1..6 by side (-x, +x, -y, +y,
// -z, +z); coordinates exact in float, for binary STL.
TriangleSurface cube() {
  TriangleSurface s;
  for (int i = 0; i < 8; ++i)
    s.points.push_back({double(i & 1), double(i >> 1 & 1), 0.25 * (i >> 2)});
  s.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
  s.patch = {1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6};
  return s;
}

void expect_same(const TriangleSurface& a, const TriangleSurface& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(a.points[i].x + 0.0),
              std::bit_cast<uint64_t>(b.points[i].x + 0.0))
        << i;
    EXPECT_EQ(a.points[i], b.points[i]) << "point " << i;
  }
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.patch, b.patch);
}

// Triangles by their corners' coordinates, rotated to start at the smallest
// corner, with the patch: what must agree whatever the point numbering.
using GeoTriangle = std::tuple<std::array<std::array<double, 3>, 3>, int>;
std::multiset<GeoTriangle> geometry(const TriangleSurface& s) {
  std::multiset<GeoTriangle> out;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    std::array<std::array<double, 3>, 3> c;
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = s.points[s.triangles[t][k]];
      c[k] = {p.x, p.y, p.z};
    }
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    out.insert({c, s.patch[t]});
  }
  return out;
}

std::string to_off(const TriangleSurface& s) {
  std::string o = "OFF\n# a comment\n" + std::to_string(s.points.size()) + " " +
                  std::to_string(s.triangles.size()) + " 0\n";
  for (const Vec3& p : s.points) o += point_text(p) + "\n";
  for (const auto& t : s.triangles) {
    o += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
         "\n";
  }
  return o;
}

// Groups named after the patch, one `g` line at each change.
std::string to_obj(const TriangleSurface& s, const std::string& statement = "g") {
  std::string o = "# obj\n";
  for (const Vec3& p : s.points) o += "v " + point_text(p) + "\n";
  int patch = 0;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.patch[t] != patch) {
      patch = s.patch[t];
      o.append(statement).append(" side ").append(std::to_string(patch)).append("\n");
    }
    o += "f";
    for (uint32_t v : s.triangles[t]) o.append(" ").append(std::to_string(v + 1));
    o += "\n";
  }
  return o;
}

// One solid per patch, in patch order (the patches must come in runs).
std::string to_stl_ascii(const TriangleSurface& s) {
  std::string o;
  int patch = 0;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.patch[t] != patch) {
      if (patch != 0) o += "endsolid\n";
      o += "solid side " + std::to_string(patch = s.patch[t]) + "\n";
    }
    o += "  facet normal 0 0 0\n    outer loop\n";
    for (uint32_t v : s.triangles[t]) o += "      vertex " + point_text(s.points[v]) + "\n";
    o += "    endloop\n  endfacet\n";
  }
  return o + "endsolid side\n";
}

template <class T>
void put(std::string& o, T value, bool big = false) {
  auto b = std::bit_cast<std::array<char, sizeof(T)>>(value);
  if (big == (std::endian::native == std::endian::little)) std::reverse(b.begin(), b.end());
  o.append(b.data(), b.size());
}

std::string to_stl_binary(const TriangleSurface& s, const std::string& header = "tessa test") {
  std::string o = header;
  o.resize(80, ' ');
  put<uint32_t>(o, uint32_t(s.triangles.size()));
  for (const auto& t : s.triangles) {
    for (int k = 0; k < 3; ++k) put<float>(o, 0.0f);
    for (uint32_t v : t) {
      for (int k = 0; k < 3; ++k) put<float>(o, float(s.points[v][k]));
    }
    put<uint16_t>(o, 0x1234);
  }
  return o;
}

// PLY with extra properties and an extra element that the reader must skip
// by their types: vertices x y z as double, a float normal and a uchar
// colour; faces with a uchar count and uint indices, then an int "patch";
// an "edge" element between them.
std::string to_ply(const TriangleSurface& s, const std::string& format) {
  std::string o = "ply\nformat " + format + " 1.0\ncomment made by a test\n";
  o += "element vertex " + std::to_string(s.points.size()) + "\n";
  o += "property double x\nproperty float nx\nproperty double y\nproperty double z\n";
  o += "property uchar red\n";
  o += "element edge 2\nproperty int vertex1\nproperty list ushort short junk\n";
  o += "element face " + std::to_string(s.triangles.size()) + "\n";
  o += "property list uchar uint vertex_indices\nproperty int patch\nproperty float quality\n";
  o += "end_header\n";
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  for (const Vec3& p : s.points) {
    if (ascii) {
      o += num(p.x) + " 0.5 " + num(p.y) + " " + num(p.z) + " 255\n";
    } else {
      put<double>(o, p.x, big);
      put<float>(o, 0.5f, big);
      put<double>(o, p.y, big);
      put<double>(o, p.z, big);
      put<uint8_t>(o, 255, big);
    }
  }
  for (int e = 0; e < 2; ++e) {
    if (ascii) {
      o += "7 3 -1 -2 -3\n";
    } else {
      put<int32_t>(o, 7, big);
      put<uint16_t>(o, 3, big);
      for (int k = 1; k <= 3; ++k) put<int16_t>(o, int16_t(-k), big);
    }
  }
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& f = s.triangles[t];
    if (ascii) {
      o += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
           " " + std::to_string(s.patch[t]) + " 1.5\n";
    } else {
      put<uint8_t>(o, 3, big);
      for (uint32_t v : f) put<uint32_t>(o, v, big);
      put<int32_t>(o, s.patch[t], big);
      put<float>(o, 1.5f, big);
    }
  }
  return o;
}

TEST(ReadOff, RoundTrip) {
  for (const TriangleSurface& s : {tetrahedron(), cube()}) {
    TriangleSurface one = s;
    one.patch.assign(s.patch.size(), 1);  // OFF has no patches
    expect_same(io::parse_off(to_off(s), "t.off"), one);
  }
}

TEST(ReadOff, ReadsWhatWriteOffWrites) {
  ScratchDir dir("io_surface_off");
  const Mesh m = cube_block_mesh();
  write_off(dir.file("block.off"), m);
  const TriangleSurface s = read_off(dir.file("block.off"));
  EXPECT_EQ(s.triangles.size(), 48u);  // the boundary only
  EXPECT_EQ(s.points.size(), 26u);     // every grid vertex but the middle one
  std::set<std::array<uint64_t, 3>> mesh_points, read_points;
  for (const Vec3& p : m.vertices) {
    mesh_points.insert(
        {std::bit_cast<uint64_t>(p.x), std::bit_cast<uint64_t>(p.y), std::bit_cast<uint64_t>(p.z)});
  }
  for (const Vec3& p : s.points) {
    read_points.insert(
        {std::bit_cast<uint64_t>(p.x), std::bit_cast<uint64_t>(p.y), std::bit_cast<uint64_t>(p.z)});
  }
  EXPECT_TRUE(std::includes(mesh_points.begin(), mesh_points.end(), read_points.begin(),
                            read_points.end()));
  for (int p : s.patch) EXPECT_EQ(p, 1);
}

TEST(ReadOff, FanTriangulatesPolygonsAndSkipsTheRestOfALine) {
  const TriangleSurface s = io::parse_off(
      "COFF # colours after each record\n5 2 0\n0 0 0 1 0 0 1\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n"
      "4 0 1 2 3 255 0 0\n3 0 1 4\n",
      "p.off");
  ASSERT_EQ(s.points.size(), 5u);
  const std::vector<std::array<uint32_t, 3>> want{{0, 1, 2}, {0, 2, 3}, {0, 1, 4}};
  EXPECT_EQ(s.triangles, want);
  EXPECT_EQ(s.patch, std::vector<int>(3, 1));
}

TEST(ReadStl, AsciiAndBinaryGiveTheSameSurface) {
  const TriangleSurface c = cube();
  const TriangleSurface ascii = io::parse_stl(to_stl_ascii(c), "a.stl");
  const TriangleSurface binary = io::parse_stl(to_stl_binary(c), "b.stl");
  // Each solid is a patch: the ASCII file has the cube's.
  EXPECT_EQ(geometry(ascii), geometry(c));
  EXPECT_EQ(ascii.points.size(), 8u);
  // Binary: the same points in the same order, patch 1.
  EXPECT_EQ(binary.points, ascii.points);
  EXPECT_EQ(binary.triangles, ascii.triangles);
  EXPECT_EQ(binary.patch, std::vector<int>(12, 1));
}

TEST(ReadStl, MergesBitwiseEqualCornersOnly) {
  // -0 and 0 are one point; 1e-300 and 0, or 0.1 and 0.1000000000000000055
  // (the next double up), are not.
  const std::string text =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex -0 0 -0.0\nvertex 1e-300 0 0\n"
      "vertex 1 0 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0.1 0 0\n"
      "vertex 0.10000000000000002 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
  const TriangleSurface s = io::parse_stl(text, "m.stl");
  ASSERT_EQ(s.points.size(), 6u);
  const std::vector<std::array<uint32_t, 3>> want{{0, 1, 2}, {0, 3, 1}, {4, 5, 2}};
  EXPECT_EQ(s.triangles, want);
  EXPECT_FALSE(std::signbit(s.points[0].x));
}

TEST(ReadStl, BinaryWhoseHeaderSaysSolid) {
  // Many exporters start the binary header with "solid": the size decides.
  const TriangleSurface c = cube();
  const TriangleSurface s = io::parse_stl(to_stl_binary(c, "solid cube"), "b.stl");
  EXPECT_EQ(s.triangles.size(), 12u);
  EXPECT_EQ(s.points.size(), 8u);
}

TEST(ReadStl, EachSolidIsAPatch) {
  const TriangleSurface c = cube();
  const TriangleSurface s = io::parse_stl(to_stl_ascii(c), "a.stl");
  EXPECT_EQ(s.patch, c.patch);
}

TEST(ReadObj, RoundTripWithGroups) {
  expect_same(io::parse_obj(to_obj(cube()), "c.obj"), cube());
  expect_same(io::parse_obj(to_obj(tetrahedron()), "t.obj"), tetrahedron());
  expect_same(io::parse_obj(to_obj(cube(), "usemtl"), "c.obj"), cube());
}

TEST(ReadObj, IndexFormsAndNegativeIndices) {
  const TriangleSurface s = io::parse_obj(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1 2/1/1 3//1\n"
      "v 0 0 1 1.0\nf -4 -3 -1\nf -1/1/1 -2 -3 -4\n  # comment\n\n",
      "i.obj");
  ASSERT_EQ(s.points.size(), 4u);
  const std::vector<std::array<uint32_t, 3>> want{{0, 1, 2}, {0, 1, 3}, {3, 2, 1}, {3, 1, 0}};
  EXPECT_EQ(s.triangles, want);
  EXPECT_EQ(s.patch, std::vector<int>(4, 1));
}

TEST(ReadObj, PatchesInOrderOfFirstUse) {
  // Faces before any g are a group of their own; a group with no face takes
  // no number; a group met again keeps its number.
  const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const TriangleSurface s = io::parse_obj(
      verts + "f 1 2 3\ng empty\ng b c\nf 1 2 4\ng a\nf 1 3 4\ng b c\nf 2 3 4\n", "g.obj");
  EXPECT_EQ(s.patch, (std::vector<int>{1, 2, 3, 2}));
}

TEST(ReadObj, TheStatementNamingMorePatchesWins) {
  const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  // One group, two materials: the materials.
  EXPECT_EQ(
      io::parse_obj(verts + "g all\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 2 4\n", "a.obj").patch,
      (std::vector<int>{1, 2}));
  // Two groups, one material: the groups; a tie: the groups too.
  EXPECT_EQ(io::parse_obj(verts + "usemtl red\ng a\nf 1 2 3\ng b\nf 1 2 4\n", "b.obj").patch,
            (std::vector<int>{1, 2}));
  EXPECT_EQ(
      io::parse_obj(verts + "g a\nusemtl x\nf 1 2 3\nusemtl y\nf 1 2 4\ng b\nf 1 3 4\n", "c.obj")
          .patch,
      (std::vector<int>{1, 1, 2}));
}

TEST(ReadObj, FanTriangulatesPolygons) {
  const TriangleSurface s =
      io::parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf 1 2 3 5 4\n", "p.obj");
  const std::vector<std::array<uint32_t, 3>> want{{0, 1, 2}, {0, 2, 4}, {0, 4, 3}};
  EXPECT_EQ(s.triangles, want);
}

TEST(ReadPly, AllThreeEncodingsGiveTheSameSurface) {
  for (const TriangleSurface& s : {tetrahedron(), cube()}) {
    for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
      SCOPED_TRACE(format);
      expect_same(io::parse_ply(to_ply(s, format), "s.ply"), s);
    }
  }
}

TEST(ReadPly, PatchPropertyNamesAndValues) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\n";
  const std::string verts = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  // "label", values <= 0 becoming 1.
  EXPECT_EQ(io::parse_ply(head +
                              "element face 3\nproperty list uchar int vertex_indices\n"
                              "property short label\nend_header\n" +
                              verts + "3 0 1 2 0\n3 0 1 3 -5\n3 0 2 3 7\n",
                          "l.ply")
                .patch,
            (std::vector<int>{1, 1, 7}));
  // "patch" preferred to "region" wherever they are; a float "patch" is no patch.
  EXPECT_EQ(io::parse_ply(head +
                              "element face 1\nproperty uchar region\nproperty float patch\n"
                              "property list uchar int vertex_indices\nproperty int patch\n"
                              "end_header\n" +
                              verts + "4 2.5 3 0 1 2 9\n",
                          "p.ply")
                .patch,
            (std::vector<int>{9}));
  // No such property: patch 1; quads fan-triangulated.
  const TriangleSurface q =
      io::parse_ply(head + "element face 1\nproperty list uint8 uint16 vertex_index\nend_header\n" +
                        verts + "4 0 1 2 3\n",
                    "q.ply");
  EXPECT_EQ(q.triangles, (std::vector<std::array<uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(q.patch, (std::vector<int>{1, 1}));
}

TEST(ReadPly, FacesBeforeVertices) {
  const TriangleSurface s = io::parse_ply(
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
      "3 2 1 0\n0 0 0\n1 0 0\n0 1 0\n",
      "f.ply");
  EXPECT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.triangles, (std::vector<std::array<uint32_t, 3>>{{2, 1, 0}}));
}

TEST(ReadSurface, DispatchesOnTheExtension) {
  ScratchDir dir("io_surface_dispatch");
  const TriangleSurface c = cube();
  write_bytes(dir.file("c.OFF"), to_off(c));
  write_bytes(dir.file("c.Stl"), to_stl_binary(c));
  write_bytes(dir.file("c.obj"), to_obj(c));
  write_bytes(dir.file("c.PLY"), to_ply(c, "binary_little_endian"));
  EXPECT_EQ(read_surface(dir.file("c.OFF")).triangles, c.triangles);
  EXPECT_EQ(geometry(read_surface(dir.file("c.Stl"))).size(), 12u);
  expect_same(read_surface(dir.file("c.obj")), c);
  expect_same(read_surface(dir.file("c.PLY")), c);
  const std::string missing = dir.file("none.ply");
  EXPECT_EQ(error_of([&] { read_surface(missing); }),
            "cannot read '" + missing + "': cannot open (No such file or directory)");
  EXPECT_EQ(error_of([&] { read_surface(dir.file("c.vtk")); }),
            "cannot read '" + dir.file("c.vtk") +
                "': unknown file extension '.vtk' (expected .off, .stl, .obj or .ply)");
  EXPECT_EQ(error_of([] { read_surface("/tmp.d/surface"); }),
            "cannot read '/tmp.d/surface': no file extension (expected .off, .stl, .obj or .ply)");
}

}  // namespace
}  // namespace tessa::test
