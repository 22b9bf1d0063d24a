#pragma once
// Writing a command's output files so that no run leaves half a file behind.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

#include "herd/anim/result.hpp"

namespace herd::scenes {

/// Writes `bytes` to `file` through `file.partial` beside it, renamed over `file` once complete.
/// On failure the partial file is removed and the Error reads "FILE: cannot write[: reason]".
[[nodiscard]] Status write_file(const std::filesystem::path& file, std::span<const std::uint8_t> bytes);

/// The same for text.
[[nodiscard]] Status write_text_file(const std::filesystem::path& file, std::string_view text);

}  // namespace herd::scenes
