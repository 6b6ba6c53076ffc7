// What every mesh writer needs (io layer, private): a buffered output file
// whose errors name the path, locale-independent number formatting that
// round-trips, and the consistency check of a Mesh before it is written.
#pragma once

#include <charconv>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "tessa/mesh.hpp"

namespace tessa::io {

// A file opened for writing. Numbers are formatted with std::to_chars: the
// shortest text that reads back to the same double, whatever the C locale.
// Every failure (open, write, close) throws InputError naming the path; a
// failed write may leave a partial file behind.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  OutputFile& put(std::string_view s);
  OutputFile& put(char c) {
    reserve(1);
    buffer_[used_++] = c;
    return *this;
  }
  template <std::integral T>
  OutputFile& put(T value) {
    reserve(24);
    used_ =
        size_t(std::to_chars(buffer_.data() + used_, buffer_.data() + buffer_.size(), value).ptr -
               buffer_.data());
    return *this;
  }
  OutputFile& put(double value);
  OutputFile& bytes(const void* data, size_t size);

  // Flushes and closes; throws InputError when the data did not reach the file.
  void close();
  const std::string& path() const { return path_; }

 private:
  void reserve(size_t n) {
    if (buffer_.size() - used_ < n) flush();
  }
  void flush();
  [[noreturn]] void fail(const char* what, int error);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  size_t used_ = 0;
};

// Throws InputError, its message starting with `context` (for a writer
// "cannot write 'PATH'"), unless the mesh is consistent: its per-element
// arrays match the elements, every index names a vertex, every edge joins two
// different vertices and (when `require_finite`) every coordinate is finite.
// vertex_dimension and vertex_index may be empty: vertex_dimension() and
// vertex_index() below then read 0, but corners() finds none.
void check_mesh(const Mesh& mesh, const std::string& context, bool require_finite = true);

// The corners, the vertices of dimension 0, in increasing order; none when
// vertex_dimension is empty (a mesh without dimensions has no features).
std::vector<uint32_t> corners(const Mesh& mesh);

// The context of a writer's errors: "cannot write 'PATH'".
inline std::string write_context(const std::string& path) {
  return "cannot write '" + path + "'";
}

// Whether triangle i is on the boundary of the meshed region (one side 0).
inline bool is_boundary_triangle(const Mesh& mesh, size_t i) {
  return mesh.triangle_sides[i][0] == 0 || mesh.triangle_sides[i][1] == 0;
}

inline int32_t vertex_dimension(const Mesh& mesh, size_t v) {
  return mesh.vertex_dimension.empty() ? 0 : mesh.vertex_dimension[v];
}
inline int32_t vertex_index(const Mesh& mesh, size_t v) {
  return mesh.vertex_index.empty() ? 0 : mesh.vertex_index[v];
}

}  // namespace tessa::io
