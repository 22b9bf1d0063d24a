#include "herd/anim/image_io.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <png.h>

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

// An open reader over bytes in memory, with the image's header checked to make sense.
struct OpenImage {
  std::unique_ptr<OIIO::Filesystem::IOMemReader> reader;
  std::unique_ptr<OIIO::ImageInput> input;
  OIIO::ImageSpec spec;
  const char* format = nullptr;
};

Result<OpenImage> open_image(std::span<const std::uint8_t> bytes, const std::string& what) {
  OpenImage open;
  open.format = sniff_format(bytes);
  if (open.format == nullptr) return Error{what + ": not a PNG or JPEG image"};
  const std::string format = open.format;
  if (format == "png" && !png_chunks_complete(bytes)) {
    return Error{what + ": truncated PNG (a chunk runs past the end, or no IEND)"};
  }
  open.reader = std::make_unique<OIIO::Filesystem::IOMemReader>(bytes.data(), bytes.size());
  open.input = OIIO::ImageInput::create(format, false, nullptr, open.reader.get());
  if (!open.input) return Error{what + ": no " + format + " reader (" + first_line(OIIO::geterror()) + ")"};
  // Colour stays as stored: OIIO would otherwise premultiply by alpha, losing texels under alpha 0.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  // The proxy supplies the bytes; the name only shows up in OIIO's own messages.
  if (!open.input->set_ioproxy(open.reader.get()) ||
      !open.input->open("memory." + format, open.spec, config)) {
    return Error{what + ": cannot decode " + format + " (" + first_line(open.input->geterror()) + ")"};
  }
  const OIIO::ImageSpec& spec = open.spec;
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1 || spec.nchannels < 1 || spec.nchannels > 4) {
    open.input->close();
    return Error{what + ": unsupported image size " + std::to_string(spec.width) + "x" +
                 std::to_string(spec.height) + " with " + std::to_string(spec.nchannels) + " channels"};
  }
  return open;
}

Error too_large(const std::string& what, int width, int height) {
  return Error{what + ": " + std::to_string(width) + "x" + std::to_string(height) +
               " pixels exceeds the limit of " + std::to_string(limits::max_image_side) + " a side"};
}

// PNG goes straight to libpng with handlers of our own: OpenImageIO's PNG reader leaves libpng's
// defaults, which print "libpng error: ..." to stderr before herd's own message. The transforms
// are OpenImageIO's: palettes and low bit depths expanded, tRNS made alpha, 16 bits scaled to 8,
// no gamma applied, colour not premultiplied.
struct PngState {
  std::span<const std::uint8_t> bytes;
  std::size_t at = 0;
  std::string error;
  std::vector<std::string> warnings;
};

[[noreturn]] void png_on_error(png_structp png, png_const_charp message) {
  static_cast<PngState*>(png_get_error_ptr(png))->error = message != nullptr ? message : "unknown error";
  png_longjmp(png, 1);
}

void png_on_warning(png_structp png, png_const_charp message) {
  auto& state = *static_cast<PngState*>(png_get_error_ptr(png));
  if (state.warnings.size() < 8) state.warnings.emplace_back(message != nullptr ? message : "warning");
}

void png_on_read(png_structp png, png_bytep out, png_size_t length) {
  auto& state = *static_cast<PngState*>(png_get_io_ptr(png));
  if (length > state.bytes.size() - state.at) png_error(png, "read past the end of the image");
  std::memcpy(out, state.bytes.data() + state.at, length);
  state.at += length;
}

struct PngResult {
  ImageHeader header;
  std::vector<std::uint8_t> pixels;  ///< as libpng gives them: 1 to 4 channels
  int source_channels = 0;
};

// The part of a read that libpng may leave by longjmp. It holds no object of its own: what it
// fills lives in the caller, so nothing is skipped or left indeterminate by the jump.
struct PngTarget {
  std::vector<png_bytep> rows;
  std::unique_ptr<std::uint8_t[]> pixels;
  std::size_t pixel_bytes = 0;
};

