// The medit reader's in-memory entry (io layer, private): read_medit loads
// the file and parses it here; the fuzz target (tests/fuzz) and the tests feed
// text directly, without a file.
#pragma once

#include <string>
#include <string_view>

#include "tessa/mesh.hpp"

namespace tessa::io {

// Parses `text` as the content of a medit .mesh file, as read_medit does
// (include/tessa/io.hpp): the same Mesh, or the same InputError, whose
// message starts "cannot read 'NAME': line N: ".
Mesh parse_medit(std::string_view text, const std::string& name);

}  // namespace tessa::io
