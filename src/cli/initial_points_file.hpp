// The --initial-points file of `tessa mesh` (CLI layer): one point a line,
// "x y z [dimension [index]]", '#' starting a comment, blank lines skipped;
// dimension and index default as in tessa::InitialPoint (2, and 0: the
// domain gives the patch or subdomain).
#pragma once

#include <string>
#include <vector>

#include "tessa/error.hpp"
#include "tessa/options.hpp"

namespace tessa::cli {

struct InitialPointsFile {
  std::string path;
  std::vector<InitialPoint> points;
  std::vector<int> lines;  // the line of each point, from 1
};

// Reads the file. Throws InputError naming the flag, the file and the line:
// a file that cannot be opened or holds no point, a line that is not 3 to 5
// numbers, a dimension or index that is not an integer. The values
// themselves (finite, in the domain, dimension 0..3) are the library's to
// check (check_initial_points_error puts its message in the file's words).
InitialPointsFile read_initial_points(const std::string& path);

// The library's CriteriaError about MeshOptions::initial_points ("point I at
// (x, y, z): what") as an InputError naming the file and the line of point
// I; another error is rethrown as it is.
[[noreturn]] void rethrow_in_file_terms(const CriteriaError& error, const InitialPointsFile& file);

}  // namespace tessa::cli
