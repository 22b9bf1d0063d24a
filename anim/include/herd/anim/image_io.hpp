#pragma once
// Image decoding and encoding in memory through OpenImageIO, for the glTF reader and writer.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "herd/anim/limits.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// An encoded image's size as decode_image will return it, read from the header alone.
struct ImageHeader {
  int width = 0;
  int height = 0;
  int channels = 0;  ///< after decode_image's widening (grey + alpha comes out RGBA)
};

/// Reads the header of a PNG or JPEG held in memory: what decoding it would cost, before paying.
/// Reports any size; errors (not an image, a broken header) name `what`.
Result<ImageHeader> read_image_header(std::span<const std::uint8_t> bytes, const std::string& what);

/// Decodes a PNG or JPEG held in memory into 8-bit pixels, rows top to bottom. Grey stays 1
/// channel, grey + alpha becomes RGBA, RGB and RGBA stay as they are. Errors name `what`; an
/// image wider or taller than limits::max_image_side is one, found before its pixels are read.
/// libpng's warnings (a damaged ancillary chunk, say) go to `warnings`, when given, never to stderr.
Result<Image> decode_image(std::span<const std::uint8_t> bytes, const std::string& what,
                           std::vector<std::string>* warnings = nullptr);

/// Encodes an image (1, 3 or 4 channels) as PNG bytes. Errors name the image.
Result<std::vector<std::uint8_t>> encode_png(const Image& image);

}  // namespace herd::anim
