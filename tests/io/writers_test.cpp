// Writers: every format written from a hand-made mesh and read back by
// independent readers (meshio under Debian's Python, meshcheck.py, gmsh when
// installed), plus the errors for bad paths and inconsistent meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "json_value.hpp"
#include "process.hpp"
#include "tessa/error.hpp"
#include "tessa/io.hpp"
#include "test_mesh.hpp"

namespace tessa::test {
namespace {

const char* const kFormats[] = {"mesh", "vtu", "msh", "off"};

template <size_t N>
using Labeled = std::vector<std::pair<std::array<int64_t, N>, int64_t>>;

template <size_t N>
Labeled<N> labeled_from_mesh(const std::vector<std::array<uint32_t, N>>& cells,
                             const std::vector<int32_t>& labels) {
  Labeled<N> out;
  for (size_t i = 0; i < cells.size(); ++i) {
    std::array<int64_t, N> c{};
    for (size_t k = 0; k < N; ++k) c[k] = cells[i][k];
    out.push_back({c, labels[i]});
  }
  std::sort(out.begin(), out.end());
  return out;
}

template <size_t N>
Labeled<N> labeled_from_json(const JsonValue& cells, const JsonValue& labels) {
  Labeled<N> out;
  EXPECT_EQ(cells.size(), labels.size());
  for (size_t i = 0; i < cells.size() && i < labels.size(); ++i) {
    std::array<int64_t, N> c{};
    EXPECT_EQ(cells[i].size(), N);
    for (size_t k = 0; k < N && k < cells[i].size(); ++k) c[k] = int64_t(cells[i][k].number);
    out.push_back({c, int64_t(labels[i].number)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int64_t> numbers(const JsonValue& array) {
  std::vector<int64_t> out;
  for (const JsonValue& v : array.array) out.push_back(int64_t(v.number));
  return out;
}

// The same triangle whatever its first vertex (orientation kept).
std::array<int64_t, 3> rotated_to_min(std::array<int64_t, 3> f) {
  std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  return f;
}

void expect_same_points(const JsonValue& points, const Mesh& mesh) {
  ASSERT_EQ(points.size(), mesh.vertices.size());
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    ASSERT_EQ(points[v].size(), 3u);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(points[v][k].number, mesh.vertices[v][k]) << "vertex " << v;
  }
}

// The orientation check of the read-back script: for each triangle, the labels
// of the tetrahedra behind and in front of its normal must be its sides.
void expect_sides_match(const JsonValue& file, const Mesh& mesh) {
  ASSERT_TRUE(file.has("triangle_sides"));
  const JsonValue& tris = file["cells"]["triangle"];
  const JsonValue& sides = file["triangle_sides"];
  ASSERT_EQ(tris.size(), mesh.triangles.size());
  ASSERT_EQ(sides.size(), mesh.triangles.size());
  std::map<std::array<int64_t, 3>, std::array<int64_t, 2>> expected, got;
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    expected[rotated_to_min({t[0], t[1], t[2]})] = {mesh.triangle_sides[i][0],
                                                    mesh.triangle_sides[i][1]};
    got[rotated_to_min(
        {int64_t(tris[i][0].number), int64_t(tris[i][1].number), int64_t(tris[i][2].number)})] = {
        int64_t(sides[i][0].number), int64_t(sides[i][1].number)};
  }
  EXPECT_EQ(got, expected);
}

// The test meshes: how to make one and the name of its files.
struct CubeBlock {
  static Mesh make() { return cube_block_mesh(); }
  static constexpr const char* kName = "cube_block";
  static constexpr const char* kDir = "io_writers";
};
struct CubeBlockCurves {
  static Mesh make() { return cube_block_curves_mesh(); }
  static constexpr const char* kName = "cube_curves";
  static constexpr const char* kDir = "io_writers_curves";
};

// The mesh is written once per test suite, in every format; the read-back
// script runs once, when a test first needs it (ctest runs each test in its
// own process, so tests that only read the files do not pay for Python).
template <class Made>
class Written : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<ScratchDir>(Made::kDir);
    mesh_ = std::make_unique<Mesh>(Made::make());
    for (const char* ext : kFormats) write_mesh(path(ext), *mesh_);
  }
  static void TearDownTestSuite() {
    back_.reset();
    mesh_.reset();
    dir_.reset();
  }
  static std::string path(const std::string& ext) {
    return dir_->file(std::string(Made::kName) + "." + ext);
  }
  const Mesh& mesh() const { return *mesh_; }

  // Empty when the read-back is available, else why not.
  static const std::string& read_back_problem() {
    if (back_ || !problem_.empty()) return problem_;
    std::string files;
    for (const char* ext : kFormats) files += " " + shell_quote(path(ext));
    const std::string script = (test_source_dir() / "read_back.py").string();
    const ProcessResult r = run_command(shell_quote(python()) + " " + shell_quote(script) + files);
    if (r.exit_code != 0) {
      problem_ = python_meshio_problem();
      if (problem_.empty())
        problem_ = "read_back.py failed (exit " + std::to_string(r.exit_code) + ")";
      return problem_;
    }
    try {
      back_ = std::make_unique<JsonValue>(parse_json(r.output));
    } catch (const std::exception& e) {
      problem_ = std::string("read_back.py printed bad JSON: ") + e.what();
    }
    return problem_;
  }
  static const JsonValue& back(const std::string& ext) { return (*back_)[path(ext)]; }

  static inline std::unique_ptr<ScratchDir> dir_;
  static inline std::unique_ptr<Mesh> mesh_;
  static inline std::unique_ptr<JsonValue> back_;
  static inline std::string problem_;
};
using WrittenMesh = Written<CubeBlock>;
using WrittenCurves = Written<CubeBlockCurves>;

#define REQUIRE_READ_BACK() \
  if (!read_back_problem().empty()) FAIL() << read_back_problem()

TEST_F(WrittenMesh, MeditReadsBackWithMeshio) {
  REQUIRE_READ_BACK();
  const JsonValue& f = back("mesh");
  expect_same_points(f["points"], mesh());
  EXPECT_EQ(labeled_from_json<4>(f["cells"]["tetra"], f["cell_data"]["medit:ref"]["tetra"]),
            labeled_from_mesh(mesh().tetrahedra, mesh().tetrahedron_subdomain));
  EXPECT_EQ(labeled_from_json<3>(f["cells"]["triangle"], f["cell_data"]["medit:ref"]["triangle"]),
            labeled_from_mesh(mesh().triangles, mesh().triangle_patch));
  std::vector<int64_t> refs(mesh().vertex_index.begin(), mesh().vertex_index.end());
  EXPECT_EQ(numbers(f["point_data"]["medit:ref"]), refs);
  EXPECT_GT(f["tetra_volume_min"].number, 0);
  expect_sides_match(f, mesh());
}

TEST_F(WrittenMesh, MeditTextIsExactAndPlain) {
  const std::string text = read_text(path("mesh"));
  EXPECT_EQ(text.rfind("MeshVersionFormatted 2\nDimension 3\nVertices\n27\n", 0), 0u);
  EXPECT_NE(text.find("\nTriangles\n56\n"), std::string::npos);
  EXPECT_NE(text.find("\nTetrahedra\n48\n"), std::string::npos);
  EXPECT_NE(text.find("0.3333333333333333 "), std::string::npos);  // 1/3, all digits
  EXPECT_EQ(text.substr(text.size() - 5), "\nEnd\n");
}

// The cube block's eight box corners have dimension 0: a Corners section,
// and no Edges (the mesh has no curve edges).
TEST_F(WrittenMesh, MeditListsTheCorners) {
  const std::string text = read_text(path("mesh"));
  EXPECT_EQ(text.find("Edges"), std::string::npos);
  const std::string corners = "\nCorners\n8\n1\n3\n7\n9\n19\n21\n25\n27\nEnd\n";
  ASSERT_GT(text.size(), corners.size());
  EXPECT_EQ(text.substr(text.size() - corners.size()), corners);
}

TEST_F(WrittenCurves, MeditHasEdgesAndCorners) {
  const std::string text = read_text(path("mesh"));
  // libMeshb's keyword order: Vertices, Edges, Triangles, Tetrahedra, Corners.
  EXPECT_EQ(text.rfind("MeshVersionFormatted 2\nDimension 3\nVertices\n27\n", 0), 0u);
  const size_t edges = text.find("\nEdges\n4\n1 2 2\n1 4 5\n3 2 2\n7 4 5\nTriangles\n56\n");
  EXPECT_NE(edges, std::string::npos) << text.substr(0, 2000);
  const size_t tetrahedra = text.find("\nTetrahedra\n48\n");
  EXPECT_LT(edges, tetrahedra);
  const std::string corners = "\nCorners\n2\n1\n3\nEnd\n";
  EXPECT_EQ(text.find(corners), text.size() - corners.size());
  EXPECT_LT(tetrahedra, text.size() - corners.size());
  // The corners' references are their indices.
  EXPECT_NE(text.find("\n0.3333333333333333 -0.2857142857142857 0.0003333333333333333 3\n"),
            std::string::npos);
}

TEST_F(WrittenCurves, MeditReadsBackWithMeshio) {
  REQUIRE_READ_BACK();
  const JsonValue& f = back("mesh");
  expect_same_points(f["points"], mesh());
  const JsonValue& ref = f["cell_data"]["medit:ref"];
  EXPECT_EQ(labeled_from_json<2>(f["cells"]["line"], ref["line"]),
            labeled_from_mesh(mesh().edges, mesh().edge_curve));
  EXPECT_EQ(labeled_from_json<4>(f["cells"]["tetra"], ref["tetra"]),
            labeled_from_mesh(mesh().tetrahedra, mesh().tetrahedron_subdomain));
  EXPECT_EQ(labeled_from_json<3>(f["cells"]["triangle"], ref["triangle"]),
            labeled_from_mesh(mesh().triangles, mesh().triangle_patch));
  std::vector<int64_t> refs(mesh().vertex_index.begin(), mesh().vertex_index.end());
  EXPECT_EQ(numbers(f["point_data"]["medit:ref"]), refs);
  EXPECT_TRUE(f["lines_on_triangles"].boolean);
  expect_sides_match(f, mesh());
}

TEST_F(WrittenMesh, VtuReadsBackWithMeshio) {
  REQUIRE_READ_BACK();
  const JsonValue& f = back("vtu");
  expect_same_points(f["points"], mesh());
  const JsonValue& cells = f["cells"];
  const JsonValue& subdomain = f["cell_data"]["subdomain"];
  const JsonValue& patch = f["cell_data"]["patch"];
  EXPECT_EQ(labeled_from_json<4>(cells["tetra"], subdomain["tetra"]),
            labeled_from_mesh(mesh().tetrahedra, mesh().tetrahedron_subdomain));
  EXPECT_EQ(labeled_from_json<3>(cells["triangle"], patch["triangle"]),
            labeled_from_mesh(mesh().triangles, mesh().triangle_patch));
  EXPECT_EQ(numbers(patch["tetra"]), std::vector<int64_t>(mesh().tetrahedra.size(), 0));
  EXPECT_EQ(numbers(subdomain["triangle"]), std::vector<int64_t>(mesh().triangles.size(), 0));
  std::vector<int64_t> dims(mesh().vertex_dimension.begin(), mesh().vertex_dimension.end());
  EXPECT_EQ(numbers(f["point_data"]["dimension"]), dims);
  std::vector<int64_t> index(mesh().vertex_index.begin(), mesh().vertex_index.end());
  EXPECT_EQ(numbers(f["point_data"]["feature_index"]), index);
  EXPECT_GT(f["tetra_volume_min"].number, 0);
  expect_sides_match(f, mesh());
}

TEST_F(WrittenMesh, VtuIsBase64Binary) {
  const std::string text = read_text(path("vtu"));
  EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_EQ(text.find("format=\"ascii\""), std::string::npos);
  EXPECT_NE(text.find("format=\"binary\""), std::string::npos);
}

TEST_F(WrittenMesh, VtuHasNoLinesWithoutEdges) {
  const std::string text = read_text(path("vtu"));
  EXPECT_NE(text.find("NumberOfCells=\"104\""), std::string::npos);
  EXPECT_EQ(text.find("Name=\"curve\""), std::string::npos);
}

TEST_F(WrittenCurves, VtuReadsBackWithMeshio) {
  REQUIRE_READ_BACK();
  const JsonValue& f = back("vtu");
  expect_same_points(f["points"], mesh());
  const JsonValue& cells = f["cells"];
  const JsonValue& subdomain = f["cell_data"]["subdomain"];
  const JsonValue& patch = f["cell_data"]["patch"];
  const JsonValue& curve = f["cell_data"]["curve"];
  EXPECT_EQ(labeled_from_json<2>(cells["line"], curve["line"]),
            labeled_from_mesh(mesh().edges, mesh().edge_curve));
  EXPECT_EQ(labeled_from_json<4>(cells["tetra"], subdomain["tetra"]),
            labeled_from_mesh(mesh().tetrahedra, mesh().tetrahedron_subdomain));
  EXPECT_EQ(labeled_from_json<3>(cells["triangle"], patch["triangle"]),
            labeled_from_mesh(mesh().triangles, mesh().triangle_patch));
  const size_t nt = mesh().tetrahedra.size(), nf = mesh().triangles.size(),
               ne = mesh().edges.size();
  EXPECT_EQ(numbers(curve["tetra"]), std::vector<int64_t>(nt, 0));
  EXPECT_EQ(numbers(curve["triangle"]), std::vector<int64_t>(nf, 0));
  EXPECT_EQ(numbers(subdomain["line"]), std::vector<int64_t>(ne, 0));
  EXPECT_EQ(numbers(patch["line"]), std::vector<int64_t>(ne, 0));
  // Corners and curve vertices: point data only.
  std::vector<int64_t> dims(mesh().vertex_dimension.begin(), mesh().vertex_dimension.end());
  EXPECT_EQ(numbers(f["point_data"]["dimension"]), dims);
  std::vector<int64_t> index(mesh().vertex_index.begin(), mesh().vertex_index.end());
  EXPECT_EQ(numbers(f["point_data"]["feature_index"]), index);
  EXPECT_FALSE(cells.has("vertex"));
  EXPECT_TRUE(f["lines_on_triangles"].boolean);
  EXPECT_GT(f["tetra_volume_min"].number, 0);
  expect_sides_match(f, mesh());
}

TEST_F(WrittenMesh, MshReadsBackWithMeshio) {
  REQUIRE_READ_BACK();
  const JsonValue& f = back("msh");
  expect_same_points(f["points"], mesh());
  const JsonValue& physical = f["cell_data"]["gmsh:physical"];
  EXPECT_EQ(labeled_from_json<4>(f["cells"]["tetra"], physical["tetra"]),
            labeled_from_mesh(mesh().tetrahedra, mesh().tetrahedron_subdomain));
  EXPECT_EQ(labeled_from_json<3>(f["cells"]["triangle"], physical["triangle"]),
            labeled_from_mesh(mesh().triangles, mesh().triangle_patch));
  // Physical names: [tag, dimension]; the eight box corners have indices 1
  // to 5, so five corner groups.
  const JsonValue& names = f["field_data"];
  EXPECT_EQ(names.size(), 2u + 7u + 5u);
  for (int s = 1; s <= 2; ++s) {
    EXPECT_EQ(numbers(names["subdomain_" + std::to_string(s)]), (std::vector<int64_t>{s, 3}));
  }
  for (int p = 1; p <= 7; ++p) {
    EXPECT_EQ(numbers(names["patch_" + std::to_string(p)]), (std::vector<int64_t>{p, 2}));
  }
  for (int c = 1; c <= 5; ++c) {
    EXPECT_EQ(numbers(names["corner_" + std::to_string(c)]), (std::vector<int64_t>{c, 0}));
  }
  EXPECT_GT(f["tetra_volume_min"].number, 0);
  expect_sides_match(f, mesh());
}

// Corners and curves in Gmsh: line cells in the curve groups, one vertex cell
// per corner in its corner group, on point entities of their own.
TEST_F(WrittenCurves, MshReadsBackWithMeshio) {
  REQUIRE_READ_BACK();
  const JsonValue& f = back("msh");
  expect_same_points(f["points"], mesh());
  const JsonValue& cells = f["cells"];
  const JsonValue& physical = f["cell_data"]["gmsh:physical"];
  EXPECT_EQ(labeled_from_json<2>(cells["line"], physical["line"]),
            labeled_from_mesh(mesh().edges, mesh().edge_curve));
  EXPECT_EQ(labeled_from_json<1>(cells["vertex"], physical["vertex"]),
            (Labeled<1>{{{0}, 3}, {{2}, 8}}));
  EXPECT_EQ(numbers(f["cell_data"]["gmsh:geometrical"]["vertex"]), (std::vector<int64_t>{3, 8}));
  EXPECT_EQ(labeled_from_json<4>(cells["tetra"], physical["tetra"]),
            labeled_from_mesh(mesh().tetrahedra, mesh().tetrahedron_subdomain));
  EXPECT_EQ(labeled_from_json<3>(cells["triangle"], physical["triangle"]),
            labeled_from_mesh(mesh().triangles, mesh().triangle_patch));
  const JsonValue& names = f["field_data"];
  EXPECT_EQ(names.size(), 2u + 7u + 2u + 2u);
  EXPECT_EQ(numbers(names["curve_2"]), (std::vector<int64_t>{2, 1}));
  EXPECT_EQ(numbers(names["curve_5"]), (std::vector<int64_t>{5, 1}));
  EXPECT_EQ(numbers(names["corner_3"]), (std::vector<int64_t>{3, 0}));
  EXPECT_EQ(numbers(names["corner_8"]), (std::vector<int64_t>{8, 0}));
  EXPECT_TRUE(f["lines_on_triangles"].boolean);
  EXPECT_GT(f["tetra_volume_min"].number, 0);
  expect_sides_match(f, mesh());
}

TEST_F(WrittenCurves, MshEntitiesAndElements) {
  const std::string text = read_text(path("msh"));
  // Points (tag x y z, one physical tag), then curves (box, one physical
  // tag, no bounding points), surfaces, volumes.
  EXPECT_NE(text.find("\n$Entities\n2 2 7 2\n"
                      "3 0.3333333333333333 -0.2857142857142857 0.0003333333333333333 1 3\n"
                      "8 0.5333333333333333 -0.2857142857142857 0.0003333333333333333 1 8\n"
                      "2 0.3333333333333333 -0.2857142857142857 0.0003333333333333333 "
                      "0.5333333333333333 -0.2857142857142857 0.0003333333333333333 1 2 0\n"),
            std::string::npos)
      << text.substr(0, 1500);
  EXPECT_NE(text.find("\n1 2 \"curve_2\"\n1 5 \"curve_5\"\n0 3 \"corner_3\"\n0 8 "
                      "\"corner_8\"\n$EndPhysicalNames\n"),
            std::string::npos);
  // 2 + 7 + 2 + 2 blocks, 48 + 56 + 4 + 2 elements; lines (type 1) and
  // points (type 15) after the tetrahedra and triangles.
  EXPECT_NE(text.find("\n$Elements\n13 110 1 110\n"), std::string::npos);
  EXPECT_NE(text.find("\n1 2 1 2\n105 1 2\n106 3 2\n1 5 1 2\n107 1 4\n108 7 4\n"
                      "0 3 15 1\n109 1\n0 8 15 1\n110 3\n$EndElements\n"),
            std::string::npos);
}

TEST_F(WrittenCurves, GmshLoadsTheMsh) {
  if (!have_program("gmsh")) GTEST_SKIP() << "gmsh not installed; the .msh is checked with meshio";
  const ProcessResult check = run_command("gmsh -check " + shell_quote(path("msh")) + " 2>&1");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_EQ(check.output.find("Error"), std::string::npos) << check.output;
  EXPECT_EQ(check.output.find("Warning"), std::string::npos) << check.output;
  // Saved again by Gmsh, the curve and corner groups are still there.
  const std::string copy = dir_->file("gmsh_copy.msh");
  const ProcessResult g = run_command("gmsh " + shell_quote(path("msh")) +
                                      " -save -format msh41 -o " + shell_quote(copy) + " 2>&1");
  EXPECT_EQ(g.exit_code, 0) << g.output;
  const std::string script = (test_source_dir() / "read_back.py").string();
  const ProcessResult r =
      run_command(shell_quote(python()) + " " + shell_quote(script) + " " + shell_quote(copy));
  ASSERT_EQ(r.exit_code, 0);
  const JsonValue all = parse_json(r.output);
  const JsonValue& f = all[copy];
  const JsonValue& physical = f["cell_data"]["gmsh:physical"];
  EXPECT_EQ(labeled_from_json<2>(f["cells"]["line"], physical["line"]),
            labeled_from_mesh(mesh().edges, mesh().edge_curve));
  EXPECT_EQ(labeled_from_json<1>(f["cells"]["vertex"], physical["vertex"]),
            (Labeled<1>{{{0}, 3}, {{2}, 8}}));
  EXPECT_EQ(f["cells"]["tetra"].size(), mesh().tetrahedra.size());
  EXPECT_EQ(f["cells"]["triangle"].size(), mesh().triangles.size());
}

TEST_F(WrittenMesh, OffIsTheOutwardBoundary) {
  REQUIRE_READ_BACK();
  const JsonValue& f = back("off");
  // Map the renumbered vertices back by their (exact) coordinates.
  std::map<std::tuple<double, double, double>, int64_t> id;
  for (size_t v = 0; v < mesh().vertices.size(); ++v) {
    const Vec3& p = mesh().vertices[v];
    id[{p.x, p.y, p.z}] = int64_t(v);
  }
  const JsonValue& points = f["points"];
  EXPECT_EQ(points.size(), mesh().vertices.size() - 1);  // all but the interior vertex
  std::vector<int64_t> original;
  for (const JsonValue& p : points.array) {
    auto it = id.find({p[0].number, p[1].number, p[2].number});
    ASSERT_NE(it, id.end()) << "OFF vertex not in the mesh";
    original.push_back(it->second);
  }
  std::vector<std::array<int64_t, 3>> got, expected;
  for (const JsonValue& t : f["cells"]["triangle"].array) {
    got.push_back(
        rotated_to_min({original.at(size_t(t[0].number)), original.at(size_t(t[1].number)),
                        original.at(size_t(t[2].number))}));
  }
  for (size_t i = 0; i < mesh().triangles.size(); ++i) {
    const auto& t = mesh().triangles[i];
    const auto& s = mesh().triangle_sides[i];
    if (s[0] != 0 && s[1] != 0) continue;  // interface
    expected.push_back(rotated_to_min(s[1] == 0 ? std::array<int64_t, 3>{t[0], t[1], t[2]}
                                                : std::array<int64_t, 3>{t[0], t[2], t[1]}));
  }
  std::sort(got.begin(), got.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(got, expected);
  EXPECT_EQ(got.size(), 48u);
  // Closed, consistently oriented, outward (positive enclosed volume 0.2^3).
  EXPECT_TRUE(f["directed_edges_paired"].boolean);
  EXPECT_NEAR(f["enclosed_volume"].number, 0.008, 1e-15);
}

// Not the .msh: meshcheck keeps only the last cell block of each type, and a
// Gmsh file has one block per entity (the .msh is checked with meshio above).
TEST_F(WrittenMesh, MeshcheckAcceptsMeditAndVtu) {
  const char* env = std::getenv("TESSA_MESHCHECK");
  // shared/ sits beside the checkout (as in CI), unless the variable says otherwise.
  const std::string meshcheck =
      env && *env ? env : std::string(TESSA_SOURCE_DIR) + "/../shared/tools/meshcheck.py";
  if (!std::filesystem::exists(meshcheck)) GTEST_SKIP() << meshcheck << " not found";
  for (const char* ext : {"mesh", "vtu"}) {
    SCOPED_TRACE(ext);
    const ProcessResult r = run_command(shell_quote(python()) + " " + shell_quote(meshcheck) + " " +
                                        shell_quote(path(ext)));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    JsonValue j;
    ASSERT_NO_THROW(j = parse_json(r.output)) << r.output;
    EXPECT_TRUE(j["valid"].boolean);
    EXPECT_TRUE(j["boundary_closed_manifold"].boolean);
    EXPECT_EQ(j["orientation"].string, "positive");
    EXPECT_EQ(j["vertices"].number, 27);
    EXPECT_EQ(j["tetrahedra"].number, 48);
    EXPECT_EQ(j["boundary_triangles_of_complex"].number, 48);
    EXPECT_EQ(j["triangles_in_file"].number, 56);
    EXPECT_NEAR(j["volume_by_label"]["1"].number, 0.004, 1e-8);
    EXPECT_NEAR(j["volume_by_label"]["2"].number, 0.004, 1e-8);
  }
}

// Edges, Corners and line cells do not disturb an independent checker.
TEST_F(WrittenCurves, MeshcheckAcceptsMeditAndVtu) {
  const char* env = std::getenv("TESSA_MESHCHECK");
  const std::string meshcheck =
      env && *env ? env : std::string(TESSA_SOURCE_DIR) + "/../shared/tools/meshcheck.py";
  if (!std::filesystem::exists(meshcheck)) GTEST_SKIP() << meshcheck << " not found";
  for (const char* ext : {"mesh", "vtu"}) {
    SCOPED_TRACE(ext);
    const ProcessResult r = run_command(shell_quote(python()) + " " + shell_quote(meshcheck) + " " +
                                        shell_quote(path(ext)));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    JsonValue j;
    ASSERT_NO_THROW(j = parse_json(r.output)) << r.output;
    EXPECT_TRUE(j["valid"].boolean);
    EXPECT_TRUE(j["boundary_closed_manifold"].boolean);
    EXPECT_EQ(j["tetrahedra"].number, 48);
    EXPECT_EQ(j["triangles_in_file"].number, 56);
  }
}

TEST_F(WrittenMesh, GmshLoadsTheMsh) {
  if (!have_program("gmsh")) GTEST_SKIP() << "gmsh not installed; the .msh is checked with meshio";
  // Gmsh's coherence check (duplicate nodes and elements, isolated nodes)
  // reports problems as Warning/Error lines, with exit status 0.
  const ProcessResult check = run_command("gmsh -check " + shell_quote(path("msh")) + " 2>&1");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_EQ(check.output.find("Error"), std::string::npos) << check.output;
  EXPECT_EQ(check.output.find("Warning"), std::string::npos) << check.output;
  // Gmsh saves it again in its own writer's layout; meshio reads that copy.
  const std::string copy = dir_->file("gmsh_copy.msh");
  const ProcessResult g = run_command("gmsh " + shell_quote(path("msh")) +
                                      " -save -format msh41 -o " + shell_quote(copy) + " 2>&1");
  EXPECT_EQ(g.exit_code, 0) << g.output;
  EXPECT_EQ(g.output.find("Error"), std::string::npos) << g.output;
  const std::string script = (test_source_dir() / "read_back.py").string();
  const ProcessResult r =
      run_command(shell_quote(python()) + " " + shell_quote(script) + " " + shell_quote(copy));
  ASSERT_EQ(r.exit_code, 0);
  const JsonValue all = parse_json(r.output);
  const JsonValue& f = all[copy];
  const JsonValue& physical = f["cell_data"]["gmsh:physical"];
  EXPECT_EQ(f["cells"]["tetra"].size(), mesh().tetrahedra.size());
  EXPECT_EQ(f["cells"]["triangle"].size(), mesh().triangles.size());
  std::map<int64_t, size_t> tets, tris;
  for (const JsonValue& v : physical["tetra"].array) ++tets[int64_t(v.number)];
  for (const JsonValue& v : physical["triangle"].array) ++tris[int64_t(v.number)];
  EXPECT_EQ(tets, (std::map<int64_t, size_t>{{1, 24}, {2, 24}}));
  EXPECT_EQ(tris.size(), 7u);
  EXPECT_GT(f["tetra_volume_min"].number, 0);
}

TEST_F(WrittenMesh, OutputIsDeterministic) {
  for (const char* ext : kFormats) {
    const std::string again = dir_->file(std::string("again.") + ext);
    write_mesh(again, mesh());
    EXPECT_EQ(read_text(again), read_text(path(ext))) << ext;
  }
}

TEST(WriteMesh, MshTagsStayPositiveForPatchZero) {
  // Gmsh tags must be positive: with a patch labelled 0 the surface tags
  // become 1, 2, ... in label order and the names keep the labels.
  ScratchDir dir("io_msh_tags");
  Mesh m = cube_block_mesh();
  for (int32_t& p : m.triangle_patch) p = p == 7 ? 0 : 5;
  write_msh(dir.file("tags.msh"), m);
  const std::string text = read_text(dir.file("tags.msh"));
  EXPECT_NE(text.find("\n2 1 \"patch_0\"\n2 2 \"patch_5\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n3 1 \"subdomain_1\"\n3 2 \"subdomain_2\"\n"), std::string::npos);
  EXPECT_NE(text.find("\n2 1 2 8\n"), std::string::npos);   // patch 0: 8 interface triangles
  EXPECT_NE(text.find("\n2 2 2 48\n"), std::string::npos);  // patch 5: the boundary
}

TEST(WriteMesh, MshTagsStayPositiveForCurveAndCornerZero) {
  // Curves and corners follow the rule of the other labels; two corners
  // with one index make one group over two point entities, numbered 1, 2.
  ScratchDir dir("io_msh_curve_tags");
  Mesh m = cube_block_curves_mesh();
  m.edge_curve = {0, 5, 0, 5};
  m.vertex_index[0] = m.vertex_index[2] = 0;
  write_msh(dir.file("tags.msh"), m);
  const std::string text = read_text(dir.file("tags.msh"));
  EXPECT_NE(text.find("\n1 1 \"curve_0\"\n1 2 \"curve_5\"\n0 1 \"corner_0\"\n$EndPhysicalNames\n"),
            std::string::npos)
      << text.substr(0, 1500);
  EXPECT_NE(text.find("\n$Entities\n2 2 7 2\n1 0.3333333333333333 "), std::string::npos);
  EXPECT_NE(text.find("\n2 0.5333333333333333 -0.2857142857142857 0.0003333333333333333 1 1\n"),
            std::string::npos);
  EXPECT_NE(text.find("\n1 1 1 2\n105 1 2\n106 3 2\n1 2 1 2\n"), std::string::npos);
  EXPECT_NE(text.find("\n0 1 15 1\n109 1\n0 2 15 1\n110 3\n"), std::string::npos);
}

TEST(WriteMesh, ExtensionIsCaseInsensitive) {
  ScratchDir dir("io_case");
  const Mesh m = cube_block_mesh();
  write_mesh(dir.file("UPPER.VTU"), m);
  write_mesh(dir.file("Mixed.Mesh"), m);
  EXPECT_EQ(read_text(dir.file("UPPER.VTU")).rfind("<?xml", 0), 0u);
  EXPECT_EQ(read_text(dir.file("Mixed.Mesh")).rfind("MeshVersionFormatted 2", 0), 0u);
}

void expect_input_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one mentioning '" << needle << "')";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(WriteMesh, UnknownExtensionNamesThePath) {
  const Mesh m = cube_block_mesh();
  expect_input_error([&] { write_mesh("out/cube.stl", m); }, "out/cube.stl");
  expect_input_error([&] { write_mesh("out/cube.stl", m); }, "'.stl'");
  expect_input_error([&] { write_mesh("some.dir/cube", m); }, "some.dir/cube");
  expect_input_error([&] { write_mesh("some.dir/cube", m); }, "no file extension");
}

TEST(WriteMesh, UnwritablePathNamesThePath) {
  const Mesh m = cube_block_mesh();
  for (const char* ext : kFormats) {
    const std::string p = std::string("/nonexistent/dir/x.") + ext;
    expect_input_error([&] { write_mesh(p, m); }, p);
  }
}

TEST(WriteMesh, FullDiskIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const Mesh m = cube_block_mesh();
  expect_input_error([&] { write_medit("/dev/full", m); }, "/dev/full");
  expect_input_error([&] { write_vtu("/dev/full", m); }, "write failed");
}

TEST(WriteMesh, InconsistentMeshIsRejected) {
  ScratchDir dir("io_bad");
  const std::string p = dir.file("bad.mesh");
  {
    Mesh m = cube_block_mesh();
    m.tetrahedra[3][2] = 99;
    expect_input_error([&] { write_mesh(p, m); }, "tetrahedron 3 has vertex 99");
  }
  {
    Mesh m = cube_block_mesh();
    m.triangles[5][0] = 27;
    expect_input_error([&] { write_mesh(dir.file("bad.off"), m); }, "triangle 5 has vertex 27");
  }
  {
    Mesh m = cube_block_mesh();
    m.tetrahedron_subdomain.pop_back();
    expect_input_error([&] { write_mesh(dir.file("bad.msh"), m); }, "tetrahedron_subdomain");
  }
  {
    Mesh m = cube_block_mesh();
    m.vertices[4].y = std::nan("");
    expect_input_error([&] { write_mesh(dir.file("bad.vtu"), m); }, "vertex 4");
  }
}

TEST(WriteMesh, InconsistentEdgesAreRejected) {
  ScratchDir dir("io_bad_edges");
  {
    Mesh m = cube_block_curves_mesh();
    m.edge_curve.pop_back();
    expect_input_error([&] { write_mesh(dir.file("bad.mesh"), m); },
                       "edge_curve has 3 entries for 4 edges");
  }
  {
    Mesh m = cube_block_curves_mesh();
    m.edges[2][1] = 27;
    expect_input_error([&] { write_mesh(dir.file("bad.vtu"), m); },
                       "edge 2 has vertex 27 but the mesh has 27 vertices");
  }
  {
    Mesh m = cube_block_curves_mesh();
    m.edges[1] = {4, 4};
    expect_input_error([&] { write_mesh(dir.file("bad.msh"), m); },
                       "edge 1 joins vertex 4 to itself");
    EXPECT_THROW(quality(m), InputError);
  }
  {
    Mesh m = cube_block_curves_mesh();
    m.edges.push_back({5, 6});  // no curve for it
    expect_input_error([&] { write_mesh(dir.file("bad.off"), m); }, "edge_curve");
  }
}

// Without curve edges and vertices of dimension 0 the files are what they
// were before Tessa wrote features: no section, cell or entity for them.
TEST(WriteMesh, NoFeaturesNoFeatureSections) {
  ScratchDir dir("io_no_features");
  Mesh m = cube_block_mesh();
  std::replace(m.vertex_dimension.begin(), m.vertex_dimension.end(), int8_t(0), int8_t(1));
  write_medit(dir.file("a.mesh"), m);
  const std::string text = read_text(dir.file("a.mesh"));
  EXPECT_EQ(text.find("Edges"), std::string::npos);
  EXPECT_EQ(text.find("Corners"), std::string::npos);
  m.vertex_dimension.clear();  // no dimensions: no corners either
  write_medit(dir.file("b.mesh"), m);
  EXPECT_EQ(read_text(dir.file("b.mesh")), text);
}

TEST(WriteMesh, OptionalVertexArraysAndEmptyMeshes) {
  ScratchDir dir("io_empty");
  Mesh m = cube_block_mesh();
  m.vertex_dimension.clear();
  m.vertex_index.clear();
  for (const char* ext : kFormats)
    EXPECT_NO_THROW(write_mesh(dir.file(std::string("a.") + ext), m));
  const Mesh empty;
  for (const char* ext : kFormats) {
    EXPECT_NO_THROW(write_mesh(dir.file(std::string("empty.") + ext), empty));
  }
  EXPECT_EQ(read_text(dir.file("empty.off")), "OFF\n0 0 0\n");
}

// A surface-only run's mesh has no tetrahedra: its OFF file holds every
// triangle, the internal patches' ones too (which a volume's OFF leaves out).
TEST(WriteMesh, OffOfASurfaceMeshHasEveryTriangle) {
  ScratchDir dir("io_surface_off");
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.vertex_weight.assign(4, 0);
  m.vertex_dimension.assign(4, 2);
  m.vertex_index.assign(4, 1);
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  m.triangle_patch = {1, 2};
  m.triangle_sides = {{{0, 0}}, {{1, 1}}};
  write_mesh(dir.file("s.off"), m);
  EXPECT_EQ(read_text(dir.file("s.off")).substr(0, 10), "OFF\n4 2 0\n");
}

}  // namespace
}  // namespace tessa::test
