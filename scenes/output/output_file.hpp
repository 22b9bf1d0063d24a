#pragma once
// Writing a command's output files so that no run leaves half a file behind.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

#include "herd/anim/result.hpp"

namespace herd::scenes {

/// Checks that `file` may be written: absent, or a regular file (then replaced). A device, a FIFO,
/// a folder or a socket there is an Error "FILE: exists and is not a regular file", never replaced.
[[nodiscard]] Status check_output_file(const std::filesystem::path& file);

/// Writes `bytes` to `file` through `file.partial` beside it, renamed over `file` once complete.
/// `file` and `file.partial` are checked first (check_output_file). On failure the partial file
/// is removed and the Error reads "FILE: cannot write[: reason]".
[[nodiscard]] Status write_file(const std::filesystem::path& file, std::span<const std::uint8_t> bytes);

/// The same for text.
[[nodiscard]] Status write_text_file(const std::filesystem::path& file, std::string_view text);

}  // namespace herd::scenes
