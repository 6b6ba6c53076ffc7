// What `tessa mesh` and `tessa optimize` print (CLI layer): the list of
// shapes, warnings and notes on stderr, the progress line on a terminal, one
// line per optimizer that ran, and the summary or JSON report on stdout.
#pragma once

#include <string>
#include <vector>

#include "tessa/mesh.hpp"
#include "tessa/options.hpp"
#include "tessa/surface.hpp"

namespace tessa::cli {

// One line per built-in shape on stdout: its name and description.
void print_shape_list();

// One "tessa: warning: ..." line per warning on stderr.
void print_warnings(const std::vector<std::string>& warnings);

// A callback that keeps a progress line on stderr when stderr is a terminal;
// an empty one (no progress shown) when it is not.
ProgressCallback terminal_progress();
// Erases the progress line, when stderr is a terminal.
void clear_terminal_progress();

// A line on stderr when the run stopped before meeting every criterion.
void print_stopped_early(const Mesh& mesh);
// One line on stderr when refinement could not insert some of its points or
// an insertion hid vertices (mesh.refinement; --stats has every count).
void print_refinement_losses(const Mesh& mesh);
// One line on stderr when surface vertices ended on no surface triangle (a
// part thinner than the criteria resolve).
void print_unseen_parts(const Mesh& mesh);

// One line on stderr per optimizer that ran.
void print_optimizer_reports(const Mesh& mesh);

// The report on stdout: the JSON object (`stats`), or a few lines on the mesh
// written to `output` (with the refinement time when the command refined).
// With surfaces, the two-sided distance between the mesh's triangles and them
// too (a line, or the JSON's surface_distance).
void print_summary(const Mesh& mesh, const std::string& output, bool stats, bool refined,
                   const std::vector<TriangleSurface>& surfaces = {});

}  // namespace tessa::cli
