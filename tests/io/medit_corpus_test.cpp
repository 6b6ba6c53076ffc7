// The medit reader on its two corpora: every file of tests/io/bad_medit gives
// exactly the message expected.tsv lists for it (read from the file and parsed
// in memory alike), and every seed of the fuzz target (tests/fuzz/corpus)
// keeps the reader's promise, so the normal and sanitizer builds replay them.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "corpus.hpp"
#include "io/medit_reader.hpp"
#include "io/output.hpp"
#include "process.hpp"
#include "tessa/error.hpp"
#include "tessa/io.hpp"

namespace tessa::test {
namespace {

const std::string kBadDir = std::string(TESSA_SOURCE_DIR) + "/tests/io/bad_medit";
const std::string kSeedDir = std::string(TESSA_SOURCE_DIR) + "/tests/fuzz/corpus/medit";

TEST(MeditCorpus, BadFilesGiveTheirMessage) {
  const auto expected = expected_messages(kBadDir);
  EXPECT_GE(expected.size(), 20u);
  for (const auto& [name, message] : expected) {
    const std::string path = kBadDir + "/" + name;
    ASSERT_TRUE(std::filesystem::is_regular_file(path)) << "expected.tsv lists a missing " << name;
    EXPECT_EQ(error_of([&] { read_medit(path); }), "cannot read '" + path + "': " + message)
        << name;
    const std::string text = read_text(path);
    EXPECT_EQ(error_of([&] { io::parse_medit(text, name); }),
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

TEST(MeditCorpus, FuzzSeedsKeepThePromise) {
  size_t meshes = 0, errors = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSeedDir)) {
    const std::string path = entry.path().string();
    try {
      const Mesh m = read_medit(path);
      ++meshes;
      EXPECT_NO_THROW(io::check_mesh(m, path)) << path;
      EXPECT_EQ(m.vertex_dimension.size(), m.vertices.size()) << path;
      EXPECT_EQ(m.vertex_weight.size(), m.vertices.size()) << path;
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind("cannot read '" + path + "': line ", 0), 0u)
          << e.what();
    }
  }
  // Mostly valid files, a few damaged ones.
  EXPECT_GE(meshes, 8u);
  EXPECT_GE(errors, 2u);
}

}  // namespace
}  // namespace tessa::test
