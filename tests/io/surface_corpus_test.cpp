// The surface readers on their two corpora: every file of tests/io/bad_surface
// gives exactly the message expected.tsv lists for it (read from the file
// and parsed in memory alike), and every seed of the fuzz target
// (tests/fuzz/corpus/surface) keeps the readers' promise, so the normal and
// sanitizer builds replay them.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "corpus.hpp"
#include "io/surface_reader.hpp"
#include "process.hpp"
#include "tessa/error.hpp"
#include "tessa/surface.hpp"

namespace tessa::test {
namespace {

const std::string kBadDir = std::string(TESSA_SOURCE_DIR) + "/tests/io/bad_surface";
const std::string kSeedDir = std::string(TESSA_SOURCE_DIR) + "/tests/fuzz/corpus/surface";

// The in-memory reader of the file's format.
TriangleSurface parse_by_extension(const std::string& text, const std::string& name) {
  const std::string ext = std::filesystem::path(name).extension().string();
  if (ext == ".off") return io::parse_off(text, name);
  if (ext == ".stl") return io::parse_stl(text, name);
  if (ext == ".obj") return io::parse_obj(text, name);
  if (ext == ".ply") return io::parse_ply(text, name);
  ADD_FAILURE() << name << ": no reader for this extension";
  return {};
}

// What every reader promises of a surface it returns.
void expect_sound(const TriangleSurface& s, const std::string& path) {
  ASSERT_EQ(s.patch.size(), s.triangles.size()) << path;
  for (const Vec3& p : s.points) EXPECT_TRUE(is_finite(p)) << path;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& f = s.triangles[t];
    for (uint32_t v : f) EXPECT_LT(v, s.points.size()) << path;
    EXPECT_TRUE(f[0] != f[1] && f[1] != f[2] && f[0] != f[2]) << path << " triangle " << t;
    EXPECT_GE(s.patch[t], 1) << path;
  }
}

TEST(SurfaceCorpus, BadFilesGiveTheirMessage) {
  const auto expected = expected_messages(kBadDir);
  EXPECT_GE(expected.size(), 40u);
  for (const auto& [name, message] : expected) {
    const std::string path = kBadDir + "/" + name;
    ASSERT_TRUE(std::filesystem::is_regular_file(path)) << "expected.tsv lists a missing " << name;
    EXPECT_EQ(error_of([&] { read_surface(path); }), "cannot read '" + path + "': " + message)
        << name;
    const std::string text = read_text(path);
    EXPECT_EQ(error_of([&] { parse_by_extension(text, name); }),
              "cannot read '" + name + "': " + message)
        << name;
  }
  // A bad input added to the folder without its message is caught here.
  for (const auto& entry : std::filesystem::directory_iterator(kBadDir)) {
    const std::string name = entry.path().filename().string();
    if (name != "expected.tsv") {
      EXPECT_TRUE(expected.count(name)) << name << " is not in expected.tsv";
    }
  }
}

TEST(SurfaceCorpus, FuzzSeedsKeepThePromise) {
  size_t surfaces = 0, errors = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSeedDir)) {
    const std::string path = entry.path().string();
    try {
      expect_sound(read_surface(path), path);
      ++surfaces;
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind("cannot read '" + path + "': ", 0), 0u) << e.what();
    }
  }
  // Mostly valid files, a few damaged ones.
  EXPECT_GE(surfaces, 8u);
  EXPECT_GE(errors, 2u);
}

}  // namespace
}  // namespace tessa::test
