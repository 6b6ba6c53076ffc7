// Benchmark of Tessa's mesh optimization: meshes a case of bench_optimize.hpp
// (the unit sphere, or the manual's torus + sphere multi-domain: Tessa's
// built-in shape torus_sphere), optimizes it, and prints one key=value line:
// counts, refinement and optimizer seconds, and the dihedral figures of the
// tetrahedra after each stage (bench_implicit.hpp's measure, the one the CGAL
// side uses too). run_mesh_optimize.sh runs it next to bench_cgal_mesh_optimize,
// the same measurement for CGAL Mesh_3, in separate processes.
//
//   bench_mesh_optimize [--case sphere|torus_sphere] [--size S] [--out file.mesh]
//       [--no-optimize] [--separate] [--odt] [--lloyd] [--no-perturb] [--no-exude]
//       [--perturb-sliver-bound DEG] [--exude-sliver-bound DEG]
//       [--perturb-time-limit SEC] [--exude-time-limit SEC] [--no-pre-exude]
//
// Modes:
//   default     make_mesh with the optimization enabled in MeshOptions (the
//               user-facing path; by default perturbation then exudation).
//               The optimizers' seconds, stop reasons and minimum dihedral
//               angles come from mesh.optimization, refine_seconds is the wall
//               time of make_mesh less mesh.times.optimize, and the dihedral
//               figures after refinement are those of the first optimizer's
//               report (its minimum only).
//   --separate  make_mesh with OptimizeOptions::none(), then the standalone
//               odt_optimize_mesh / lloyd_optimize_mesh / perturb_mesh /
//               exude_mesh (the first exudation, when both the perturber
//               and the exuder run, is exude_mesh at the perturber's bound,
//               as make_mesh does), each timed (wall time of the call, which also
//               rebuilds the triangulation from the mesh; the optimizer's own
//               seconds are printed as <name>_report_seconds) and the mesh
//               measured after each.
// The optimizer options left unset keep Tessa's defaults (include/tessa/
// options.hpp). While the optimizers are not built, an optimizer that throws
// tessa::Error, or a make_mesh that runs none of those enabled, makes the line
// say optimize=not_available, with the refinement figures still measured (when
// make_mesh throws, by a second, refinement-only make_mesh).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "bench_optimize.hpp"
#include "optimize/quality.hpp"
#include "tessa/shapes.hpp"
#include "tessa/tessa.hpp"

namespace {

using tessa_bench::Case;
using tessa_bench::StageResult;

tessa_bench::DihedralStats mesh_dihedral_stats(const tessa::Mesh& mesh) {
  tessa_bench::DihedralStats stats;
  for (const auto& t : mesh.tetrahedra) {
    std::array<tessa_bench::Coords, 4> p;
    for (int i = 0; i < 4; ++i) {
      const tessa::Vec3& v = mesh.vertices[t[i]];
      p[i] = {v.x, v.y, v.z};
    }
    stats.add(p);
  }
  return stats;
}

// The largest difference (degrees) between the bench's dihedral angles and
// Tessa's tet_quality over the mesh: 0 unless the two formulas drifted apart.
double quality_check(const tessa::Mesh& mesh) {
  double worst = 0;
  for (const auto& t : mesh.tetrahedra) {
    const auto& v = mesh.vertices;
    const tessa::optimize::TetQuality q =
        tessa::optimize::tet_quality(v[t[0]], v[t[1]], v[t[2]], v[t[3]]);
    const std::array<double, 6> a =
        tessa_bench::dihedral_angles({{{v[t[0]].x, v[t[0]].y, v[t[0]].z},
                                       {v[t[1]].x, v[t[1]].y, v[t[1]].z},
                                       {v[t[2]].x, v[t[2]].y, v[t[2]].z},
                                       {v[t[3]].x, v[t[3]].y, v[t[3]].z}}});
    for (int i = 0; i < 6; ++i) worst = std::max(worst, std::fabs(a[i] - q.dihedral[i]));
  }
  return worst;
}

// Tessa's built-in torus_sphere, after checking that it is the pair of
// functions and the bounding sphere the CGAL side meshes.
std::unique_ptr<tessa::Domain> torus_sphere_domain() {
  const tessa::Shape* shape = tessa::find_shape("torus_sphere");
  if (!shape || shape->functions.size() != 2 || !shape->sign_vectors.empty() ||
      shape->sphere.radius != tessa_bench::kTorusSphereBoundingRadius ||
      squared_norm(shape->sphere.center) != 0)
    throw std::runtime_error("the built-in torus_sphere is not the benchmark's case");
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      for (int k = 0; k <= 20; ++k) {
        const tessa::Vec3 p{-2.5 + 0.25 * i, -2.5 + 0.25 * j, -2.5 + 0.25 * k};
        const double scale = 1 + squared_norm(p) * squared_norm(p);
        for (int f = 0; f < 2; ++f)
          if (std::fabs(shape->functions[f](p) -
                        tessa_bench::torus_sphere_function(f, p.x, p.y, p.z)) > 1e-12 * scale)
            throw std::runtime_error("function " + std::to_string(f) +
                                     " of the built-in torus_sphere differs from the benchmark's");
      }
  return tessa::make_shape_domain(*shape, tessa_bench::kTorusSphereRelativeError);
}

std::unique_ptr<tessa::Domain> make_domain(Case c) {
  if (c == Case::torus_sphere) return torus_sphere_domain();
  return tessa::make_implicit_domain(
      [](const tessa::Vec3& p) {
        return tessa_bench::shape_function(tessa_bench::Shape::sphere, p.x, p.y, p.z);
      },
      tessa::BoundingSphere{{0, 0, 0}, tessa_bench::kBoundingRadius}, tessa_bench::kRelativeError);
}

tessa::OptimizeOptions optimize_options(const tessa_bench::OptimizeBenchOptions& o) {
  tessa::OptimizeOptions t;
  t.odt.enabled = o.odt;
  t.lloyd.enabled = o.lloyd;
  t.perturb.enabled = o.perturb;
  t.exude.enabled = o.exude;
  t.exude.pre_exude = o.pre_exude;
  auto set = [](double& field, double value) {
    if (value != tessa_bench::kUnset) field = value;
  };
  set(t.perturb.sliver_bound, o.perturb_sliver_bound);
  set(t.perturb.time_limit, o.perturb_time_limit);
  set(t.exude.sliver_bound, o.exude_sliver_bound);
  set(t.exude.time_limit, o.exude_time_limit);
  return t;
}

void not_available(tessa_bench::OptimizeResult& r, const std::string& why) {
  r.optimize = "not_available";
  std::fprintf(stderr, "bench_mesh_optimize: optimize: not available (%s)\n", why.c_str());
}

struct Run {
  const tessa_bench::OptimizeBenchOptions& options;
  const tessa::Domain& domain;
  const tessa::MeshCriteria& criteria;
  tessa_bench::OptimizeResult& r;
  std::string extra;

