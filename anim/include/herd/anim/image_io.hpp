#pragma once
// Image decoding and encoding in memory through OpenImageIO, for the glTF reader and writer.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// Largest width or height decode_image accepts, so a forged header cannot ask for gigabytes.
inline constexpr int max_image_side = 8192;

/// Decodes a PNG or JPEG held in memory into 8-bit pixels, rows top to bottom. Grey stays 1
/// channel, grey + alpha becomes RGBA, RGB and RGBA stay as they are. Errors name `what`.
Result<Image> decode_image(std::span<const std::uint8_t> bytes, const std::string& what);

/// Encodes an image (1, 3 or 4 channels) as PNG bytes. Errors name the image.
Result<std::vector<std::uint8_t>> encode_png(const Image& image);

}  // namespace herd::anim
