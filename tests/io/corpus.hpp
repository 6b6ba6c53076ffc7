// What the reader tests share: the expected one-line messages of a bad-input
// corpus (tests/io/bad_<reader>/expected.tsv) and the message a read throws.
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <fstream>
#include <map>
#include <string>

#include "tessa/error.hpp"

namespace tessa::test {

// dir/expected.tsv: file name -> the message after "cannot read 'PATH': ".
inline std::map<std::string, std::string> expected_messages(const std::string& dir) {
  std::map<std::string, std::string> out;
  std::ifstream in(dir + "/expected.tsv");
  EXPECT_TRUE(in) << dir << "/expected.tsv";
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

}  // namespace tessa::test
