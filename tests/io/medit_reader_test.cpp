// The medit reader: meshes written by write_medit come back exactly (hand-made
// and from make_mesh), the free-format syntax other tools write is accepted,
// labels and orientations are recovered, and every malformed file gets an
// InputError naming the path and the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "io/medit_reader.hpp"
#include "io/output.hpp"
#include "process.hpp"
#include "tessa/tessa.hpp"
#include "test_mesh.hpp"

namespace tessa::test {
namespace {

void write_text(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr) << path;
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

// Reads `text` as a .mesh file.
Mesh read_text_mesh(const std::string& text, const std::string& name = "in.mesh") {
  ScratchDir dir("io_medit_text");
  const std::string path = dir.file(name);
  write_text(path, text);
  return read_medit(path);
}

double volume6(const Mesh& m, const std::array<uint32_t, 4>& t) {
  return det3(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]],
              m.vertices[t[3]] - m.vertices[t[0]]);
}

void expect_positive(const Mesh& m) {
  for (size_t t = 0; t < m.tetrahedra.size(); ++t)
    EXPECT_GT(volume6(m, m.tetrahedra[t]), 0) << "tetrahedron " << t;
  EXPECT_EQ(quality(m).inverted_tetrahedra, 0u);
}

// Tetrahedra as a set: vertices sorted, with the subdomain.
std::set<std::pair<std::array<uint32_t, 4>, int32_t>> tet_set(const Mesh& m) {
  std::set<std::pair<std::array<uint32_t, 4>, int32_t>> s;
  for (size_t t = 0; t < m.tetrahedra.size(); ++t) {
    auto q = m.tetrahedra[t];
    std::sort(q.begin(), q.end());
    s.insert({q, m.tetrahedron_subdomain[t]});
  }
  return s;
}

// Triangles as a set, each turned the way make_mesh gives them (larger side
// first) and rotated to start at its smallest vertex: vertices, patch, sides.
using TriangleKey = std::tuple<std::array<uint32_t, 3>, int32_t, std::array<int32_t, 2>>;
std::set<TriangleKey> triangle_set(const Mesh& m) {
  std::set<TriangleKey> s;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    auto f = m.triangles[i];
    auto sides = m.triangle_sides[i];
    if (sides[0] < sides[1]) {
      std::swap(f[1], f[2]);
      std::swap(sides[0], sides[1]);
    }
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    s.insert({f, m.triangle_patch[i], sides});
  }
  return s;
}

