#include "herd/anim/image_io.hpp"

#include <algorithm>
#include <cstring>
#include <memory>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace herd::anim {
namespace {

// The file formats a glTF image may hold, recognised by their signature rather than trusted
// from a MIME type or a file name, which are often wrong.
const char* sniff_format(std::span<const std::uint8_t> bytes) {
  static constexpr std::uint8_t png[] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  if (bytes.size() >= sizeof png && std::equal(std::begin(png), std::end(png), bytes.begin())) return "png";
  if (bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff) return "jpeg";
  return nullptr;
}

// A PNG's chunks must all lie inside the bytes, up to IEND. OpenImageIO 2.4 leaks its error
// string when libpng reads past the end of a stream, so truncated files are refused here first.
bool png_chunks_complete(std::span<const std::uint8_t> bytes) {
  std::size_t at = 8;
  while (at + 12 <= bytes.size()) {
    const std::size_t length = std::size_t(bytes[at]) << 24 | std::size_t(bytes[at + 1]) << 16 |
                               std::size_t(bytes[at + 2]) << 8 | std::size_t(bytes[at + 3]);
    if (length > bytes.size() - at - 12) return false;
    if (std::memcmp(bytes.data() + at + 4, "IEND", 4) == 0) return true;
    at += 12 + length;
  }
  return false;
}

std::string first_line(std::string text) {
  if (auto end = text.find('\n'); end != std::string::npos) text.resize(end);
  return text.empty() ? std::string("unknown error") : text;
}

}  // namespace

Result<Image> decode_image(std::span<const std::uint8_t> bytes, const std::string& what) {
  const char* format = sniff_format(bytes);
  if (format == nullptr) return Error{what + ": not a PNG or JPEG image"};
  if (std::strcmp(format, "png") == 0 && !png_chunks_complete(bytes)) {
    return Error{what + ": truncated PNG (a chunk runs past the end, or no IEND)"};
  }

  OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
  auto input = OIIO::ImageInput::create(format, false, nullptr, &reader);
  if (!input) return Error{what + ": no " + format + " reader (" + first_line(OIIO::geterror()) + ")"};
  OIIO::ImageSpec spec;
  // Colour stays as stored: OIIO would otherwise premultiply by alpha, losing texels under alpha 0.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  // The proxy supplies the bytes; the name only shows up in OIIO's own messages.
  if (!input->set_ioproxy(&reader) || !input->open(std::string("memory.") + format, spec, config)) {
    return Error{what + ": cannot decode " + format + " (" + first_line(input->geterror()) + ")"};
  }
  if (spec.width <= 0 || spec.height <= 0 || spec.width > max_image_side || spec.height > max_image_side ||
      spec.depth > 1 || spec.nchannels < 1 || spec.nchannels > 4) {
    input->close();
    return Error{what + ": unsupported image size " + std::to_string(spec.width) + "x" +
                 std::to_string(spec.height) + " with " + std::to_string(spec.nchannels) + " channels"};
  }
  const int source_channels = spec.nchannels;
  const std::size_t texels = std::size_t(spec.width) * std::size_t(spec.height);
  std::vector<std::uint8_t> decoded(texels * std::size_t(source_channels));
  if (!input->read_image(0, 0, 0, source_channels, OIIO::TypeDesc::UINT8, decoded.data())) {
    std::string reason = first_line(input->geterror());
    input->close();
    return Error{what + ": cannot decode " + format + " (" + reason + ")"};
  }
  input->close();

  Image image;
  image.width = spec.width;
  image.height = spec.height;
  if (source_channels == 2) {
    // Grey + alpha has no place in Image: widen it to RGBA.
    image.channels = 4;
    image.pixels.resize(texels * 4);
    for (std::size_t i = 0; i < texels; ++i) {
      const std::uint8_t grey = decoded[2 * i];
      image.pixels[4 * i + 0] = grey;
      image.pixels[4 * i + 1] = grey;
      image.pixels[4 * i + 2] = grey;
      image.pixels[4 * i + 3] = decoded[2 * i + 1];
    }
  } else {
    image.channels = source_channels;
    image.pixels = std::move(decoded);
  }
  return image;
}

Result<std::vector<std::uint8_t>> encode_png(const Image& image) {
  const std::string what = "image \"" + image.name + "\"";
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
    return Error{what + ": " + std::to_string(image.channels) + " channels (1, 3 or 4 expected)"};
  }
  if (image.width <= 0 || image.height <= 0 || image.width > max_image_side ||
      image.height > max_image_side) {
    return Error{what + ": invalid size " + std::to_string(image.width) + "x" + std::to_string(image.height)};
  }
  const std::size_t expected =
      std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels);
  if (image.pixels.size() != expected) {
    return Error{what + ": " + std::to_string(image.pixels.size()) + " pixel bytes, " +
                 std::to_string(expected) + " expected"};
  }

  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput writer(bytes);
  auto output = OIIO::ImageOutput::create("png", &writer);
  if (!output) return Error{what + ": no PNG writer (" + first_line(OIIO::geterror()) + ")"};
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // our pixels are not premultiplied
  if (!output->set_ioproxy(&writer) || !output->open("memory.png", spec) ||
      !output->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) || !output->close()) {
    return Error{what + ": cannot encode PNG (" + first_line(output->geterror()) + ")"};
  }
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

}  // namespace herd::anim
