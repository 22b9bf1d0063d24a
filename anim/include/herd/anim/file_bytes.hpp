#pragma once
// Reading a whole input file (a model, an image a recipe names) within the loader's limit on
// file size, with one error line naming the file.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "herd/anim/result.hpp"

namespace herd::anim {

/// The bytes of `path`. Errors: "FILE: cannot open (reason)" when its size cannot be read,
/// "FILE: N bytes exceeds the limit of 256 MiB" above limits::max_file_bytes (checked before
/// anything is allocated), "FILE: cannot read".
[[nodiscard]] Result<std::vector<std::uint8_t>> read_file_bytes(const std::filesystem::path& path);

}  // namespace herd::anim