void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one mentioning '" << needles.front() << "')";
  } catch (const InputError& e) {
    for (const std::string& needle : needles)
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// The error of reading `text`: names the file, the line and `what`.
void expect_bad_file(const std::string& text, int line, const std::string& what) {
  ScratchDir dir("io_medit_bad");
  const std::string path = dir.file("bad.mesh");
  write_text(path, text);
  expect_input_error([&] { read_medit(path); }, {path, "line " + std::to_string(line) + ":", what});
}

TEST(ReadMedit, CurvesAndCornersRoundTrip) {
  ScratchDir dir("io_medit_curves");
  const std::string path = dir.file("curves.mesh");
  const Mesh m = cube_block_curves_mesh();
  write_medit(path, m);
  const Mesh r = read_medit(path);
  EXPECT_EQ(r.edges, m.edges);  // in order, each as it was turned
  EXPECT_EQ(r.edge_curve, m.edge_curve);
  EXPECT_EQ(r.vertex_dimension, m.vertex_dimension);
  EXPECT_EQ(r.vertex_index, m.vertex_index);
  EXPECT_EQ(tet_set(r), tet_set(m));
  EXPECT_EQ(triangle_set(r), triangle_set(m));  // sides found around corner and curve vertices
}

TEST(ReadMedit, HandMadeMeshRoundTrips) {
  ScratchDir dir("io_medit_cube");
  const std::string path = dir.file("cube.mesh");
  const Mesh m = cube_block_mesh();
  write_medit(path, m);
  const Mesh r = read_medit(path);
  ASSERT_EQ(r.vertices.size(), m.vertices.size());
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    EXPECT_EQ(r.vertices[v], m.vertices[v]) << v;  // bit-identical
    EXPECT_EQ(r.vertex_weight[v], 0);
    EXPECT_EQ(r.vertex_index[v], m.vertex_index[v]) << v;
  }
  EXPECT_EQ(tet_set(r), tet_set(m));
  expect_positive(r);
  EXPECT_EQ(triangle_set(r), triangle_set(m));
  // Boundary triangles come back facing out, the reversed ones included.
  for (size_t i = 0; i < r.triangles.size(); ++i) {
    EXPECT_GT(r.triangle_sides[i][0], 0) << i;
    EXPECT_GT(r.triangle_sides[i][0], r.triangle_sides[i][1]) << i;
  }
  // Every vertex is on a triangle (the middle one on the interface); the
  // eight box corners (dimension 0) are listed in Corners and stay corners.
  for (size_t v = 0; v < m.vertices.size(); ++v)
    EXPECT_EQ(r.vertex_dimension[v], m.vertex_dimension[v] == 0 ? 0 : 2) << v;
  EXPECT_TRUE(r.edges.empty());
  EXPECT_EQ(r.stop_reason, StopReason::done);
  EXPECT_TRUE(r.optimization.empty());
}

// make_mesh's own output: everything the file holds comes back as it was.
void expect_make_mesh_round_trip(const Domain& domain, const std::string& tag) {
  MeshCriteria c;
  c.facet.angle = 30;
  c.facet.size = 0.3;
  c.facet.distance = 0.03;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = 0.3;
  MeshOptions o;
  o.optimize = OptimizeOptions::none();
  const Mesh m = make_mesh(domain, c, o);
  ASSERT_GT(m.tetrahedra.size(), 100u);

  ScratchDir dir("io_medit_" + tag);
  const std::string path = dir.file(tag + ".mesh");
  write_medit(path, m);
  const Mesh r = read_medit(path);
  ASSERT_EQ(r.vertices.size(), m.vertices.size());
  size_t mismatched = 0;
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    mismatched += !(r.vertices[v] == m.vertices[v]);
    EXPECT_EQ(r.vertex_dimension[v], m.vertex_dimension[v]) << v;
    EXPECT_EQ(r.vertex_index[v], m.vertex_index[v]) << v;
  }
  EXPECT_EQ(mismatched, 0u);
  EXPECT_EQ(tet_set(r), tet_set(m));
  expect_positive(r);
  // make_mesh already gives triangles the reader's way: same arrays.
  EXPECT_EQ(r.triangles, m.triangles);
  EXPECT_EQ(r.triangle_patch, m.triangle_patch);
  EXPECT_EQ(r.triangle_sides, m.triangle_sides);
}

TEST(ReadMedit, SphereFromMakeMeshRoundTrips) {
  const auto domain =
      make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 2});
  expect_make_mesh_round_trip(*domain, "sphere");
}

TEST(ReadMedit, TwoSubdomainsFromMakeMeshRoundTrip) {
  // A ball inside a ball: an interface between subdomains 1 and 2.
  const auto domain = make_multi_domain(
      {[](const Vec3& p) { return dot(p, p) - 1; }, [](const Vec3& p) { return dot(p, p) - 0.3; }},
      {{0, 0, 0}, 2});
  expect_make_mesh_round_trip(*domain, "nested");
}

// One tetrahedron and its four faces, as text.
const char* const kOneTet =
    "MeshVersionFormatted 2\nDimension 3\n"
    "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";

