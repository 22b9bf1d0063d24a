#include "herd/render/image_io.hpp"

#include <epoxy/gl.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "herd/anim/file_bytes.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/anim/limits.hpp"

namespace herd::render {
namespace {

std::string first_line(std::string text) {
  if (auto end = text.find('\n'); end != std::string::npos) text.resize(end);
  return text.empty() ? std::string("unknown error") : text;
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

GLenum pixel_format(int channels) {
  switch (channels) {
    case 1:
      return GL_RED;
    case 2:
      return GL_RG;
    case 3:
      return GL_RGB;
    default:
      return GL_RGBA;
  }
}

// Saves and restores the pack/unpack state that glGetTextureImage/glTextureSubImage2D read, so
// that tightly packed client memory works whatever the caller left bound.
class PixelStoreScope {
 public:
  PixelStoreScope() {
    glGetIntegerv(GL_PACK_ALIGNMENT, &pack_alignment_);
    glGetIntegerv(GL_UNPACK_ALIGNMENT, &unpack_alignment_);
    glGetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &pack_buffer_);
    glGetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpack_buffer_);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  }
  PixelStoreScope(const PixelStoreScope&) = delete;
  PixelStoreScope& operator=(const PixelStoreScope&) = delete;
  ~PixelStoreScope() {
    glPixelStorei(GL_PACK_ALIGNMENT, pack_alignment_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, unpack_alignment_);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(pack_buffer_));
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, static_cast<GLuint>(unpack_buffer_));
  }

 private:
  GLint pack_alignment_ = 4;
  GLint unpack_alignment_ = 4;
  GLint pack_buffer_ = 0;
  GLint unpack_buffer_ = 0;
};

std::string texture_name(std::uint32_t texture, int level) {
  return "texture " + std::to_string(texture) + " level " + std::to_string(level);
}

// Resolves the channel count a read gives: `wanted`, or the texture's own (RG reads as RGB
// for 8-bit Images, which have no two-channel layout).
Result<int> resolve_channels(const TextureLevelInfo& info, int wanted, bool allow_two,
                             const std::string& what) {
  if (wanted == 0) {
    if (info.channels == 2 && !allow_two) return 3;
    return info.channels;
  }
  if (wanted < 1 || wanted > 4 || (wanted == 2 && !allow_two)) {
    return Error{what + ": channels: " + std::to_string(wanted) + " is not " +
                 (allow_two ? "1 to 4" : "1, 3 or 4")};
  }
  return wanted;
}

// Writes `data` (rows top to bottom) through OpenImageIO into a temporary file beside `file`,
// then renames it into place, so a failed write never leaves a half-written `file`. Formats that
// can (PNG, EXR, ...: supports("ioproxy")) are encoded in memory and written here, where every
// write is checked: OIIO's own file writers ignore a full disk and report success.
Status write_pixels(const std::filesystem::path& file, int width, int height, int channels,
                    OIIO::TypeDesc data_type, OIIO::TypeDesc file_type, const void* data) {
  const std::string name = file.string();
  auto output = OIIO::ImageOutput::create(name);
  if (!output) return Error{name + ": cannot write: no image format for this extension"};
  // Hidden, same folder (so the rename is atomic), same extension (OIIO's writer may check it).
  std::string partial_name = ".";
  partial_name += file.stem().string();
  partial_name += ".partial";
  partial_name += file.extension().string();
  const std::filesystem::path partial = file.parent_path() / partial_name;
  const auto fail = [&](const std::string& reason) -> Status {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    return Error{name + ": cannot write: " + reason};
  };
  OIIO::ImageSpec spec(width, height, channels, file_type);
  // Our pixels carry straight (unassociated) alpha, as glTF and PNG mean it; without this hint
  // OIIO takes them as premultiplied and divides colour by alpha on the way out.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  const bool in_memory = output->supports("ioproxy") != 0 && output->set_ioproxy(&memory);
  if (!output->open(partial.string(), spec)) return fail(first_line(output->geterror()));
  const bool written = output->write_image(data_type, data);
  const bool closed = output->close();
  if (!written || !closed) return fail(first_line(output->geterror()));
  if (in_memory) {
    errno = 0;
    std::ofstream stream(partial, std::ios::binary | std::ios::trunc);
    if (stream)
      stream.write(reinterpret_cast<const char*>(encoded.data()),
                   static_cast<std::streamsize>(encoded.size()));
    if (stream) stream.close();
    if (!stream) return fail(errno != 0 ? std::generic_category().message(errno) : "the write failed");
  }
  std::error_code error;
  std::filesystem::rename(partial, file, error);
  if (error) return fail("rename failed: " + error.message());
  return Ok{};
}

