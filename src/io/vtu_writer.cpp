// VTK XML UnstructuredGrid output (io layer), inline binary: each data array is
// base64 of a UInt64 byte count followed by the raw values, in the host's byte
// order (what VTK itself writes without compression; ParaView and meshio read
// it). Cells are the tetrahedra, then the surface triangles, then the curve
// edges (lines), so that one file shows the volume, the boundary/interface
// patches and the feature curves. Corners need no cell: point data
// "dimension" 0 marks them.
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include "io/output.hpp"
#include "tessa/io.hpp"

namespace tessa {
namespace {

constexpr char kBase64Digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// Streams bytes to the file as base64, in chunks, with one padding at the end.
class Base64Stream {
 public:
  explicit Base64Stream(io::OutputFile& out) : out_(out) {}

  template <class T>
  void add(T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    for (unsigned char b : raw) {
      in_[used_++] = b;
      if (used_ == in_.size()) encode();
    }
  }

  void finish() { encode(); }

 private:
  // Encodes the buffered bytes; a partial last group (only at finish, since
  // the buffer holds a multiple of 3) is padded with '='.
  void encode() {
    std::array<char, kChunk / 3 * 4> text;
    size_t n = 0, i = 0;
    for (; i + 3 <= used_; i += 3) {
      const uint32_t w = uint32_t(in_[i]) << 16 | uint32_t(in_[i + 1]) << 8 | in_[i + 2];
      text[n++] = kBase64Digits[w >> 18];
      text[n++] = kBase64Digits[(w >> 12) & 63];
      text[n++] = kBase64Digits[(w >> 6) & 63];
      text[n++] = kBase64Digits[w & 63];
    }
    if (i < used_) {
      const bool two = i + 2 == used_;
      const uint32_t w = uint32_t(in_[i]) << 16 | (two ? uint32_t(in_[i + 1]) << 8 : 0);
      text[n++] = kBase64Digits[w >> 18];
      text[n++] = kBase64Digits[(w >> 12) & 63];
      text[n++] = two ? kBase64Digits[(w >> 6) & 63] : '=';
      text[n++] = '=';
    }
    out_.put(std::string_view(text.data(), n));
    used_ = 0;
  }

  static constexpr size_t kChunk = 3 * 4096;
  io::OutputFile& out_;
  std::array<unsigned char, kChunk> in_{};
  size_t used_ = 0;
};

template <class T>
constexpr const char* vtk_type() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  if constexpr (std::is_same_v<T, int32_t>) return "Int32";
  if constexpr (std::is_same_v<T, int64_t>) return "Int64";
  if constexpr (std::is_same_v<T, uint8_t>) return "UInt8";
}

// One <DataArray> of `count` tuples of `components` values of type T; `emit`
// adds them to the stream in order.
template <class T, class Emit>
void data_array(io::OutputFile& out, const char* name, int components, size_t count, Emit emit) {
  out.put("        <DataArray type=\"").put(vtk_type<T>()).put('"');
  if (name) out.put(" Name=\"").put(name).put('"');
  if (components > 1) out.put(" NumberOfComponents=\"").put(components).put('"');
  out.put(" format=\"binary\">\n          ");
  Base64Stream stream(out);
  stream.add(uint64_t(count) * uint64_t(components) * sizeof(T));
  emit([&stream](T value) { stream.add(value); });
  stream.finish();
  out.put("\n        </DataArray>\n");
}

// Connectivity and offsets in the index type T (Int32 when it is enough).
template <class T>
void cell_arrays(io::OutputFile& out, const Mesh& mesh) {
  const size_t nt = mesh.tetrahedra.size(), nf = mesh.triangles.size(), ne = mesh.edges.size();
  data_array<T>(out, "connectivity", 1, 4 * nt + 3 * nf + 2 * ne, [&](auto add) {
    for (const auto& t : mesh.tetrahedra)
      for (uint32_t v : t) add(T(v));
    for (const auto& f : mesh.triangles)
      for (uint32_t v : f) add(T(v));
    for (const auto& e : mesh.edges)
      for (uint32_t v : e) add(T(v));
  });
  data_array<T>(out, "offsets", 1, nt + nf + ne, [&](auto add) {
    for (size_t i = 1; i <= nt; ++i) add(T(4 * i));
    for (size_t i = 1; i <= nf; ++i) add(T(4 * nt + 3 * i));
    for (size_t i = 1; i <= ne; ++i) add(T(4 * nt + 3 * nf + 2 * i));
  });
}

}  // namespace

void write_vtu(const std::string& path, const Mesh& mesh) {
  io::check_mesh(mesh, io::write_context(path));
  const size_t nv = mesh.vertices.size(), nt = mesh.tetrahedra.size(), nf = mesh.triangles.size(),
               ne = mesh.edges.size(), nc = nt + nf + ne;
  constexpr uint8_t kVtkTetra = 10, kVtkTriangle = 5, kVtkLine = 3;

  io::OutputFile out(path);
  out.put(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"");
  out.put(std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
  out.put("\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"");
  out.put(nv).put("\" NumberOfCells=\"").put(nc).put("\">\n");

  out.put("      <PointData>\n");
  data_array<int32_t>(out, "dimension", 1, nv, [&](auto add) {
    for (size_t v = 0; v < nv; ++v) add(io::vertex_dimension(mesh, v));
  });
  data_array<int32_t>(out, "feature_index", 1, nv, [&](auto add) {
    for (size_t v = 0; v < nv; ++v) add(io::vertex_index(mesh, v));
  });
  out.put("      </PointData>\n");

  // Labels that do not apply to a cell kind are 0: a triangle's "subdomain",
  // a tetrahedron's "patch", a line's both, and "curve" (only written when
  // there are lines) for tetrahedra and triangles.
  out.put("      <CellData>\n");
  data_array<int32_t>(out, "subdomain", 1, nc, [&](auto add) {
    for (int32_t s : mesh.tetrahedron_subdomain) add(s);
    for (size_t i = 0; i < nf + ne; ++i) add(0);
  });
  data_array<int32_t>(out, "patch", 1, nc, [&](auto add) {
    for (size_t i = 0; i < nt; ++i) add(0);
    for (int32_t p : mesh.triangle_patch) add(p);
    for (size_t i = 0; i < ne; ++i) add(0);
  });
  if (ne != 0) {
    data_array<int32_t>(out, "curve", 1, nc, [&](auto add) {
      for (size_t i = 0; i < nt + nf; ++i) add(0);
      for (int32_t c : mesh.edge_curve) add(c);
    });
  }
  out.put("      </CellData>\n");

  out.put("      <Points>\n");
  data_array<double>(out, "coordinates", 3, nv, [&](auto add) {
    for (const Vec3& p : mesh.vertices) {
      add(p.x);
      add(p.y);
      add(p.z);
    }
  });
  out.put("      </Points>\n");

  out.put("      <Cells>\n");
  constexpr uint64_t kInt32Max = uint64_t(std::numeric_limits<int32_t>::max());
  if (nv <= kInt32Max && 4 * uint64_t(nt) + 3 * uint64_t(nf) + 2 * uint64_t(ne) <= kInt32Max) {
    cell_arrays<int32_t>(out, mesh);
  } else {
    cell_arrays<int64_t>(out, mesh);
  }
  data_array<uint8_t>(out, "types", 1, nc, [&](auto add) {
    for (size_t i = 0; i < nt; ++i) add(kVtkTetra);
    for (size_t i = 0; i < nf; ++i) add(kVtkTriangle);
    for (size_t i = 0; i < ne; ++i) add(kVtkLine);
  });
  out.put("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  out.close();
}

}  // namespace tessa