TEST(ReadMedit, NegativeTetrahedronComesBackPositive) {
  const Mesh m = read_text_mesh(std::string(kOneTet) + "Tetrahedra\n1\n1 3 2 4 5\nEnd\n");
  ASSERT_EQ(m.tetrahedra.size(), 1u);
  EXPECT_GT(volume6(m, m.tetrahedra[0]), 0);
  auto q = m.tetrahedra[0];
  std::sort(q.begin(), q.end());
  EXPECT_EQ(q, (std::array<uint32_t, 4>{0, 1, 2, 3}));
  EXPECT_EQ(m.tetrahedron_subdomain[0], 5);
  // No triangle: every vertex is a volume vertex of the tetrahedron's subdomain.
  EXPECT_EQ(m.vertex_dimension, (std::vector<int8_t>{3, 3, 3, 3}));
  EXPECT_EQ(m.vertex_index, (std::vector<int32_t>{5, 5, 5, 5}));
  EXPECT_EQ(m.vertex_weight, (std::vector<double>{0, 0, 0, 0}));
}

TEST(ReadMedit, FlatTetrahedronIsKeptAsItIs) {
  const Mesh m = read_text_mesh(
      "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n1 1 0 0\n"
      "Tetrahedra\n1\n1 2 3 4 1\nEnd\n");
  EXPECT_EQ(m.tetrahedra[0], (std::array<uint32_t, 4>{0, 1, 2, 3}));
  EXPECT_EQ(quality(m).flat_tetrahedra, 1u);
}

TEST(ReadMedit, TriangleSidesFromTheTetrahedra) {
  // Faces of the unit corner tetrahedron (subdomain 2): x = 0 given facing in
  // (the reader turns it out), z = 0 facing out, and a triangle of no
  // tetrahedron.
  const Mesh m = read_text_mesh(std::string(kOneTet) +
                                "Vertices 1\n5 5 5 7\n"  // a second section adds to the first
                                "Triangles\n3\n1 3 4 8\n1 3 2 9\n2 3 5 10\n"
                                "Tetrahedra\n1\n1 2 3 4 2\nEnd\n");
  ASSERT_EQ(m.vertices.size(), 5u);
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.triangle_patch, (std::vector<int32_t>{8, 9, 10}));
  EXPECT_EQ(m.triangles[0], (std::array<uint32_t, 3>{0, 3, 2}));  // turned
  EXPECT_EQ(m.triangles[1], (std::array<uint32_t, 3>{0, 2, 1}));  // as it was
  EXPECT_EQ(m.triangles[2], (std::array<uint32_t, 3>{1, 2, 4}));
  EXPECT_EQ(m.triangle_sides[0], (std::array<int32_t, 2>{2, 0}));
  EXPECT_EQ(m.triangle_sides[1], (std::array<int32_t, 2>{2, 0}));
  EXPECT_EQ(m.triangle_sides[2], (std::array<int32_t, 2>{0, 0}));
  // The outward normal of triangle 0 points to -x.
  const Vec3 n = cross(m.vertices[m.triangles[0][1]] - m.vertices[m.triangles[0][0]],
                       m.vertices[m.triangles[0][2]] - m.vertices[m.triangles[0][0]]);
  EXPECT_LT(n.x, 0);
  // Vertices of triangles: dimension 2, their reference as index.
  EXPECT_EQ(m.vertex_dimension, (std::vector<int8_t>{2, 2, 2, 2, 2}));
  EXPECT_EQ(m.vertex_index, (std::vector<int32_t>{0, 0, 0, 0, 7}));
}

