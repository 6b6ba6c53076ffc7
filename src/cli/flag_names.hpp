// The one table from the library's parameter names to the flags of the
// `tessa` command (CLI layer): `odt.convergence` is `--odt-convergence`,
// `facet_size` is `--facet-size`. The flag definitions take their names from
// it, so that a library message naming a parameter can be put in the
// command's words with the same table.
#pragma once

#include <string>
#include <string_view>

namespace tessa::cli {

// The flag that sets the library parameter `name`, as the library's messages
// name it: a criterion by the manual's name ("facet_size",
// "cell_radius_edge_ratio"), a field of MeshOptions ("max_vertices"), an
// optimizer parameter as optimizer.field ("odt.convergence",
// "perturb.sliver_bound"). Only parameters with a value are listed, not the
// switches that turn an optimizer on or off. Throws InternalError for a name
// that has no flag (a bug of the command).
std::string flag_name(std::string_view name);

// A library error's field in the command's words: the flag, or the field
// itself when no flag sets it.
std::string flag_or_field(std::string_view name);

}  // namespace tessa::cli
