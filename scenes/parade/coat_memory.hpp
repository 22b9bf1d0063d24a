#pragma once
// The coats' memory arithmetic: the coat size a crowd gets (the largest that lets one layer per
// horse fit the texture memory, in the coats' format; render::coat_bytes() gives a layer's bytes).

#include <cstdint>
#include <string>

#include "herd/anim/result.hpp"
#include "herd/render/coat_encoder.hpp"

namespace herd::scenes {

/// "N MiB", for messages.
[[nodiscard]] std::string describe_bytes(std::uint64_t bytes);

/// Coat edges the automatic choice starts from and stops at.
inline constexpr int auto_texture_size = 1024;
inline constexpr int min_auto_texture_size = 64;

/// The coat size for `layers` texture layers (one per horse plus the base coat) in `format` within
/// `memory` bytes: `requested` when non-zero, else auto_texture_size, halved while above the base coat's
/// `base_width` or while the layers do not fit (not below min_auto_texture_size). An Error when
/// the layers of that size do not fit `memory`.
[[nodiscard]] Result<int> coat_texture_size(int requested, int base_width, int layers, std::uint64_t memory,
                                            render::CoatFormat format = render::CoatFormat::rgba8);

}  // namespace herd::scenes
