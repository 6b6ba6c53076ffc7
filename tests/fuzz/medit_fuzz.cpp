// libFuzzer target of the medit reader (io layer): the fuzzer's bytes go to
// io::parse_medit in memory, and the reader must keep its promise
// (include/tessa/io.hpp): a consistent Mesh, or an InputError whose one-line
// message names the input and the line. Anything else is a finding: this
// target aborts, and sanitizer reports, crashes and hangs end the run anyway.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "io/medit_reader.hpp"
#include "io/output.hpp"
#include "tessa/error.hpp"

namespace {

const std::string kName = "fuzz.mesh";

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "medit_fuzz: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// "cannot read 'fuzz.mesh': line N: WHAT", WHAT printable ASCII: the
// command prints it as its one line, and what() is a C string (a NUL inside
// would cut it short).
void check_message(const std::string& message) {
  const std::string prefix = "cannot read '" + kName + "': line ";
  if (message.compare(0, prefix.size(), prefix) != 0) {
    finding("InputError without the name and line: " + message);
  }
  size_t i = prefix.size();
  while (i < message.size() && message[i] >= '0' && message[i] <= '9') ++i;
  if (i == prefix.size() || message.compare(i, 2, ": ") != 0 || i + 2 == message.size()) {
    finding("InputError without a line number and a reason: " + message);
  }
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7e) finding("InputError message with a non-printable byte: " + message);
  }
}

// What read_medit promises of a mesh it returns, beyond io::check_mesh.
void check_mesh_promises(const tessa::Mesh& m) {
  try {
    tessa::io::check_mesh(m, "parsed mesh");
  } catch (const tessa::Error& e) {
    finding(std::string("the mesh fails check_mesh: ") + e.what());
  }
  const size_t nv = m.vertices.size();
  if (m.vertex_weight.size() != nv || m.vertex_dimension.size() != nv ||
      m.vertex_index.size() != nv) {
    finding("vertex arrays of different sizes");
  }
  for (size_t v = 0; v < nv; ++v) {
    if (m.vertex_dimension[v] < 0 || m.vertex_dimension[v] > 3) finding("bad vertex dimension");
    if (m.vertex_weight[v] != 0) finding("a vertex weight is not 0");
  }
  for (size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& q = m.tetrahedra[t];
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) {
        if (q[a] == q[b]) finding("a tetrahedron with a repeated vertex");
      }
    }
    if (m.tetrahedron_subdomain[t] < 1) finding("a tetrahedron with a subdomain below 1");
  }
  for (const auto& sides : m.triangle_sides) {
    if (sides[0] < sides[1]) finding("a triangle not seen from its larger side");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tessa::Mesh mesh;
  try {
    mesh = tessa::io::parse_medit(text, kName);
  } catch (const tessa::InputError& e) {
    check_message(e.what());
    return 0;
  } catch (const std::exception& e) {
    finding(std::string("an exception other than InputError: ") + e.what());
  } catch (...) {
    finding("a non-standard exception");
  }
  check_mesh_promises(mesh);
  return 0;
}