TEST(ReadMedit, InterfaceTriangleSeenFromTheLargerLabel) {
  // Two tetrahedra on either side of z = 0, subdomains 3 (below) and 4
  // (above); references <= 0 become subdomain 1.
  const std::string head =
      "MeshVersionFormatted 2\nDimension 3\nVertices\n6\n"
      "0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 -1 0\n2 2 2 0\n";
  for (const char* triangle : {"1 2 3 5", "1 3 2 5"}) {
    const Mesh m = read_text_mesh(head + "Triangles 1 " + triangle +
                                  "\nTetrahedra 3\n1 2 3 4 4\n1 2 3 5 3\n2 3 4 6 0\nEnd\n");
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_EQ(m.triangle_sides[0], (std::array<int32_t, 2>{4, 3})) << triangle;
    // The normal points from 4 (above) to 3 (below).
    const auto& f = m.triangles[0];
    EXPECT_LT(cross(m.vertices[f[1]] - m.vertices[f[0]], m.vertices[f[2]] - m.vertices[f[0]]).z, 0)
        << triangle;
    EXPECT_EQ(m.tetrahedron_subdomain, (std::vector<int32_t>{4, 3, 1}));
    expect_positive(m);
  }
}

// A triangle given more than once: every copy gets the sides of the first,
// turned like it; one with a repeated vertex has no side.
TEST(ReadMedit, RepeatedTrianglesShareTheirSides) {
  const Mesh m = read_text_mesh(
      "MeshVersionFormatted 2\nDimension 3\nVertices\n6\n"
      "0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 -1 0\n2 2 2 0\n"
      "Triangles 5\n1 2 3 5\n1 3 2 6\n2 1 3 7\n1 1 2 8\n1 2 1 9\n"
      "Tetrahedra 2\n1 2 3 4 4\n1 2 3 5 3\nEnd\n");
  ASSERT_EQ(m.triangles.size(), 5u);
  EXPECT_EQ(m.triangle_patch, (std::vector<int32_t>{5, 6, 7, 8, 9}));
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(m.triangle_sides[i], (std::array<int32_t, 2>{4, 3})) << i;
    const auto& f = m.triangles[i];
    EXPECT_LT(cross(m.vertices[f[1]] - m.vertices[f[0]], m.vertices[f[2]] - m.vertices[f[0]]).z, 0)
        << i;
  }
  EXPECT_EQ(m.triangle_sides[3], (std::array<int32_t, 2>{0, 0}));
  EXPECT_EQ(m.triangle_sides[4], (std::array<int32_t, 2>{0, 0}));
}

// Found beside the fuzzer (its inputs are too small to show it): the copies
// of a triangle were chained, and every new copy and every tetrahedron face
// walked the chain, so reading was quadratic in the copies (40000 copies of
// one triangle took 46 s under ASan). Now a group of copies is looked up
// once: 200000 copies of a triangle and of a tetrahedron take well under a
// second. The test checks the result at that size; it asserts no time (tests
// never do), the size only makes a quadratic reader conspicuous.
TEST(ReadMedit, ManyCopiesOfATriangle) {
  std::string text = std::string(kOneTet) + "Triangles 200000\n";
  for (int i = 0; i < 200000; ++i) text += i % 2 ? "1 2 3 1\n" : "1 3 2 1\n";
  text += "Tetrahedra 200000\n";
  for (int i = 0; i < 200000; ++i) text += "1 2 3 4 2\n";
  const Mesh m = io::parse_medit(text, "copies.mesh");
  ASSERT_EQ(m.triangles.size(), 200000u);
  EXPECT_EQ(m.triangle_sides[0], (std::array<int32_t, 2>{2, 0}));
  EXPECT_EQ(m.triangle_sides[199999], (std::array<int32_t, 2>{2, 0}));
  EXPECT_EQ(m.triangles[0], m.triangles[199999]);  // both turned to face out
}

// Found beside the fuzzer too: every section reserved room for just its own
// records, so a file of many small sections copied the arrays at each one
// (100000 one-corner sections took 40 s under ASan; the file below 67 s in
// a release build, 0.35 s now). Room now grows twofold.
TEST(ReadMedit, ManySmallSections) {
  std::string text = kOneTet;
  for (int i = 0; i < 100000; ++i) {
    text +=
        "Vertices 1 0 0 2 0\nEdges 1 1 2 0\nTriangles 1 1 2 3 0\nTetrahedra 1 1 2 3 4 1\n"
        "Corners 1 1\n";
  }
  const Mesh m = io::parse_medit(text, "sections.mesh");
  EXPECT_EQ(m.vertices.size(), 100004u);
  EXPECT_EQ(m.edges.size(), 100000u);
  EXPECT_EQ(m.triangles.size(), 100000u);
  EXPECT_EQ(m.tetrahedra.size(), 100000u);
}

