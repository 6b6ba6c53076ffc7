// The medit reader on its two corpora: every file of tests/io/bad_medit gives
// exactly the message expected.tsv lists for it (read from the file and parsed
// in memory alike), and every seed of the fuzz target (tests/fuzz/corpus)
// keeps the reader's promise, so the normal and sanitizer builds replay them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "io/medit_reader.hpp"
#include "io/output.hpp"
#include "process.hpp"
#include "tessa/error.hpp"
#include "tessa/io.hpp"

namespace tessa::test {
namespace {

const std::string kBadDir = std::string(TESSA_SOURCE_DIR) + "/tests/io/bad_medit";
const std::string kSeedDir = std::string(TESSA_SOURCE_DIR) + "/tests/fuzz/corpus/medit";

// expected.tsv: file name -> the message after "cannot read 'PATH': ".
std::map<std::string, std::string> expected_messages() {
  std::map<std::string, std::string> out;
  std::ifstream in(kBadDir + "/expected.tsv");
  EXPECT_TRUE(in) << kBadDir << "/expected.tsv";
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t tab = line.find('\t');
    EXPECT_NE(tab, std::string::npos) << "expected.tsv: no tab in '" << line << "'";
    if (tab == std::string::npos) continue;
    EXPECT_TRUE(out.emplace(line.substr(0, tab), line.substr(tab + 1)).second)
        << "expected.tsv lists " << line.substr(0, tab) << " twice";
  }
  return out;
}

// The InputError message of `read`, or why there is none.
template <class F>
std::string error_of(F read) {
  try {
    read();
    return "(read without error)";
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("(not an InputError) ") + e.what();
  }
}

TEST(MeditCorpus, BadFilesGiveTheirMessage) {
  const auto expected = expected_messages();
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
