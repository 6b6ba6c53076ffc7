// The `tessa` command (CLI layer, a client of include/tessa/ only): `tessa
// mesh` meshes a built-in shape or implicit functions given as expressions
// and writes the mesh; `tessa optimize` runs the optimizers on a .mesh file.
// This file is the app and its dispatch: an error prints one line and exits
// with status 1, a command line that does not parse with status 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "flag_names.hpp"
#include "tessa/error.hpp"

int main(int argc, char** argv) {
  using namespace tessa::cli;
  try {
    CLI::App app{"Tessa: isotropic tetrahedral meshes by Delaunay refinement"};
    app.set_version_flag("--version", std::string("tessa ") + TESSA_VERSION);
    app.require_subcommand(1);
    const Subcommand commands[] = {add_mesh_command(app), add_optimize_command(app)};
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      // --help and --version print their text; a bad command line, one line
      // and status 2.
      if (e.get_exit_code() == 0) return app.exit(e);
      std::fprintf(stderr, "tessa: %s\n", e.what());
      return 2;
    }
    for (const Subcommand& c : commands) {
      if (*c.command) return c.run();
    }
    return 2;  // not reached: require_subcommand(1) makes the parse fail
  } catch (const tessa::CriteriaError& e) {
    // The library names the parameter its way; the user typed a flag.
    if (e.field().empty())
      std::fprintf(stderr, "tessa: %s\n", e.what());
    else
      std::fprintf(stderr, "tessa: %s %s\n", flag_or_field(e.field()).c_str(), e.problem().c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessa: %s\n", e.what());
    return 1;
  }
}
