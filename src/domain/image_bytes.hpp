// The size check of every image (domain layer): the Image constructor's and
// the readers' (src/io), before anything is allocated.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "tessa/image.hpp"

namespace tessa::domain {

// The payload size of dims x word_size(type), checked for overflow and
// against max_bytes; throws InputError with `context` ("cannot read 'PATH'"
// or "image") otherwise.
std::size_t checked_image_bytes(const std::array<std::size_t, 3>& dims, ImageWordType type,
                                std::size_t max_bytes, const std::string& context);

}  // namespace tessa::domain