// PNG and JPEG start with these bytes; anim::decode_image reads them without printing anything.
bool decoded_by_herd(std::span<const std::uint8_t> head) {
  constexpr std::uint8_t png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  constexpr std::uint8_t jpeg[] = {0xff, 0xd8, 0xff};
  return (head.size() >= sizeof png && std::equal(std::begin(png), std::end(png), head.begin())) ||
         (head.size() >= sizeof jpeg && std::equal(std::begin(jpeg), std::end(jpeg), head.begin()));
}

// Any other format OpenImageIO reads (TIFF, EXR, ...), as 8-bit with its own channel count (≤ 4).
Result<anim::Image> load_with_openimageio(const std::string& name) {
  // Keep alpha straight: by default OIIO premultiplies colour by alpha when reading.
  OIIO::ImageSpec hints;
  hints.attribute("oiio:UnassociatedAlpha", 1);
  auto input = OIIO::ImageInput::open(name, &hints);
  if (!input) return Error{name + ": cannot read image: " + first_line(OIIO::geterror())};
  const OIIO::ImageSpec& spec = input->spec();
  // A forged header must not ask for gigabytes.
  if (spec.width <= 0 || spec.height <= 0 || spec.width > anim::limits::max_image_side ||
      spec.height > anim::limits::max_image_side || spec.depth > 1 || spec.nchannels < 1) {
    return Error{name + ": unsupported image size " + std::to_string(spec.width) + "x" +
                 std::to_string(spec.height) + " with " + std::to_string(spec.nchannels) + " channels"};
  }
  anim::Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = std::min(spec.nchannels, 4);
  image.pixels.resize(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(image.channels));
  if (!input->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
    return Error{name + ": cannot read image: " + first_line(input->geterror())};
  }
  input->close();
  return image;
}

}  // namespace

Result<TextureLevelInfo> texture_level_info(std::uint32_t texture, int level) {
  const std::string what = texture_name(texture, level);
  if (texture == 0 || glIsTexture(texture) != GL_TRUE) return Error{what + ": not a texture"};
  GLint target = 0;
  glGetTextureParameteriv(texture, GL_TEXTURE_TARGET, &target);
  if (target != GL_TEXTURE_2D) return Error{what + ": not a 2D texture"};
  if (level < 0) return Error{what + ": negative level"};
  GLint levels = 0;
  glGetTextureParameteriv(texture, GL_TEXTURE_IMMUTABLE_LEVELS, &levels);
  GLint immutable = GL_FALSE;
  glGetTextureParameteriv(texture, GL_TEXTURE_IMMUTABLE_FORMAT, &immutable);
  if (immutable == GL_TRUE && level >= levels) {
    return Error{what + ": the texture has " + std::to_string(levels) + " level(s)"};
  }
  TextureLevelInfo info;
  glGetTextureLevelParameteriv(texture, level, GL_TEXTURE_WIDTH, &info.width);
  glGetTextureLevelParameteriv(texture, level, GL_TEXTURE_HEIGHT, &info.height);
  if (info.width <= 0 || info.height <= 0) return Error{what + ": the level has no storage"};
  GLint sizes[4] = {0, 0, 0, 0};
  glGetTextureLevelParameteriv(texture, level, GL_TEXTURE_RED_SIZE, &sizes[0]);
  glGetTextureLevelParameteriv(texture, level, GL_TEXTURE_GREEN_SIZE, &sizes[1]);
  glGetTextureLevelParameteriv(texture, level, GL_TEXTURE_BLUE_SIZE, &sizes[2]);
  glGetTextureLevelParameteriv(texture, level, GL_TEXTURE_ALPHA_SIZE, &sizes[3]);
  info.channels = sizes[3] > 0 ? 4 : sizes[2] > 0 ? 3 : sizes[1] > 0 ? 2 : sizes[0] > 0 ? 1 : 0;
  if (info.channels == 0) return Error{what + ": not a colour texture"};
  GLint type = 0;
  glGetTextureLevelParameteriv(texture, level, GL_TEXTURE_RED_TYPE, &type);
  info.is_float = type == GL_FLOAT;
  return info;
}

Result<anim::Image> read_texture(std::uint32_t texture, int channels, int level) {
  Result<TextureLevelInfo> info = texture_level_info(texture, level);
  if (!info) return info.error();
  Result<int> count = resolve_channels(*info, channels, false, texture_name(texture, level));
  if (!count) return count.error();
  anim::Image image;
  image.width = info->width;
  image.height = info->height;
  image.channels = *count;
  image.pixels.resize(std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels));
  const PixelStoreScope scope;
  glGetTextureImage(texture, level, pixel_format(image.channels), GL_UNSIGNED_BYTE,
                    static_cast<GLsizei>(image.pixels.size()), image.pixels.data());
  return image;
}

