// The surface readers' in-memory entries (io layer, private): read_off,
// read_stl, read_obj and read_ply (include/tessa/surface.hpp) load the file
// and parse it here; the fuzz target (tests/fuzz) and the tests feed bytes
// directly, without a file.
#pragma once

#include <string>
#include <string_view>

#include "tessa/surface.hpp"

namespace tessa::io {

// Each parses `bytes` as the content of a file of its format, as the reader
// of that name does: the same surface, or the same InputError, whose message
// starts "cannot read 'NAME': ".
TriangleSurface parse_off(std::string_view bytes, const std::string& name);
TriangleSurface parse_stl(std::string_view bytes, const std::string& name);
TriangleSurface parse_obj(std::string_view bytes, const std::string& name);
TriangleSurface parse_ply(std::string_view bytes, const std::string& name);

}  // namespace tessa::io
