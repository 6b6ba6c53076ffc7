// Reading input files and quoting their bytes (io layer): see file_text.hpp.
#include "io/file_text.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include "tessa/error.hpp"

namespace tessa::io {

std::string read_context(const std::string& path) {
  return "cannot read '" + path + "'";
}

// The whole file; InputError when it cannot be opened or read. A regular file
// comes in one read into a buffer that is not cleared first (a million
// tetrahedra are some 40 MB); anything else (a pipe) in pieces.
FileText slurp(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    throw InputError(read_context(path) + ": cannot open (" +
                     std::generic_category().message(errno) + ")");
  }
  FileText text;
  struct stat st {};
  if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode)) {
    text.data = std::make_unique_for_overwrite<char[]>(size_t(st.st_size));
    text.size = std::fread(text.data.get(), 1, size_t(st.st_size), f);
  } else {
    std::string pieces;
    char buf[1 << 16];
    for (size_t n = 0; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) pieces.append(buf, n);
    text.data = std::make_unique_for_overwrite<char[]>(pieces.size());
    std::memcpy(text.data.get(), pieces.data(), pieces.size());
    text.size = pieces.size();
  }
  const int error = std::ferror(f) ? errno : 0;
  std::fclose(f);
  if (error != 0) {
    throw InputError(read_context(path) + ": read failed (" +
                     std::generic_category().message(error) + ")");
  }
  return text;
}

// A token as error messages quote it: its first 40 bytes (a binary file has
// long tokens), each byte that is not printable ASCII as \xNN, so that the
// message stays one printable line (a NUL would also cut what() short).
std::string quoted(std::string_view token) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(1, '\'');
  for (const char c : token.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    if (u > 0x20 && u < 0x7f) {
      out += c;
    } else {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  out.append(token.size() > 40 ? "...'" : "'");
  return out;
}

}  // namespace tessa::io