bool png_read_protected(png_structp png, png_infop info, PngState& state, bool header_only, PngResult& out,
                        PngTarget& target) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_set_read_fn(png, &state, &png_on_read);
  // Up to four times the side limit gets through to a clear "exceeds the limit" message.
  png_set_user_limits(png, std::uint32_t(limits::max_image_side) * 4,
                      std::uint32_t(limits::max_image_side) * 4);
  png_read_info(png, info);
  const int colour = png_get_color_type(png, info);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  png_set_scale_16(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out.header.width = int(png_get_image_width(png, info));
  out.header.height = int(png_get_image_height(png, info));
  out.source_channels = png_get_channels(png, info);
  out.header.channels = out.source_channels == 2 ? 4 : out.source_channels;
  if (header_only) return true;
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  if (row_bytes != std::size_t(out.header.width) * std::size_t(out.source_channels)) {
    png_error(png, "unexpected row size");
  }
  target.pixel_bytes = row_bytes * std::size_t(out.header.height);
  // Left uninitialised: a forged header over too few bytes costs no page it never writes.
  target.pixels.reset(new std::uint8_t[target.pixel_bytes]);
  target.rows.resize(std::size_t(out.header.height));
  for (std::size_t y = 0; y < target.rows.size(); ++y) target.rows[y] = target.pixels.get() + y * row_bytes;
  png_read_image(png, target.rows.data());
  png_read_end(png, nullptr);
  return true;
}

// Reads the header, and the pixels too unless header_only; sets state.error on failure.
bool png_read(PngState& state, bool header_only, PngResult& out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, &png_on_error, &png_on_warning);
  if (png == nullptr) {
    state.error = "cannot create a PNG reader";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  PngTarget target;
  const bool ok = info != nullptr && png_read_protected(png, info, state, header_only, out, target);
  png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
  if (ok && target.pixels) out.pixels.assign(target.pixels.get(), target.pixels.get() + target.pixel_bytes);
  if (!ok && state.error.empty()) state.error = "cannot create a PNG reader";
  return ok;
}

// Pixels as decoded (1 to 4 channels) into an Image: grey + alpha has no place there, so it
// becomes RGBA.
Image widened(int width, int height, int source_channels, std::vector<std::uint8_t> decoded) {
  const std::size_t texels = std::size_t(width) * std::size_t(height);
  Image image;
  image.width = width;
  image.height = height;
  if (source_channels == 2) {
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

}  // namespace

Result<ImageHeader> read_image_header(std::span<const std::uint8_t> bytes, const std::string& what) {
  const char* format = sniff_format(bytes);
  if (format != nullptr && std::strcmp(format, "png") == 0) {
    if (!png_chunks_complete(bytes))
      return Error{what + ": truncated PNG (a chunk runs past the end, or no IEND)"};
    PngState state;
    state.bytes = bytes;
    PngResult read;
    if (!png_read(state, true, read)) return Error{what + ": cannot decode png (" + state.error + ")"};
    return read.header;
  }
  auto open = open_image(bytes, what);
  if (!open) return open.error();
  open->input->close();
  const int channels = open->spec.nchannels == 2 ? 4 : open->spec.nchannels;
  return ImageHeader{open->spec.width, open->spec.height, channels};
}

Result<Image> decode_image(std::span<const std::uint8_t> bytes, const std::string& what,
                           std::vector<std::string>* warnings) {
  const char* sniffed = sniff_format(bytes);
  if (sniffed != nullptr && std::strcmp(sniffed, "png") == 0) {
    auto header = read_image_header(bytes, what);
    if (!header) return header.error();
    if (header->width > limits::max_image_side || header->height > limits::max_image_side) {
      return too_large(what, header->width, header->height);
    }
    PngState state;
    state.bytes = bytes;
    PngResult read;
    const bool ok = png_read(state, false, read);
    if (warnings != nullptr) {
      for (const std::string& warning : state.warnings) warnings->push_back(what + ": libpng: " + warning);
    }
    if (!ok) return Error{what + ": cannot decode png (" + state.error + ")"};
    return widened(read.header.width, read.header.height, read.source_channels, std::move(read.pixels));
  }
  auto open = open_image(bytes, what);
  if (!open) return open.error();
  const OIIO::ImageSpec& spec = open->spec;
  OIIO::ImageInput* input = open->input.get();
  const std::string format = open->format;
  if (spec.width > limits::max_image_side || spec.height > limits::max_image_side) {
    input->close();
    return too_large(what, spec.width, spec.height);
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
  return widened(spec.width, spec.height, source_channels, std::move(decoded));
}

Result<std::vector<std::uint8_t>> encode_png(const Image& image) {
  const std::string what = "image \"" + image.name + "\"";
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
    return Error{what + ": " + std::to_string(image.channels) + " channels (1, 3 or 4 expected)"};
  }
  if (image.width <= 0 || image.height <= 0 || image.width > limits::max_image_side ||
      image.height > limits::max_image_side) {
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