  tessa::Mesh refine_only(double& seconds) const {
    tessa::MeshOptions mo;  // threads: TESSA_NUM_THREADS (run_mesh_optimize.sh sets 1)
    mo.optimize = tessa::OptimizeOptions::none();
    const auto t0 = std::chrono::steady_clock::now();
    tessa::Mesh mesh = tessa::make_mesh(domain, criteria, mo);
    seconds = tessa_bench::seconds_since(t0);
    return mesh;
  }

  void record_refinement(const tessa::Mesh& mesh) {
    r.refine_cells = double(mesh.tetrahedra.size());
    r.refine_quality = tessa_bench::Quality(mesh_dihedral_stats(mesh));
  }

  // The default mode: the optimizers inside make_mesh.
  tessa::Mesh in_make_mesh() {
    tessa::MeshOptions mo;
    mo.optimize = optimize_options(options);
    tessa::Mesh mesh;
    double seconds = 0;
    try {
      const auto t0 = std::chrono::steady_clock::now();
      mesh = tessa::make_mesh(domain, criteria, mo);
      seconds = tessa_bench::seconds_since(t0);
    } catch (const tessa::Error& e) {
      not_available(r, std::string("make_mesh: ") + e.what());
      mesh = refine_only(r.refine_seconds);
      record_refinement(mesh);
      return mesh;
    }
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "make_mesh_seconds=%.6f mesh_refine_seconds=%.6f mesh_optimize_seconds=%.6f "
                  "mesh_total_seconds=%.6f",
                  seconds, mesh.times.refine, mesh.times.optimize, mesh.times.total);
    extra += buf;
    r.refine_seconds = seconds - mesh.times.optimize;
    r.optimize = "ok";
    for (const tessa::OptimizerReport& rep : mesh.optimization) {
      StageResult* st = stage(rep.name == "pre-exude" ? "pre_exude" : rep.name);
      if (!st) continue;
      st->ran = true;
      st->seconds = rep.seconds;
      st->stop = tessa::to_string(rep.stop);
      st->after.min_dihedral = rep.min_dihedral_after;
      if (std::isnan(r.refine_quality.min_dihedral))
        r.refine_quality.min_dihedral = rep.min_dihedral_before;
    }
    for (const auto& [name, st] : stages())
      if (st->enabled && !st->ran) not_available(r, "make_mesh ran no " + std::string(name));
    if (r.optimize == "ok") r.optimize_seconds = mesh.times.optimize;
    // No optimizer ran: the mesh is the refinement's.
    if (mesh.optimization.empty()) record_refinement(mesh);
    return mesh;
  }

