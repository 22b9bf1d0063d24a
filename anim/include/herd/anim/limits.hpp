#pragma once
// What a model file may ask of the loader, in one place. A file made to hurt (a forged count, a
// JSON nested a hundred thousand deep, a clip of a year) meets one of these before any large
// allocation and gets one error naming the file, the field and the limit. Each is far above what
// a skinned crowd model needs; the README lists them.

#include <cstddef>
#include <cstdint>

namespace herd::anim::limits {

inline constexpr std::size_t mib = std::size_t{1} << 20;

/// Largest model file (a .glb, or a .gltf and each of its external buffers and images).
inline constexpr std::uintmax_t max_file_bytes = 256 * mib;

/// Deepest nesting of JSON arrays and objects: glTF itself needs 6 levels, `extras` a few more.
/// Checked on the bytes before tinygltf parses them (it converts extras recursively).
inline constexpr int max_json_depth = 64;

/// Most JSON values (numbers, strings, arrays, objects...) in a file: each costs the parser a
/// few hundred bytes however short its text.
inline constexpr std::size_t max_json_values = std::size_t{1} << 20;

/// Most nodes, and most joints in the skin the model uses.
inline constexpr std::size_t max_nodes = std::size_t{1} << 16;
inline constexpr std::size_t max_joints = 1024;

/// What the accessors may decode to, all together: `decode_factor` times the bytes the file and
/// its buffers hold, plus `decode_allowance` (an accessor without a bufferView decodes to zeros
/// from no bytes at all), never more than `max_decoded_bytes`. A model's geometry is held several
/// times over by the commands (decoded, uploaded, copied into each horse `herd vary` writes): at
/// 1 GiB `herd vary` took 6.7 GB; at 256 MiB, about 4.8 million vertices, it stays under 2 GB.
inline constexpr std::size_t decode_factor = 8;
inline constexpr std::size_t decode_allowance = 64 * mib;
inline constexpr std::size_t max_decoded_bytes = 256 * mib;

/// Largest width or height of an image, and most bytes all of a model's images may decode to
/// (one 8192² RGBA image).
inline constexpr int max_image_side = 8192;
inline constexpr std::size_t max_image_bytes = 256 * mib;

/// Longest clip, in seconds (its last key or its recorded duration), and most keys a channel has.
/// A clip is resampled per frame by the scenes, so its length is what it costs.
inline constexpr float max_clip_duration = 600.0f;
inline constexpr std::size_t max_clip_keys = std::size_t{1} << 20;

}  // namespace herd::anim::limits
