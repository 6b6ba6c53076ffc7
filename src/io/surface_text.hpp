// What the surface readers share (io layer, private): a cursor over text
// with line numbers for the error messages, and the builder that checks and
// fan-triangulates faces into a TriangleSurface.
#pragma once

#include <array>
#include <cctype>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/file_text.hpp"
#include "tessa/error.hpp"
#include "tessa/surface.hpp"

namespace tessa::io {

// Text as tokens separated by blanks, `comment` (when not 0) starting a
// comment to the end of the line. word() and number() cross line ends;
// line_word() and line_number() stay on the current line, for the formats
// whose records are lines. Errors name the line of the last token read.
class TextCursor {
 public:
  TextCursor(std::string_view text, const std::string& name, char comment)
      : s_(text), name_(name), comment_(comment) {}

  bool at_end() {
    skip_lines();
    return pos_ == s_.size();
  }
  // The next token, empty at the end of the file / of the line.
  std::string_view word() {
    skip_lines();
    return token();
  }
  std::string_view line_word() {
    skip_blanks();
    return token();
  }
  // Past the end of the current line, whatever is left on it.
  void next_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    if (pos_ < s_.size()) {
      ++pos_;
      ++line_;
    }
  }
  // The rest of the current line, blanks trimmed at both ends (a name); the
  // cursor stays before its line end.
  std::string_view rest_of_line() {
    skip_blanks();
    const size_t start = pos_;
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    size_t end = pos_;
    while (end > start && is_blank(s_[end - 1])) --end;
    return s_.substr(start, end - start);
  }

  // The next token as a T (an integer type or double); `what` names it in
  // errors ("vertex 3"). In the line variant, the token must be on the
  // current line.
  template <class T>
  T number(const std::string& what) {
    skip_lines();
    if (pos_ == s_.size()) fail("truncated: the file ends in " + what);
    return parse<T>(token(), what);
  }
  template <class T>
  T line_number(const std::string& what) {
    skip_blanks();
    if (pos_ == s_.size() || s_[pos_] == '\n') fail("truncated: the line ends in " + what);
    return parse<T>(token(), what);
  }

  // The token as a T, or an InputError naming it.
  template <class T>
  T parse(std::string_view t, const std::string& what) const {
    const char* first = t.data();
    const char* const last = t.data() + t.size();
    // from_chars takes no '+', which files do write.
    if (t.size() > 1 && *first == '+' &&
        (std::isdigit(static_cast<unsigned char>(first[1])) || first[1] == '.')) {
      ++first;
    }
    T value{};
    const auto [end, ec] = std::from_chars(first, last, value);
    if (ec == std::errc() && end == last) return value;
    if (ec == std::errc::result_out_of_range) {
      fail("number out of range " + quoted(t) + " in " + what);
    }
    fail("bad number " + quoted(t) + " in " + what);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(read_context(name_) + ": line " + std::to_string(token_line_) + ": " + what);
  }

  size_t line() const { return token_line_; }
  size_t position() const { return pos_; }
  size_t remaining() const { return s_.size() - pos_; }

 private:
  static bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
  }

  std::string_view token() {
    token_line_ = line_;
    const size_t start = pos_;
    while (pos_ < s_.size() && !is_blank(s_[pos_]) && s_[pos_] != '\n' &&
           (comment_ == 0 || s_[pos_] != comment_)) {
      ++pos_;
    }
    return s_.substr(start, pos_ - start);
  }

  void skip_blanks() {
    while (pos_ < s_.size()) {
      if (comment_ != 0 && s_[pos_] == comment_) {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
        return;
      }
      if (!is_blank(s_[pos_])) return;
      ++pos_;
    }
  }

  void skip_lines() {
    for (;;) {
      skip_blanks();
      if (pos_ == s_.size() || s_[pos_] != '\n') return;
      ++pos_;
      ++line_;
    }
  }

  std::string_view s_;
  const std::string& name_;
  char comment_;
  size_t pos_ = 0;
  size_t line_ = 1;
  size_t token_line_ = 1;
};

// Gathers points and faces into a TriangleSurface. Faces come as 0-based
// vertex ids already checked against the points; add_face fan-triangulates
// them and reports the first triangle that repeats a vertex.
class SurfaceBuilder {
 public:
  // Room for about `points` points and `triangles` triangles: the callers
  // bound both by the size of the file first.
  void reserve(size_t points, size_t triangles) {
    s_.points.reserve(points);
    s_.triangles.reserve(triangles);
    s_.patch.reserve(triangles);
  }

  void add_point(Vec3 p) { s_.points.push_back(p); }
  size_t points() const { return s_.points.size(); }
  size_t triangles() const { return s_.triangles.size(); }

  // The face v[0] ... v[n-1] (n >= 3) as the triangles (v0, vi, vi+1), each
  // with this patch. False, with `bad` the triangle, when one repeats a
  // vertex (nothing of the face is then kept).
  bool add_face(const uint32_t* v, size_t n, int patch, std::array<uint32_t, 3>& bad) {
    for (size_t i = 1; i + 1 < n; ++i) {
      const std::array<uint32_t, 3> t{v[0], v[i], v[i + 1]};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        bad = t;
        return false;
      }
    }
    for (size_t i = 1; i + 1 < n; ++i) {
      s_.triangles.push_back({v[0], v[i], v[i + 1]});
      s_.patch.push_back(patch);
    }
    return true;
  }

  TriangleSurface take() { return std::move(s_); }

 private:
  TriangleSurface s_;
};

// "a b c" with each index plus `base` (1 for formats that count from 1), for
// messages about a triangle.
inline std::string triangle_text(const std::array<uint32_t, 3>& t, uint64_t base) {
  return std::to_string(t[0] + base) + " " + std::to_string(t[1] + base) + " " +
         std::to_string(t[2] + base);
}

// "0..N-1" (or "1..N", base 1) for n indices, "(no vertices)" for none.
inline std::string index_range(uint64_t base, uint64_t n) {
  if (n == 0) return "(no vertices)";
  return std::to_string(base) + ".." + std::to_string(base + n - 1);
}

// InputError "cannot read 'NAME': WHAT" (no line: binary formats, or the
// file as a whole).
[[noreturn]] inline void fail_file(const std::string& name, const std::string& what) {
  throw InputError(read_context(name) + ": " + what);
}

}  // namespace tessa::io
