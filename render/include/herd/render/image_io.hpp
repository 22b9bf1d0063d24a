#pragma once
// Moving pixels between GL textures, memory and files: read a texture back, export it to PNG or
// EXR, load an image or mask file, upload an Image as a texture. Files go through OpenImageIO;
// writes go to a temporary file in the same folder, renamed into place when complete. Rows are
// top to bottom everywhere: texture row 0 (t = 0) is the image's first row, matching UV (0,0).

#include <cstdint>
#include <filesystem>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"

namespace herd::render {

/// A float image, rows top to bottom, channels interleaved.
struct FloatImage {
  int width = 0;
  int height = 0;
  int channels = 0;  ///< 1 to 4
  std::vector<float> pixels;
};

/// Width, height and channel count of a texture level (channels from its internal format).
struct TextureLevelInfo {
  int width = 0;
  int height = 0;
  int channels = 0;
  bool is_float = false;  ///< 16- or 32-bit float internal format
};

/// Describes level `level` of a 2D texture; an Error if the texture or level does not exist.
[[nodiscard]] Result<TextureLevelInfo> texture_level_info(std::uint32_t texture, int level = 0);

/// Reads a 2D texture level back as 8-bit; `channels` 1, 2, 3 or 4, 0 = the texture's own count.
[[nodiscard]] Result<anim::Image> read_texture(std::uint32_t texture, int channels = 0, int level = 0);
/// Reads a 2D texture level back as floats (unnormalised for float formats, 0..1 for unorm).
[[nodiscard]] Result<FloatImage> read_texture_float(std::uint32_t texture, int channels = 0, int level = 0);

/// Reads a frame as drawn so far, `width` × `height` from the bottom left of `framebuffer`'s
/// colour attachment 0 (0: the window's back buffer, a screenshot taken before the swap), as
/// RGBA8, rows top to bottom as seen on screen. An Error ("size WxH is empty", "readback
/// failed") for the caller to name.
[[nodiscard]] Result<anim::Image> read_frame(std::uint32_t framebuffer, int width, int height);

/// Writes a texture level to `file`: ".png" as 8-bit, ".exr" as half float; other extensions
/// are an Error. `channels` as in read_texture.
[[nodiscard]] Status export_texture(std::uint32_t texture, const std::filesystem::path& file,
                                    int channels = 0, int level = 0);

/// Writes an 8-bit image to any format OpenImageIO knows by the extension (PNG, TIFF, JPEG...).
[[nodiscard]] Status write_image(const anim::Image& image, const std::filesystem::path& file);
/// Writes a float image; EXR keeps it as half float, 8-bit formats quantise it (clamped 0..1).
[[nodiscard]] Status write_image(const FloatImage& image, const std::filesystem::path& file);

/// Loads an image file as 8-bit; `channels` 0 keeps the file's count, else 1 (the first channel),
/// 3 or 4 (alpha 255 when missing). PNG and JPEG are decoded by anim::decode_image (what libpng
/// says ends up in the Error, never on stderr), other formats by OpenImageIO; files and images
/// are bounded by anim::limits (max_file_bytes, max_image_side). Errors name the file.
[[nodiscard]] Result<anim::Image> load_image(const std::filesystem::path& file, int channels = 0);
/// Loads a variation mask: a single-channel 8-bit image (the first channel of the file).
[[nodiscard]] Result<anim::Image> load_mask(const std::filesystem::path& file);

/// Uploads an 8-bit image as an immutable GL_TEXTURE_2D (R8, RG8, RGBA8; RGB becomes RGBA8 with
/// alpha 255), with a full mip chain generated when `mipmapped`. An Error for an empty or
/// inconsistent image or one larger than GL_MAX_TEXTURE_SIZE.
[[nodiscard]] Result<gl::Texture> upload_texture(const anim::Image& image, bool mipmapped = false);

}  // namespace herd::render