  // --separate: make_mesh without optimization, then the standalone optimizers.
  tessa::Mesh standalone() {
    tessa::Mesh mesh = refine_only(r.refine_seconds);
    record_refinement(mesh);
    const tessa::OptimizeOptions o = optimize_options(options);
    r.optimize = "ok";
    r.optimize_seconds = 0;
    double pre_exude_seconds = 0;
    for (const auto& [name, st] : stages()) {
      if (!st->enabled) continue;
      const std::string n = name;
      try {
        const auto t0 = std::chrono::steady_clock::now();
        // The first exudation as make_mesh runs it: at the perturber's
        // bound, sharing the exuder's time limit with the last one.
        tessa::ExuderOptions first = o.exude, last = o.exude;
        if (o.perturb.sliver_bound > 0) first.sliver_bound = o.perturb.sliver_bound;
        if (r.pre_exude.ran && o.exude.time_limit > 0)
          last.time_limit = std::max(o.exude.time_limit - pre_exude_seconds, 1e-9);
        const tessa::OptimizerReport rep =
            n == "odt"         ? tessa::odt_optimize_mesh(mesh, domain, o.odt)
            : n == "lloyd"     ? tessa::lloyd_optimize_mesh(mesh, domain, o.lloyd)
            : n == "pre_exude" ? tessa::exude_mesh(mesh, domain, first)
            : n == "perturb"   ? tessa::perturb_mesh(mesh, domain, o.perturb)
                               : tessa::exude_mesh(mesh, domain, last);
        if (n == "pre_exude") pre_exude_seconds = rep.seconds;
        st->seconds = tessa_bench::seconds_since(t0);
        st->ran = true;
        st->stop = tessa::to_string(rep.stop);
        st->after = tessa_bench::Quality(mesh_dihedral_stats(mesh));
        r.optimize_seconds += st->seconds;
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s_report_seconds=%.6f", extra.empty() ? "" : " ",
                      n.c_str(), rep.seconds);
        extra += buf;
      } catch (const tessa::Error& e) {
        not_available(r, e.what());
      }
    }
    if (r.optimize != "ok") r.optimize_seconds = tessa_bench::kNa;
    return mesh;
  }

  StageResult* stage(const std::string& name) {
    for (const auto& [n, st] : stages())
      if (name == n) return st;
    return nullptr;
  }
  std::array<std::pair<const char*, StageResult*>, 5> stages() {
    return {{{"odt", &r.odt},
             {"lloyd", &r.lloyd},
             {"pre_exude", &r.pre_exude},
             {"perturb", &r.perturb},
             {"exude", &r.exude}}};
  }
};

}  // namespace

int main(int argc, char** argv) {
  const tessa_bench::OptimizeBenchOptions options =
      tessa_bench::parse_optimize_options(argc, argv, tessa_bench::Program::tessa);
  const tessa_bench::CaseCriteria& k = options.criteria;

  tessa_bench::OptimizeResult r;
  r.lib = "tessa";
  r.mode = options.separate ? "separate" : "make_mesh";
  r.options = options;
  r.odt.enabled = options.optimize && options.odt;
  r.lloyd.enabled = options.optimize && options.lloyd;
  r.perturb.enabled = options.optimize && options.perturb;
  r.exude.enabled = options.optimize && options.exude;
  r.pre_exude.enabled = r.perturb.enabled && r.exude.enabled && options.pre_exude;

  try {
    const std::unique_ptr<tessa::Domain> domain = make_domain(options.mesh_case);
    tessa::MeshCriteria criteria;
    criteria.facet.angle = k.facet_angle;
    criteria.facet.size = k.facet_size;
    if (k.facet_distance > 0) criteria.facet.distance = k.facet_distance;
    criteria.cell.radius_edge_ratio = k.radius_edge;
    criteria.cell.size = k.cell_size;

    Run run{options, *domain, criteria, r, {}};
    tessa::Mesh mesh;
    if (!options.optimize) {
      mesh = run.refine_only(r.refine_seconds);
      run.record_refinement(mesh);
    } else {
      mesh = options.separate ? run.standalone() : run.in_make_mesh();
    }

    r.vertices = mesh.vertices.size();
    r.complex_vertices =
        tessa_bench::count_used_vertices(mesh.vertices.size(), mesh.tetrahedra, mesh.triangles);
    r.cells = mesh.tetrahedra.size();
    r.quality = mesh_dihedral_stats(mesh);

    const tessa::OptimizeOptions o = optimize_options(options);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%sperturb_time_limit=%g perturb_sliver_bound=%g exude_time_limit=%g "
                  "exude_sliver_bound=%g facets=%zu quality_check_max_diff=%.3g refine_stop=%s",
                  run.extra.empty() ? "" : " ", o.perturb.time_limit, o.perturb.sliver_bound,
                  o.exude.time_limit, o.exude.sliver_bound, mesh.triangles.size(),
                  quality_check(mesh), tessa::to_string(mesh.stop_reason));
    std::string extra = run.extra + buf;
    if (!options.out.empty()) {
      tessa::write_medit(options.out, mesh);
      extra += " out=" + options.out;
    }
    tessa_bench::print_optimize_result(r, extra);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_mesh_optimize: %s\n", e.what());
    return 2;
  }
}
