#pragma once
// Pictures the parade handles as plain images: a frame's hash (stats.json's last_frame_hash, the
// tests' same-seed checks) and the base coat resampled to the coat size.

#include <cstdint>

#include "herd/anim/model.hpp"

namespace herd::scenes {

/// FNV-1a (64-bit) over an image's size, channel count and pixels: equal frames, equal hashes.
[[nodiscard]] std::uint64_t frame_hash(const anim::Image& image);

}  // namespace herd::scenes