Result<anim::Image> read_frame(std::uint32_t framebuffer, int width, int height) {
  if (width <= 0 || height <= 0) {
    return Error{"size " + std::to_string(width) + "x" + std::to_string(height) + " is empty"};
  }
  const auto row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(height));
  {
    const PixelStoreScope scope;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glReadBuffer(framebuffer == 0 ? GL_BACK : GL_COLOR_ATTACHMENT0);
    glReadnPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(bottom_up.size()),
                  bottom_up.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    if (glGetError() != GL_NO_ERROR) return Error{"readback failed"};
  }
  anim::Image image;
  image.name = "frame";
  image.width = width;
  image.height = height;
  image.channels = 4;
  image.pixels.resize(bottom_up.size());
  // GL's row 0 is the bottom of the frame.
  for (int y = 0; y < height; ++y) {
    std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(height - 1 - y)), row,
                image.pixels.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)));
  }
  return image;
}

Result<FloatImage> read_texture_float(std::uint32_t texture, int channels, int level) {
  Result<TextureLevelInfo> info = texture_level_info(texture, level);
  if (!info) return info.error();
  Result<int> count = resolve_channels(*info, channels, true, texture_name(texture, level));
  if (!count) return count.error();
  FloatImage image;
  image.width = info->width;
  image.height = info->height;
  image.channels = *count;
  image.pixels.resize(std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels));
  const PixelStoreScope scope;
  glGetTextureImage(texture, level, pixel_format(image.channels), GL_FLOAT,
                    static_cast<GLsizei>(image.pixels.size() * sizeof(float)), image.pixels.data());
  return image;
}

Status export_texture(std::uint32_t texture, const std::filesystem::path& file, int channels, int level) {
  const std::string ext = lower_extension(file);
  if (ext == ".png") {
    Result<anim::Image> image = read_texture(texture, channels, level);
    if (!image) return Error{file.string() + ": " + image.error().message};
    return write_image(*image, file);
  }
  if (ext == ".exr") {
    Result<FloatImage> image = read_texture_float(texture, channels, level);
    if (!image) return Error{file.string() + ": " + image.error().message};
    return write_image(*image, file);
  }
  return Error{file.string() + ": cannot export a texture as \"" + ext + "\" (.png or .exr expected)"};
}

namespace {

// The shape checks both write_image overloads share; `unit` names one pixel element in messages.
template <class AnyImage>
Status check_image_shape(const AnyImage& image, const std::filesystem::path& file, const char* unit) {
  const std::size_t expected = std::size_t(std::max(image.width, 0)) *
                               std::size_t(std::max(image.height, 0)) *
                               std::size_t(std::max(image.channels, 0));
  if (image.width <= 0 || image.height <= 0) {
    return Error{file.string() + ": image size " + std::to_string(image.width) + "x" +
                 std::to_string(image.height) + " is empty"};
  }
  if (image.channels < 1 || image.channels > 4) {
    return Error{file.string() + ": channels: " + std::to_string(image.channels) + " is not 1 to 4"};
  }
  if (image.pixels.size() != expected) {
    return Error{file.string() + ": pixels: " + std::to_string(image.pixels.size()) + " " + unit + " for " +
                 std::to_string(expected)};
  }
  return Ok{};
}

}  // namespace

Status write_image(const anim::Image& image, const std::filesystem::path& file) {
  if (Status shape = check_image_shape(image, file, "bytes"); !shape) return shape;
  return write_pixels(file, image.width, image.height, image.channels, OIIO::TypeDesc::UINT8,
                      OIIO::TypeDesc::UINT8, image.pixels.data());
}

Status write_image(const FloatImage& image, const std::filesystem::path& file) {
  if (Status shape = check_image_shape(image, file, "floats"); !shape) return shape;
  const std::string ext = lower_extension(file);
  const bool keeps_float = ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff";
  if (keeps_float) {
    return write_pixels(file, image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT,
                        ext == ".exr" ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT, image.pixels.data());
  }
  // 8-bit formats: clamp and round ourselves so results don't depend on OIIO's conversion.
  std::vector<std::uint8_t> bytes(image.pixels.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const float v = std::clamp(image.pixels[i], 0.0f, 1.0f);
    bytes[i] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
  }
  return write_pixels(file, image.width, image.height, image.channels, OIIO::TypeDesc::UINT8,
                      OIIO::TypeDesc::UINT8, bytes.data());
}

