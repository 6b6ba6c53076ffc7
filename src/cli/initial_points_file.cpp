// Reading the --initial-points file, and the library's errors about its
// points put in terms of its lines.
#include "initial_points_file.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "flag_names.hpp"

namespace tessa::cli {

namespace {

std::string where(const std::string& path) {
  return flag_name("initial_points") + " '" + path + "'";
}

// The whole token as a number of type T, or false.
template <class T>
bool parse(const std::string& token, T& value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

InitialPointsFile read_initial_points(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(where(path) + ": cannot open (" + std::strerror(errno) + ")");
  InitialPointsFile file;
  file.path = path;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (const size_t hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    std::istringstream words(text);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) tokens.push_back(w);
    if (tokens.empty()) continue;
    const std::string at = where(path) + ": line " + std::to_string(line) + ": ";
    if (tokens.size() < 3 || tokens.size() > 5)
      throw InputError(at + "want 'x y z [dimension [index]]', not " +
                       std::to_string(tokens.size()) + " values");
    InitialPoint p;
    for (int k = 0; k < 3; ++k)
      if (!parse(tokens[k], p.point[k]))
        throw InputError(at + "coordinate '" + tokens[k] + "' is not a number");
    if (tokens.size() > 3 && !parse(tokens[3], p.dimension))
      throw InputError(at + "dimension '" + tokens[3] + "' is not an integer");
    if (tokens.size() > 4 && !parse(tokens[4], p.index))
      throw InputError(at + "index '" + tokens[4] + "' is not an integer");
    file.points.push_back(p);
    file.lines.push_back(line);
  }
  if (in.bad()) throw InputError(where(path) + ": read error (" + std::strerror(errno) + ")");
  if (file.points.empty()) throw InputError(where(path) + ": holds no point");
  return file;
}

void rethrow_in_file_terms(const CriteriaError& error, const InitialPointsFile& file) {
  const std::string& problem = error.problem();
  const std::string lead = "point ";
  size_t index = 0;
  const size_t colon = problem.find(": ");
  if (error.field() == "initial_points" && problem.starts_with(lead) &&
      colon != std::string::npos) {
    const size_t space = problem.find(' ', lead.size());
    const std::string number = problem.substr(lead.size(), space - lead.size());
    if (parse(number, index) && index < file.lines.size())
      throw InputError(where(file.path) + ": line " + std::to_string(file.lines[index]) + ": " +
                       problem.substr(colon + 2));
  }
  throw error;
}

}  // namespace tessa::cli