TEST(ReadMedit, VertexDimensionFromTheLowestFeature) {
  // Vertex 1 a corner on edges, 2 on edges of curves 6 and 3 and on the
  // triangle, 3 on curve 3 and the triangle, 4 on curve 8 only, 5 on the
  // triangle only, 6 in the volume.
  const Mesh m = read_text_mesh(
      "MeshVersionFormatted 2\nDimension 3\nVertices\n6\n"
      "0 0 0 11\n1 0 0 12\n0 1 0 13\n0 0 1 14\n1 1 0 15\n1 1 1 0\n"
      "Edges\n4\n1 2 6\n3 2 3\n3 4 8\n1 4 8\n"
      "Triangles\n2\n1 3 2 9\n2 3 5 9\n"
      "Tetrahedra\n2\n1 2 3 4 4\n2 5 3 6 2\n"
      "Corners\n1\n1\nEnd\n");
  EXPECT_EQ(m.vertex_dimension, (std::vector<int8_t>{0, 1, 1, 1, 2, 3}));
  EXPECT_EQ(m.vertex_index, (std::vector<int32_t>{11, 3, 3, 8, 15, 2}));
  EXPECT_EQ(m.edges, (std::vector<std::array<uint32_t, 2>>{{0, 1}, {2, 1}, {2, 3}, {0, 3}}));
  EXPECT_EQ(m.edge_curve, (std::vector<int32_t>{6, 3, 8, 8}));
  // The triangle on the face of the first tetrahedron still finds it, its
  // vertices being on curves and a corner.
  EXPECT_EQ(m.triangle_sides[0], (std::array<int32_t, 2>{4, 0}));
}

TEST(ReadMedit, EdgesWithoutCornersMakeCurveVertices) {
  // Another tool's file: boundary edges with reference 0, no Corners. Only
  // the edge vertices differ from a file without the Edges section.
  const std::string head = std::string(kOneTet) + "Triangles\n2\n1 3 2 4\n1 2 4 5\n";
  const std::string tail = "Tetrahedra\n1\n1 2 3 4 1\nEnd\n";
  const Mesh plain = read_text_mesh(head + tail);
  const Mesh m = read_text_mesh(head + "Edges 2\n1 2 0\n2 3 0\n" + tail);
  EXPECT_EQ(plain.vertex_dimension, (std::vector<int8_t>{2, 2, 2, 2}));
  EXPECT_EQ(m.vertex_dimension, (std::vector<int8_t>{1, 1, 1, 2}));
  EXPECT_EQ(m.vertex_index, plain.vertex_index);  // references 0, curves 0
  EXPECT_EQ(m.edge_curve, (std::vector<int32_t>{0, 0}));
  EXPECT_EQ(m.triangles, plain.triangles);
  EXPECT_EQ(m.triangle_sides, plain.triangle_sides);
  EXPECT_EQ(m.tetrahedra, plain.tetrahedra);
}

