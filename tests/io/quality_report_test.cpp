// The quality report and its JSON form: figures for a mesh whose answer is
// known (Kuhn tetrahedra: dihedral angles 45, 60, 90; radius-edge sqrt(3)/2),
// JSON that a strict independent parser accepts, null for what is not finite,
// the optimizers' reports.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>

#include "json_value.hpp"
#include "process.hpp"
#include "tessa/error.hpp"
#include "tessa/io.hpp"
#include "test_mesh.hpp"

namespace tessa::test {
namespace {

// Python's json module, refusing NaN/Infinity, must accept the text.
void expect_strict_json(const std::string& text) {
  ScratchDir dir("io_json");
  const std::string path = dir.file("stats.json");
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  const std::string code =
      "import json,sys\n"
      "def bad(c): raise ValueError(c)\n"
      "json.loads(open(sys.argv[1]).read(), parse_constant=bad)\n";
  const ProcessResult r = run_command(shell_quote(python()) + " -c " + shell_quote(code) + " " +
                                      shell_quote(path) + " 2>&1");
  EXPECT_EQ(r.exit_code, 0) << python() << " rejects the JSON: " << r.output << "\n" << text;
}

TEST(StopReason, Names) {
  EXPECT_STREQ(to_string(StopReason::done), "done");
  EXPECT_STREQ(to_string(StopReason::max_vertices), "max_vertices");
  EXPECT_STREQ(to_string(StopReason::time_limit), "time_limit");
  EXPECT_STREQ(to_string(StopReason::cancelled), "cancelled");
}

TEST(Quality, KuhnTetrahedra) {
  const QualityReport q = quality(cube_block_mesh());
  EXPECT_EQ(q.vertices, 27u);
  EXPECT_EQ(q.tetrahedra, 48u);
  EXPECT_EQ(q.surface_triangles, 56u);
  EXPECT_NEAR(q.dihedral_min, 45, 1e-9);
  EXPECT_NEAR(q.dihedral_max, 90, 1e-9);
  EXPECT_NEAR(q.radius_edge_max, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(q.radius_edge_mean, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(q.share_dihedral_below_10, 0);
  EXPECT_EQ(q.inverted_tetrahedra, 0u);
  EXPECT_EQ(q.flat_tetrahedra, 0u);
  const auto& h = q.dihedral_histogram;
  EXPECT_EQ(std::accumulate(h.begin(), h.end(), size_t(0)), 6u * 48u);
  EXPECT_EQ(h[4], 2u * 48u);         // 45 degrees
  EXPECT_EQ(h[5] + h[6], 1u * 48u);  // 60, whichever way it rounds
  EXPECT_EQ(h[8] + h[9], 3u * 48u);  // 90
}

TEST(Quality, DegenerateAndInvertedTetrahedraAreCounted) {
  Mesh m = cube_block_mesh();
  std::swap(m.tetrahedra[0][0], m.tetrahedra[0][1]);  // inverted
  m.vertices.push_back({0.5, 0.5, 0.5});              // a flat tetrahedron: four points in a plane
  m.vertices.push_back({1.5, 0.5, 0.5});
  m.vertices.push_back({0.5, 1.5, 0.5});
  m.vertices.push_back({1.5, 1.5, 0.5});
  m.vertex_dimension.resize(m.vertices.size(), 3);
  m.vertex_index.resize(m.vertices.size(), 1);
  m.tetrahedra.push_back({27, 28, 29, 30});
  m.tetrahedron_subdomain.push_back(3);
  const QualityReport q = quality(m);
  EXPECT_EQ(q.inverted_tetrahedra, 1u);
  EXPECT_EQ(q.flat_tetrahedra, 1u);
  EXPECT_EQ(q.dihedral_min, 0);
  EXPECT_NEAR(q.dihedral_max, 180, 1e-9);
  EXPECT_TRUE(std::isinf(q.radius_edge_max));
  EXPECT_NEAR(q.radius_edge_mean, std::sqrt(3.0) / 2, 1e-12);  // over the finite ratios
  EXPECT_NEAR(q.share_dihedral_below_10, 1.0 / 49, 1e-15);

  const std::string json = stats_json(m);
  expect_strict_json(json);
  const JsonValue j = parse_json(json);
  EXPECT_EQ(j["radius_edge_max"].kind, JsonValue::Kind::null);
  EXPECT_EQ(j["flat_tetrahedra"].number, 1);
  EXPECT_EQ(j["inverted_tetrahedra"].number, 1);
  EXPECT_EQ(j["subdomains"]["3"].number, 1);
}

TEST(Quality, InconsistentMeshIsRejected) {
  Mesh m = cube_block_mesh();
  m.tetrahedra[7][1] = 1000;
  EXPECT_THROW(quality(m), InputError);
}

TEST(StatsJson, FieldsOfAKnownMesh) {
  const std::string json = stats_json(cube_block_mesh());
  expect_strict_json(json);
  const JsonValue j = parse_json(json);
  EXPECT_EQ(j["vertices"].number, 27);
  EXPECT_EQ(j["tetrahedra"].number, 48);
  EXPECT_EQ(j["surface_triangles"].number, 56);
  EXPECT_EQ(j["boundary_triangles"].number, 48);
  EXPECT_EQ(j["interface_triangles"].number, 8);
  EXPECT_NEAR(j["dihedral_min"].number, 45, 1e-9);
  EXPECT_NEAR(j["dihedral_max"].number, 90, 1e-9);
  EXPECT_NEAR(j["radius_edge_max"].number, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(j["radius_edge_mean"].number, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(j["share_dihedral_below_10"].number, 0);
  EXPECT_EQ(j["dihedral_histogram"].size(), 18u);
  EXPECT_EQ(j["dihedral_histogram"][4].number, 96);
  EXPECT_NEAR(j["volume"].number, 0.008, 1e-15);
  EXPECT_EQ(j["stop_reason"].string, "max_vertices");
  EXPECT_EQ(j["protect_seconds"].number, 0.25);
  EXPECT_EQ(j["initialize_seconds"].number, 0.5);
  EXPECT_EQ(j["refine_seconds"].number, 1.5);
  EXPECT_EQ(j["optimize_seconds"].number, 0.75);
  EXPECT_EQ(j["extract_seconds"].number, 0.125);
  EXPECT_EQ(j["total_seconds"].number, 3.125);
  EXPECT_EQ(j["subdomains"].size(), 2u);
  EXPECT_EQ(j["subdomains"]["1"].number, 24);
  EXPECT_EQ(j["subdomains"]["2"].number, 24);
  EXPECT_EQ(j["patches"].size(), 7u);
  for (int p = 1; p <= 7; ++p) EXPECT_EQ(j["patches"][std::to_string(p)].number, 8) << p;
  EXPECT_EQ(j["optimizers"].kind, JsonValue::Kind::array);
  EXPECT_EQ(j["optimizers"].size(), 0u);
}

TEST(StatsJson, CurveEdgesAndCorners) {
  const JsonValue curves = parse_json(stats_json(cube_block_curves_mesh()));
  EXPECT_EQ(curves["curve_edges"].number, 4);
  EXPECT_EQ(curves["corners"].number, 2);
  // The cube block's box corners have dimension 0; it has no curve edges.
  const JsonValue block = parse_json(stats_json(cube_block_mesh()));
  EXPECT_EQ(block["curve_edges"].number, 0);
  EXPECT_EQ(block["corners"].number, 8);
  Mesh m = cube_block_mesh();
  m.vertex_dimension.clear();  // no dimensions, no corners
  EXPECT_EQ(parse_json(stats_json(m))["corners"].number, 0);
}

TEST(StatsJson, OptimizerReports) {
  Mesh m = cube_block_mesh();
  OptimizerReport odt;
  odt.name = "odt";
  odt.stop = OptimizeStop::converged;
  odt.seconds = 0.1;
  odt.iterations = 12;
  odt.moves = 3456;
  odt.inserted = 7;
  odt.min_dihedral_before = 1.0 / 3;
  odt.min_dihedral_after = 12.5;
  OptimizerReport exude;
  exude.name = "exude \"quoted\"\n";  // escaped, whatever the name
  exude.stop = OptimizeStop::time_limit;
  exude.min_dihedral_before = std::nan("");
  m.optimization = {odt, exude};
  const std::string json = stats_json(m);
  expect_strict_json(json);
  const JsonValue j = parse_json(json);
  ASSERT_EQ(j["optimizers"].size(), 2u);
  const JsonValue& a = j["optimizers"][0];
  EXPECT_EQ(a.size(), 8u);
  EXPECT_EQ(a["name"].string, "odt");
  EXPECT_EQ(a["stop"].string, "converged");
  EXPECT_EQ(a["seconds"].number, 0.1);
  EXPECT_EQ(a["iterations"].number, 12);
  EXPECT_EQ(a["moves"].number, 3456);
  EXPECT_EQ(a["inserted"].number, 7);
  EXPECT_EQ(a["min_dihedral_before"].number, 1.0 / 3);
  EXPECT_EQ(a["min_dihedral_after"].number, 12.5);
  const JsonValue& b = j["optimizers"][1];
  EXPECT_EQ(b["name"].string, "exude \"quoted\"\n");
  EXPECT_EQ(b["stop"].string, "time_limit");
  EXPECT_EQ(b["seconds"].number, 0);
  EXPECT_EQ(b["min_dihedral_before"].kind, JsonValue::Kind::null);
}

TEST(OptimizeStop, Names) {
  EXPECT_STREQ(to_string(OptimizeStop::bound_reached), "bound_reached");
  EXPECT_STREQ(to_string(OptimizeStop::time_limit), "time_limit");
  EXPECT_STREQ(to_string(OptimizeStop::converged), "converged");
  EXPECT_STREQ(to_string(OptimizeStop::iteration_limit), "iteration_limit");
  EXPECT_STREQ(to_string(OptimizeStop::cannot_improve), "cannot_improve");
  EXPECT_STREQ(to_string(OptimizeStop::cancelled), "cancelled");
}

TEST(StatsJson, NumbersRoundTrip) {
  Mesh m = cube_block_mesh();
  m.times.refine = 0.1;  // not a short binary fraction
  m.times.total = 1.0 / 3;
  const JsonValue j = parse_json(stats_json(m));
  EXPECT_EQ(j["refine_seconds"].number, 0.1);
  EXPECT_EQ(j["total_seconds"].number, 1.0 / 3);
  EXPECT_EQ(j["dihedral_max"].number, quality(m).dihedral_max);
}

TEST(StatsJson, EmptyMeshHasNullQuality) {
  const Mesh m;
  const QualityReport q = quality(m);
  EXPECT_TRUE(std::isnan(q.dihedral_min));
  EXPECT_EQ(q.share_dihedral_below_10, 0);
  const std::string json = stats_json(m);
  expect_strict_json(json);
  const JsonValue j = parse_json(json);
  EXPECT_EQ(j["tetrahedra"].number, 0);
  for (const char* key : {"dihedral_min", "dihedral_max", "radius_edge_max", "radius_edge_mean"}) {
    EXPECT_EQ(j[key].kind, JsonValue::Kind::null) << key;
  }
  EXPECT_EQ(j["subdomains"].size(), 0u);
  EXPECT_EQ(j["stop_reason"].string, "done");
}

}  // namespace
}  // namespace tessa::test
