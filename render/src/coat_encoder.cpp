#include "herd/render/coat_encoder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include <epoxy/gl.h>

#include "herd/render/shader.hpp"

namespace herd::render {
namespace {

constexpr int group_size = 8;  // local_size of coat_encode.comp.glsl

}  // namespace

std::string_view to_string(CoatFormat format) {
  switch (format) {
    case CoatFormat::rgba8:
      return "rgba8";
    case CoatFormat::bc1:
      return "bc1";
    case CoatFormat::bc7:
      return "bc7";
  }
  return "?";
}

std::optional<CoatFormat> coat_format_named(std::string_view name) {
  for (CoatFormat format : {CoatFormat::rgba8, CoatFormat::bc1, CoatFormat::bc7}) {
    if (name == to_string(format)) return format;
  }
  return std::nullopt;
}

std::uint32_t gl_internal_format(CoatFormat format) {
  switch (format) {
    case CoatFormat::rgba8:
      return GL_RGBA8;
    case CoatFormat::bc1:
      return GL_COMPRESSED_RGB_S3TC_DXT1_EXT;
    case CoatFormat::bc7:
      return GL_COMPRESSED_RGBA_BPTC_UNORM;
  }
  return 0;
}

TextureFormat texture_format(CoatFormat format) {
  switch (format) {
    case CoatFormat::rgba8:
      return TextureFormat::rgba8;
    case CoatFormat::bc1:
      return TextureFormat::bc1;
    case CoatFormat::bc7:
      return TextureFormat::bc7;
  }
  return TextureFormat::rgba8;
}

std::uint32_t gl_srgb_internal_format(CoatFormat format) {
  switch (format) {
    case CoatFormat::rgba8:
      return GL_SRGB8_ALPHA8;
    case CoatFormat::bc1:
      return GL_COMPRESSED_SRGB_S3TC_DXT1_EXT;
    case CoatFormat::bc7:
      return GL_COMPRESSED_SRGB_ALPHA_BPTC_UNORM;
  }
  return 0;
}

// A coat's bytes are its pooled target's: the resource manager counts blocks for the compressed
// formats.
std::size_t level_bytes(int width, int height, CoatFormat format) {
  return target_bytes(TargetKey{std::max(width, 1), std::max(height, 1), texture_format(format), false});
}

int mip_levels(int size) { return std::bit_width(static_cast<unsigned>(std::max(size, 1))); }

std::size_t coat_bytes(int size, CoatFormat format) {
  return target_bytes(TargetKey{std::max(size, 1), std::max(size, 1), texture_format(format), true});
}

gl::Texture create_coat_layers(int size, CoatFormat format, int layers) {
  gl::Texture texture = gl::create_texture(GL_TEXTURE_2D_ARRAY);
  glTextureStorage3D(texture.id(), mip_levels(size), gl_internal_format(format), size, size, layers);
  return texture;
}

Result<anim::Image> read_coat_layer(std::uint32_t layers, int size, int level, int layer) {
  if (level < 0 || level >= mip_levels(size))
    return Error{"coat layer: level: " + std::to_string(level) + " out of range"};
  const int side = std::max(1, size >> level);
  anim::Image image{"coat layer", side, side, 4,
                    std::vector<std::uint8_t>(static_cast<std::size_t>(side) * side * 4)};
  glGetTextureSubImage(layers, level, 0, 0, layer, side, side, 1, GL_RGBA, GL_UNSIGNED_BYTE,
                       static_cast<GLsizei>(image.pixels.size()), image.pixels.data());
  if (glGetError() != GL_NO_ERROR)
    return Error{"coat layer: layer " + std::to_string(layer) + ": could not be read"};
  return image;
}

double chart_psnr(std::span<const anim::Image> coats, std::span<const anim::Image> decoded) {
  double squared = 0.0;
  double samples = 0.0;
  for (std::size_t i = 0; i < std::min(coats.size(), decoded.size()); ++i) {
    const std::vector<std::uint8_t>& a = coats[i].pixels;
    const std::vector<std::uint8_t>& b = decoded[i].pixels;
    for (std::size_t t = 0; t + 3 < std::min(a.size(), b.size()); t += 4) {
      if (a[t + 3] != 255) continue;
      for (int k = 0; k < 3; ++k) {
        const double d = static_cast<double>(a[t + k]) - static_cast<double>(b[t + k]);
        squared += d * d;
      }
      samples += 3.0;
    }
  }
  if (samples == 0.0) return 0.0;
  if (squared == 0.0) return 99.0;
  return 10.0 * std::log10(255.0 * 255.0 * samples / squared);
}

Result<CoatEncoder> CoatEncoder::create() {
  auto bc1 = build_program({"coat_encode.comp.glsl"});
  if (!bc1) return bc1.error();
  auto bc7 = build_program({"coat_encode.comp.glsl"}, "#define HERD_BC7\n");
  if (!bc7) return bc7.error();
  CoatEncoder encoder;
  encoder.small_level_ = gl::create_buffer();
  glNamedBufferStorage(encoder.small_level_.id(), 16, nullptr, 0);  // one BC7 block
  encoder.bc1_ = std::move(bc1).value();
  encoder.bc7_ = std::move(bc7).value();
  for (const gl::Program* program : {&encoder.bc1_, &encoder.bc7_}) {
    glProgramUniform1i(program->id(), glGetUniformLocation(program->id(), "u_source"), 0);
  }
  return encoder;
}

std::uint32_t CoatEncoder::blocks_for(int width, int height, CoatFormat format) const {
  const int across = (width + 3) / 4;
  const int down = (height + 3) / 4;
  const std::pair<int, int> key{across * 65536 + down, static_cast<int>(format)};
  auto found = blocks_.find(key);
  if (found != blocks_.end()) return found->second.id();
  gl::Texture texture = gl::create_texture(GL_TEXTURE_2D);
  glTextureStorage2D(texture.id(), 1, format == CoatFormat::bc1 ? GL_RG32UI : GL_RGBA32UI, across, down);
  return blocks_.emplace(key, std::move(texture)).first->second.id();
}

Status CoatEncoder::encode_level(std::uint32_t source, int level, int size, CoatFormat format,
                                 std::uint32_t destination, int layer) const {
  const int side = std::max(1, size >> level);
  return encode_rows(source, level, size, format, destination, layer, 0, (side + 3) / 4);
}

Status CoatEncoder::encode_rows(std::uint32_t source, int level, int size, CoatFormat format,
                                std::uint32_t destination, int layer, int first_row, int rows) const {
  if (format == CoatFormat::rgba8) return Error{"coat encoder: format: rgba8 is not a compressed format"};
  const int side = std::max(1, size >> level);
  const int across = (side + 3) / 4;
  if (first_row < 0 || rows < 0 || first_row + rows > across) {
    return Error{"coat encoder: rows " + std::to_string(first_row) + " + " + std::to_string(rows) +
                 " outside the level's " + std::to_string(across)};
  }
  if (rows == 0) return Ok{};
  const std::uint32_t blocks = blocks_for(side, side, format);
  const gl::Program& program = format == CoatFormat::bc1 ? bc1_ : bc7_;
  glUseProgram(program.id());
  glProgramUniform1i(program.id(), glGetUniformLocation(program.id(), "u_level"), level);
  glProgramUniform1i(program.id(), glGetUniformLocation(program.id(), "u_first_row"), first_row);
  glBindTextureUnit(0, source);
  glBindImageTexture(0, blocks, 0, GL_FALSE, 0, GL_WRITE_ONLY,
                     format == CoatFormat::bc1 ? GL_RG32UI : GL_RGBA32UI);
  glDispatchCompute(static_cast<GLuint>((across + group_size - 1) / group_size),
                    static_cast<GLuint>((rows + group_size - 1) / group_size), 1);
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
  GLint target = 0;
  glGetTextureParameteriv(destination, GL_TEXTURE_TARGET, &target);
  if (side >= 4) {
    // The blocks as texels of the integer texture, copied into the compressed level: the copy's
    // extent is in the source's texels (blocks), the destination's region is that many blocks,
    // its offset in the level's texels.
    glCopyImageSubData(blocks, GL_TEXTURE_2D, 0, 0, first_row, 0, destination, static_cast<GLenum>(target),
                       level, 0, 4 * first_row, layer, across, rows, 1);
  } else {
    // A level smaller than a block (2² and 1²) is no whole block, which a copy cannot address:
    // its one block goes through a buffer instead, on the GPU (no wait for the dispatch).
    const auto bytes = static_cast<GLsizei>(level_bytes(side, side, format));
    glBindBuffer(GL_PIXEL_PACK_BUFFER, small_level_.id());
    glGetTextureImage(blocks, 0, format == CoatFormat::bc1 ? GL_RG_INTEGER : GL_RGBA_INTEGER, GL_UNSIGNED_INT,
                      bytes, nullptr);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, small_level_.id());
    GLint stored = 0;  // the layer's own format (the sRGB twin, say), which the upload must name
    glGetTextureLevelParameteriv(destination, level, GL_TEXTURE_INTERNAL_FORMAT, &stored);
    if (target == GL_TEXTURE_2D_ARRAY) {
      glCompressedTextureSubImage3D(destination, level, 0, 0, layer, side, side, 1,
                                    static_cast<GLenum>(stored), bytes, nullptr);
    } else {
      glCompressedTextureSubImage2D(destination, level, 0, 0, side, side, static_cast<GLenum>(stored), bytes,
                                    nullptr);
    }
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  }
  glBindImageTexture(0, 0, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RG32UI);
  glBindTextureUnit(0, 0);
  glUseProgram(0);
  return Ok{};
}

Status CoatEncoder::encode(std::uint32_t source, int size, CoatFormat format, std::uint32_t destination,
                           int layer) const {
  for (int level = 0; level < mip_levels(size); ++level) {
    if (Status status = encode_level(source, level, size, format, destination, layer); !status) return status;
  }
  return Ok{};
}

}  // namespace herd::render