TEST(ReadMedit, FreeFormatSyntax) {
  // Keywords in any case, comments, tokens spread over lines, CR LF, signs
  // and exponents, Dimension's value on the next line, sections Tessa does
  // not use, no End.
  const Mesh m = read_text_mesh(
      "# written by some other tool\r\n"
      "meshversionformatted\r\n  1 # single precision\r\n"
      "DIMENSION\n\n3\n"
      "vertices # four of them\n4\n"
      "0.0 0 0e0 1\n+1 0 0 2   0 1.0E+0\n 0 0 \n0 -0 1e-0 1\n"
      "Corners 1 1\n"
      "RequiredVertices 2 1 2\n"
      "Edges 2\n1 2 1\n2 3\n1\nRidges 1 1 RequiredEdges 1 2\n"
      "Normals 1 0.5 -0.5 1e-3\nNormalAtVertices 1 1 1\n"
      "Tangents 1 1 0 0 TangentAtVertices 1 2 1\n"
      "Quadrilaterals 1 1 2 3 4 0\nHexahedra 0\n"
      "triangles 1 1 2 3 6\n"
      "TetraHedra\t1\t1 2 3 4\t-2");
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.vertices[1], (Vec3{1, 0, 0}));
  EXPECT_EQ(m.vertices[2], (Vec3{0, 1, 0}));
  EXPECT_EQ(m.vertices[3], (Vec3{0, -0.0, 1}));
  // Vertex 1 a corner (its reference), 2 and 3 on curve 1 (the edges'
  // reference), 4 in the volume (its reference).
  EXPECT_EQ(m.vertex_dimension, (std::vector<int8_t>{0, 1, 1, 3}));
  EXPECT_EQ(m.vertex_index, (std::vector<int32_t>{1, 1, 1, 1}));
  EXPECT_EQ(m.edges, (std::vector<std::array<uint32_t, 2>>{{0, 1}, {1, 2}}));
  EXPECT_EQ(m.edge_curve, (std::vector<int32_t>{1, 1}));
  ASSERT_EQ(m.tetrahedra.size(), 1u);
  EXPECT_EQ(m.tetrahedron_subdomain[0], 1);  // reference -2
  EXPECT_EQ(m.triangle_patch, (std::vector<int32_t>{6}));
}

TEST(ReadMedit, MeshWithoutElements) {
  const Mesh m = read_text_mesh("MeshVersionFormatted 2 Dimension 3 Vertices 0 End");
  EXPECT_TRUE(m.vertices.empty());
  EXPECT_TRUE(m.tetrahedra.empty());
}

TEST(ReadMedit, TextAfterEndIsIgnored) {
  const Mesh m = read_text_mesh(std::string(kOneTet) + "End\nwhatever follows\n");
  EXPECT_EQ(m.vertices.size(), 4u);
}

TEST(ReadMedit, MissingFileNamesThePath) {
  expect_input_error([] { read_medit("/nonexistent/dir/x.mesh"); },
                     {"/nonexistent/dir/x.mesh", "cannot open"});
  ScratchDir dir("io_medit_dir");
  expect_input_error([&] { read_medit(dir.file("")); }, {"read failed"});
}

