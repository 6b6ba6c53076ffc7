// Reading an input file in one piece, and quoting its bytes in error messages
// (io layer, private): shared by the medit and the surface readers, so that
// every reader opens files and names bad tokens the same way.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace tessa::io {

// "cannot read 'PATH'": how every reader's InputError starts.
std::string read_context(const std::string& path);

// A whole file's bytes.
struct FileText {
  std::unique_ptr<char[]> data;
  size_t size = 0;
  std::string_view view() const { return {data.get(), size}; }
};

// The whole file; InputError ("cannot read 'PATH': cannot open (...)" or
// "read failed (...)") when it cannot be opened or read.
FileText slurp(const std::string& path);

// A token as error messages quote it: its first 40 bytes, each byte that is
// not printable ASCII as \xNN, between single quotes ("...'" when cut).
std::string quoted(std::string_view token);

}  // namespace tessa::io
