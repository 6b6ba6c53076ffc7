// libFuzzer target of the four surface readers (io layer): the fuzzer's bytes
// go to io::parse_off, parse_stl, parse_obj and parse_ply in memory, each of
// which must keep the promise of include/tessa/surface.hpp: a sound
// TriangleSurface, or an InputError of one printable line naming the input.
// What they read then goes through diagnose_surface and repair_surface.
// Anything else is a finding: this target aborts, and sanitizer reports,
// crashes and hangs end the run anyway.
//
// One target for the four rather than one each: every input is a file of
// some format, so the seeds (tests/fuzz/corpus/surface, tests/io/bad_surface)
// are plain files with no selector byte, a mutation that turns an OBJ into
// something PLY finds interesting is not lost, and the CI pays one build and
// one time slot. Each reader is linear in the input, so four parses an input
// cost little.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "io/surface_reader.hpp"
#include "tessa/error.hpp"
#include "tessa/surface.hpp"

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "surface_fuzz: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// "cannot read 'NAME': WHAT", WHAT printable ASCII and not empty: the
// command prints it as its one line, and what() is a C string.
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

void check_surface(const tessa::TriangleSurface& s, const std::string& name) {
  if (s.patch.size() != s.triangles.size()) finding(name + ": patch and triangles differ in size");
  for (const tessa::Vec3& p : s.points) {
    if (!tessa::is_finite(p)) finding(name + ": a non-finite point");
  }
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& f = s.triangles[t];
    for (const uint32_t v : f) {
      if (v >= s.points.size()) finding(name + ": a vertex index out of range");
    }
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) finding(name + ": a repeated vertex");
    if (s.patch[t] < 1) finding(name + ": a patch below 1");
  }
}

// The checks and the repair on what the reader returned (small surfaces:
// a fan's pairs are quadratic): no exception but LimitError, and repair
// keeps its promise (nothing repairable left but an unorientable piece's
// edges).
void check_diagnosis(const tessa::TriangleSurface& s, const std::string& name) {
  if (s.triangles.size() > 4096) return;
  try {
    const tessa::SurfaceDiagnosis d = tessa::diagnose_surface(s);
    (void)tessa::describe_faults(d, true);
    tessa::TriangleSurface fixed = s;
    const tessa::SurfaceRepair r = tessa::repair_surface(fixed);
    (void)r.summary();
    const tessa::SurfaceDiagnosis after = tessa::diagnose_surface(fixed);
    if (after.coincident_vertices.count || after.repeated_index_triangles.count ||
        after.degenerate_triangles.count || after.duplicate_triangles.count ||
        (after.inconsistent_edges.count && !r.unorientable_components)) {
      finding(name + ": repair left something repairable: " + tessa::describe_faults(after, false));
    }
  } catch (const tessa::LimitError&) {
  } catch (const std::exception& e) {
    finding(name + ": checks threw: " + e.what());
  }
}

template <class Parse>
void run(Parse parse, std::string_view bytes, const std::string& name) {
  tessa::TriangleSurface s;
  try {
    s = parse(bytes, name);
  } catch (const tessa::InputError& e) {
    check_message(e.what(), name);
    return;
  } catch (const std::exception& e) {
    finding(name + ": an exception other than InputError: " + e.what());
  } catch (...) {
    finding(name + ": a non-standard exception");
  }
  check_surface(s, name);
  check_diagnosis(s, name);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  run(tessa::io::parse_off, bytes, "fuzz.off");
  run(tessa::io::parse_stl, bytes, "fuzz.stl");
  run(tessa::io::parse_obj, bytes, "fuzz.obj");
  run(tessa::io::parse_ply, bytes, "fuzz.ply");
  return 0;
}