TEST(ReadMedit, MalformedFilesNameTheLine) {
  expect_bad_file("", 1, "not a medit file");
  expect_bad_file("solid x\nfacet normal 0 0 1\n", 1, "not a medit file (expected");
  expect_bad_file("# comment\n\nMeshVersionFormatted 7\n", 3, "unsupported MeshVersionFormatted");
  expect_bad_file("MeshVersionFormatted 2\nDimension\n2\n", 3, "Dimension 2");
  expect_bad_file("MeshVersionFormatted 2\nDimension 4\n", 2, "bad Dimension 4");
  expect_bad_file("MeshVersionFormatted 2\n" + std::string(100, 'x'), 2,
                  "unknown keyword '" + std::string(40, 'x') + "...'");
  expect_bad_file(std::string(kOneTet) + "\nSolids 3\n", 10, "unknown keyword 'Solids'");
  // Truncated sections: at the end of the file, and where the next keyword
  // comes early.
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 1\n1 0", 6,
                  "truncated: the file ends in Vertices record 2 of 3");
  expect_bad_file(std::string(kOneTet) + "Tetrahedra 2\n1 2 3 4 1\nEnd\n", 11,
                  "truncated: 'End' in Tetrahedra record 2 of 2");
  expect_bad_file(std::string(kOneTet) + "Edges 2\n1 2 0\n", 10,
                  "truncated: the file ends in Edges record 2 of 2");
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices\n", 3,
                  "the file ends in Vertices count");
  // Bad numbers.
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0,5 0 1\n", 5,
                  "bad number '0,5' in Vertices record 1 of 1");
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices\n-1\n", 4,
                  "bad number '-1' in Vertices count");
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 0 1.5\n", 5,
                  "bad number '1.5'");
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 1e999 1\n", 5,
                  "number out of range '1e999'");
  expect_bad_file(std::string(kOneTet) + "Triangles 1\n1 2 99999999999 1\n", 10,
                  "vertex index 99999999999 out of range 1..4");
  // Non-finite coordinates.
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 1\n0 nan 0 1\n", 6,
                  "vertex 2 has a non-finite coordinate");
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n-inf 0 0 1\n", 5,
                  "vertex 1 has a non-finite coordinate");
  // Indices out of range, and elements before their vertices.
  expect_bad_file(std::string(kOneTet) + "Triangles\n2\n1 2 3 1\n\n1 0 3 1\n", 13,
                  "triangle 2: vertex index 0 out of range 1..4");
  expect_bad_file(std::string(kOneTet) + "Tetrahedra\n1\n1 2 3 5 1\n", 11,
                  "tetrahedron 1: vertex index 5 out of range 1..4");
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nTriangles\n1\n1 2 3 1\n", 5,
                  "vertex index 1 out of range 1..0");
  // A tetrahedron with a repeated vertex.
  expect_bad_file(std::string(kOneTet) + "Tetrahedra\n2\n1 2 3 4 1\n1 2 2 4 1\n", 12,
                  "tetrahedron 2 has a repeated vertex (1 2 2 4)");
}

TEST(ReadMedit, MalformedEdgesAndCornersNameTheLine) {
  const std::string v = kOneTet;  // eight lines, four vertices
  expect_bad_file(v + "Edges\n2\n1 2 1\n4 5 1\n", 12, "edge 2: vertex index 5 out of range 1..4");
  expect_bad_file(v + "Edges\n1\n0 2 1\n", 11, "edge 1: vertex index 0 out of range 1..4");
  expect_bad_file(v + "Edges\n2\n1 2 1\n3 3 1\n", 12, "edge 2 has a repeated vertex (3 3)");
  expect_bad_file(v + "Edges\n2\n1 2 1\nTriangles 1 1 2 3 1\n", 12,
                  "truncated: 'Triangles' in Edges record 2 of 2");
  expect_bad_file(v + "Edges\n1\n1 2\n", 11, "truncated: the file ends in Edges record 1 of 1");
  expect_bad_file(v + "Edges\n1\n1 2 x\n", 11, "truncated: 'x' in Edges record 1 of 1");
  expect_bad_file(v + "Edges\n1\n1 2 0.5\n", 11, "bad number '0.5' in Edges record 1 of 1");
  expect_bad_file(v + "Edges\n-1\n", 10, "bad number '-1' in Edges count");
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nEdges\n1\n1 2 1\n", 5,
                  "edge 1: vertex index 1 out of range 1..0");
  expect_bad_file(v + "Corners\n3\n1\n4\n\n5\n", 14, "corner 3: vertex index 5 out of range 1..4");
  expect_bad_file(v + "Corners\n1\n-2\n", 11, "corner 1: vertex index -2 out of range 1..4");
  expect_bad_file(v + "Corners\n3\n1\n2\n", 12,
                  "truncated: the file ends in Corners record 3 of 3");
  expect_bad_file(v + "Corners\n2\n1\nEnd\n", 12, "truncated: 'End' in Corners record 2 of 2");
  expect_bad_file(v + "Corners\n1\n1.5\n", 11, "bad number '1.5' in Corners record 1 of 1");
  expect_bad_file(v + "Corners\n", 9, "truncated: the file ends in Corners count");
  // Corners before the vertices they name.
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nCorners 1 1\nVertices 1 0 0 0 1\n", 3,
                  "corner 1: vertex index 1 out of range 1..0");
}

