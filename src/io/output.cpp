// Buffered output file and the pre-write mesh check (see output.hpp).
#include "io/output.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

#include "tessa/error.hpp"

namespace tessa::io {
namespace {

constexpr size_t kBufferSize = size_t(1) << 20;

[[noreturn]] void bad_mesh(const std::string& context, const std::string& what) {
  throw InputError(context + ": " + what);
}

template <size_t N>
void check_indices(const std::vector<std::array<uint32_t, N>>& elements, size_t num_vertices,
                   const char* kind, const std::string& context) {
  for (size_t i = 0; i < elements.size(); ++i) {
    for (uint32_t v : elements[i]) {
      if (v >= num_vertices) {
        bad_mesh(context, std::string(kind) + " " + std::to_string(i) + " has vertex " +
                              std::to_string(v) + " but the mesh has " +
                              std::to_string(num_vertices) + " vertices");
      }
    }
  }
}

void check_size(size_t size, size_t expected, const char* array, const char* elements,
                const std::string& context) {
  if (size != expected) {
    bad_mesh(context, std::string(array) + " has " + std::to_string(size) + " entries for " +
                          std::to_string(expected) + " " + elements);
  }
}

}  // namespace

OutputFile::OutputFile(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) fail("cannot open for writing", errno);
  buffer_.resize(kBufferSize);
}

OutputFile::~OutputFile() {
  if (file_) std::fclose(file_);  // only after an error: close() was not reached
}

OutputFile& OutputFile::put(std::string_view s) {
  if (s.size() > buffer_.size() - used_) {
    flush();
    if (s.size() > buffer_.size()) return bytes(s.data(), s.size());
  }
  std::memcpy(buffer_.data() + used_, s.data(), s.size());
  used_ += s.size();
  return *this;
}

OutputFile& OutputFile::put(double value) {
  reserve(32);  // the longest shortest-round-trip double has 24 characters
  used_ = size_t(std::to_chars(buffer_.data() + used_, buffer_.data() + buffer_.size(), value).ptr -
                 buffer_.data());
  return *this;
}

OutputFile& OutputFile::bytes(const void* data, size_t size) {
  if (size <= buffer_.size() - used_) {
    std::memcpy(buffer_.data() + used_, data, size);
    used_ += size;
    return *this;
  }
  flush();
  if (std::fwrite(data, 1, size, file_) != size) fail("write failed", errno);
  return *this;
}

void OutputFile::flush() {
  if (used_ == 0) return;
  if (std::fwrite(buffer_.data(), 1, used_, file_) != used_) fail("write failed", errno);
  used_ = 0;
}

void OutputFile::close() {
  flush();
  if (std::fflush(file_) != 0) fail("write failed", errno);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) fail("write failed", errno);
}

void OutputFile::fail(const char* what, int error) {
  std::string message = write_context(path_) + ": " + what;
  if (error != 0) message += " (" + std::generic_category().message(error) + ")";
  throw InputError(message);
}

void check_mesh(const Mesh& mesh, const std::string& context, bool require_finite) {
  const size_t nv = mesh.vertices.size();
  if (!mesh.vertex_dimension.empty()) {
    check_size(mesh.vertex_dimension.size(), nv, "vertex_dimension", "vertices", context);
  }
  if (!mesh.vertex_index.empty()) {
    check_size(mesh.vertex_index.size(), nv, "vertex_index", "vertices", context);
  }
  check_size(mesh.tetrahedron_subdomain.size(), mesh.tetrahedra.size(), "tetrahedron_subdomain",
             "tetrahedra", context);
  check_size(mesh.triangle_patch.size(), mesh.triangles.size(), "triangle_patch", "triangles",
             context);
  check_size(mesh.triangle_sides.size(), mesh.triangles.size(), "triangle_sides", "triangles",
             context);
  for (size_t v = 0; require_finite && v < nv; ++v) {
    if (!is_finite(mesh.vertices[v])) {
      bad_mesh(context, "vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
  }
  check_size(mesh.edge_curve.size(), mesh.edges.size(), "edge_curve", "edges", context);
  check_indices(mesh.tetrahedra, nv, "tetrahedron", context);
  check_indices(mesh.triangles, nv, "triangle", context);
  check_indices(mesh.edges, nv, "edge", context);
  for (size_t i = 0; i < mesh.edges.size(); ++i) {
    if (mesh.edges[i][0] == mesh.edges[i][1]) {
      bad_mesh(context, "edge " + std::to_string(i) + " joins vertex " +
                            std::to_string(mesh.edges[i][0]) + " to itself");
    }
  }
}

std::vector<uint32_t> corners(const Mesh& mesh) {
  std::vector<uint32_t> out;
  for (size_t v = 0; v < mesh.vertex_dimension.size(); ++v) {
    if (mesh.vertex_dimension[v] == 0) out.push_back(uint32_t(v));
  }
  return out;
}

}  // namespace tessa::io