Result<anim::Image> load_image(const std::filesystem::path& file, int channels) {
  const std::string name = file.string();
  if (channels != 0 && channels != 1 && channels != 3 && channels != 4) {
    return Error{name + ": channels: " + std::to_string(channels) + " is not 0, 1, 3 or 4"};
  }
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return Error{name + ": no such file"};
  if (!std::filesystem::is_regular_file(file, error)) return Error{name + ": not a regular file"};
  // The first bytes tell the format; only PNG and JPEG are read whole here.
  std::array<std::uint8_t, 8> head{};
  std::ifstream probe(file, std::ios::binary);
  probe.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  const std::span<const std::uint8_t> read_head(
      head.data(), static_cast<std::size_t>(std::max<std::streamsize>(probe.gcount(), 0)));
  Result<anim::Image> decoded = Error{name + ": cannot read"};
  if (decoded_by_herd(read_head)) {
    Result<std::vector<std::uint8_t>> bytes = anim::read_file_bytes(file);
    if (!bytes) return bytes.error();
    decoded = anim::decode_image(*bytes, name);
  } else {
    // Grey + alpha comes back as 2 channels from OIIO (as RGBA from anim::decode_image).
    decoded = load_with_openimageio(name);
  }
  if (!decoded) return decoded.error();
  decoded->name = file.stem().string();
  const int source = decoded->channels;
  int wanted = channels;
  if (wanted == 0) wanted = source == 2 ? 4 : source;  // Image has no grey + alpha layout
  if (wanted == source) return decoded;
  const std::size_t texels = std::size_t(decoded->width) * std::size_t(decoded->height);
  anim::Image image;
  image.name = decoded->name;
  image.width = decoded->width;
  image.height = decoded->height;
  image.channels = wanted;
  image.pixels.resize(texels * std::size_t(wanted));
  for (std::size_t i = 0; i < texels; ++i) {
    const std::uint8_t* in = &decoded->pixels[i * std::size_t(source)];
    std::uint8_t* out = &image.pixels[i * std::size_t(wanted)];
    const bool grey = source <= 2;
    const std::uint8_t alpha = source == 2 ? in[1] : source == 4 ? in[3] : 255;
    out[0] = in[0];
    if (wanted == 1) continue;
    out[1] = grey ? in[0] : in[1];
    out[2] = grey ? in[0] : in[2];
    if (wanted == 4) out[3] = alpha;
  }
  return image;
}

Result<anim::Image> load_mask(const std::filesystem::path& file) { return load_image(file, 1); }

Result<gl::Texture> upload_texture(const anim::Image& image, bool mipmapped) {
  const std::string what = "image \"" + image.name + "\"";
  if (image.width <= 0 || image.height <= 0) {
    return Error{what + ": size " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                 " is empty"};
  }
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
    return Error{what + ": channels: " + std::to_string(image.channels) + " is not 1, 3 or 4"};
  }
  const std::size_t texels = std::size_t(image.width) * std::size_t(image.height);
  if (image.pixels.size() != texels * std::size_t(image.channels)) {
    return Error{what + ": pixels: " + std::to_string(image.pixels.size()) + " bytes for " +
                 std::to_string(texels * std::size_t(image.channels))};
  }
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (image.width > max_size || image.height > max_size) {
    return Error{what + ": larger than GL_MAX_TEXTURE_SIZE (" + std::to_string(max_size) + ")"};
  }
  const std::uint8_t* pixels = image.pixels.data();
  std::vector<std::uint8_t> rgba;
  int channels = image.channels;
  if (channels == 3) {
    // RGB8 is not a required render format; widen to RGBA8 so every texture can be a target too.
    rgba.resize(texels * 4);
    for (std::size_t i = 0; i < texels; ++i) {
      rgba[4 * i + 0] = pixels[3 * i + 0];
      rgba[4 * i + 1] = pixels[3 * i + 1];
      rgba[4 * i + 2] = pixels[3 * i + 2];
      rgba[4 * i + 3] = 255;
    }
    pixels = rgba.data();
    channels = 4;
  }
  const int levels =
      mipmapped ? std::bit_width(static_cast<unsigned>(std::max(image.width, image.height))) : 1;
  gl::Texture texture = gl::create_texture(GL_TEXTURE_2D);
  glTextureStorage2D(texture.id(), levels, channels == 1 ? GL_R8 : GL_RGBA8, image.width, image.height);
  {
    const PixelStoreScope scope;
    glTextureSubImage2D(texture.id(), 0, 0, 0, image.width, image.height, pixel_format(channels),
                        GL_UNSIGNED_BYTE, pixels);
  }
  if (mipmapped) glGenerateTextureMipmap(texture.id());
  glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, mipmapped ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
  glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

}  // namespace herd::render