// A fuzzer finding: tokens were quoted byte for byte, so a binary file (a
// .meshb) gave a message cut at its first NUL and others carried raw control
// bytes. Bytes outside printable ASCII are now quoted as \xNN.
TEST(ReadMedit, MessagesQuoteBinaryBytesAsEscapes) {
  using namespace std::string_literals;
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVert\0ices 0\n"s, 3,
                  "unknown keyword 'Vert\\x00ices'");
  expect_bad_file("\x01\0\0\0\x02\0\0\0"s, 1, "found '\\x01\\x00\\x00\\x00\\x02\\x00\\x00\\x00')");
  expect_bad_file("MeshVersionFormatted 2\nDimension 3\nVertices 1\n0 \x1b[1m0 0 1\n", 4,
                  "bad number '\\x1b[1m0' in Vertices record 1 of 1");
  const std::string message = [] {
    try {
      io::parse_medit("Mesh\xc3\xa9\x7f\t", "x.mesh");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_EQ(
      message,
      "cannot read 'x.mesh': line 1: not a medit file (expected 'MeshVersionFormatted', found "
      "'Mesh\\xc3\\xa9\\x7f')");
}

// Random damage to a valid file (bytes changed, removed, duplicated, cut
// off): every read either succeeds with a consistent mesh or throws
// InputError; nothing else (a crash, another exception) is allowed. Run it
// under the sanitizers (TESSA_SANITIZE) to catch out-of-bounds reads.
// Counts the reads that succeed and those that throw.
void damage_and_read(const Mesh& mesh, int trials, size_t& read_ok, size_t& input_errors) {
  ScratchDir dir("io_medit_fuzz");
  const std::string original_path = dir.file("cube.mesh");
  write_medit(original_path, mesh);
  const std::string original = read_text(original_path);
  const std::string path = dir.file("damaged.mesh");
  const char alphabet[] = "0123456789 \n\t#-+.eEVTa";
  std::mt19937 rng(7);
  for (int trial = 0; trial < trials; ++trial) {
    std::string text = original;
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0:
          text[at] = alphabet[rng() % (sizeof alphabet - 1)];
          break;
        case 1:
          text.erase(at, 1 + rng() % 8);
          break;
        case 2:
          text.insert(at, text.substr(rng() % text.size(), 1 + rng() % 16));
          break;
        default:
          text.resize(at);
      }
    }
    write_text(path, text);
    try {
      const Mesh m = read_medit(path);
      ++read_ok;
      ASSERT_NO_THROW(io::check_mesh(m, "damaged")) << text;
      ASSERT_EQ(m.vertex_dimension.size(), m.vertices.size());
      ASSERT_EQ(m.vertex_weight.size(), m.vertices.size());
    } catch (const InputError& e) {
      ++input_errors;
      ASSERT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(ReadMedit, DamagedFilesGiveInputErrors) {
  size_t read_ok = 0, input_errors = 0;
  damage_and_read(cube_block_mesh(), 1500, read_ok, input_errors);
  // Both outcomes are exercised.
  EXPECT_GT(read_ok, 50u);
  EXPECT_GT(input_errors, 500u);
}

// The same with Edges and Corners sections to damage.
TEST(ReadMedit, DamagedCurvesFilesGiveInputErrors) {
  size_t read_ok = 0, input_errors = 0;
  damage_and_read(cube_block_curves_mesh(), 1000, read_ok, input_errors);
  EXPECT_GT(read_ok, 30u);
  EXPECT_GT(input_errors, 300u);
}

}  // namespace
}  // namespace tessa::test
