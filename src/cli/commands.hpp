// The subcommands of `tessa` (CLI layer): each adds itself and its flags to
// the app, and returns what runs it once the command line is parsed.
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace tessa::cli {

struct Subcommand {
  CLI::App* command;         // converts to true when it was given
  std::function<int()> run;  // the work on the parsed flags: the exit status, or throws
};

// `tessa mesh`: meshes a built-in shape or implicit functions, writes the mesh.
Subcommand add_mesh_command(CLI::App& app);

// `tessa optimize`: runs the optimizers on a .mesh file made for a domain.
Subcommand add_optimize_command(CLI::App& app);

}  // namespace tessa::cli
