#include "herd/anim/coat_atlas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

namespace herd::anim {

namespace {

// UVs this far outside 0..1 still belong to the texture's own square (exporters round).
constexpr float uv_slack = 1e-3f;

int power_of_two_at_least(int value) {
  int p = 1;
  while (p < value && p < (1 << 30)) p *= 2;
  return p;
}

int power_of_two_at_most(int value) {
  int p = 1;
  while (p * 2 <= value) p *= 2;
  return p;
}

// The texture index a primitive draws, or -1.
int texture_of(const Model& model, const Primitive& primitive) {
  if (primitive.material < 0 || primitive.material >= static_cast<int>(model.materials.size())) return -1;
  const int image = model.materials[static_cast<std::size_t>(primitive.material)].base_color_texture;
  return image >= 0 && image < static_cast<int>(model.images.size()) ? image : -1;
}

bool tiles(const Model& model, int image) {
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      if (texture_of(model, primitive) != image) continue;
      for (const glm::vec2& uv : primitive.uvs) {
        if (uv.x < -uv_slack || uv.y < -uv_slack || uv.x > 1.0f + uv_slack || uv.y > 1.0f + uv_slack)
          return true;
      }
    }
  }
  return false;
}

// A size × size image of `channels`, every byte 0.
Image blank(std::string name, int size, int channels) {
  Image image{std::move(name), size, size, channels, {}};
  image.pixels.assign(
      static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * static_cast<std::size_t>(channels),
      0);
  return image;
}

// Copies `image` (cell × cell) into `atlas` at texel (x0, y0), grey and RGB widened to the
// atlas's channels (alpha opaque); as it is where both have one channel.
void blit(const Image& image, Image& atlas, int x0, int y0) {
  const auto in_channels = static_cast<std::size_t>(image.channels);
  const auto out_channels = static_cast<std::size_t>(atlas.channels);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* from =
          &image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                         static_cast<std::size_t>(x)) *
                        in_channels];
      std::uint8_t* to =
          &atlas.pixels[(static_cast<std::size_t>(y0 + y) * static_cast<std::size_t>(atlas.width) +
                         static_cast<std::size_t>(x0 + x)) *
                        out_channels];
      for (std::size_t c = 0; c < out_channels; ++c) {
        if (c < 3) {
          to[c] = in_channels >= 3 ? from[c] : from[0];  // grey to RGB
        } else {
          to[c] = in_channels == 4 ? from[3] : in_channels == 2 ? from[1] : 255;
        }
      }
    }
  }
}

}  // namespace

Image resize_image(const Image& image, int width, int height) {
  Image out{image.name, width, height, image.channels, {}};
  const int channels = image.channels;
  out.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                    static_cast<std::size_t>(channels));
  if (image.width <= 0 || image.height <= 0 || channels <= 0 || width <= 0 || height <= 0) return out;
  const auto texel = [&](int x, int y, int c) {
    x = std::clamp(x, 0, image.width - 1);
    y = std::clamp(y, 0, image.height - 1);
    return static_cast<double>(
        image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                      static_cast<std::size_t>(x)) *
                         static_cast<std::size_t>(channels) +
                     static_cast<std::size_t>(c)]);
  };
  const double sx = static_cast<double>(image.width) / width;
  const double sy = static_cast<double>(image.height) / height;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) {
        double value = 0.0;
        if (sx >= 1.0 && sy >= 1.0) {
          // Shrinking: the mean of the source texels whose centres fall in this texel's footprint.
          const int x0 = static_cast<int>(std::floor(x * sx));
          const int x1 = std::max(x0 + 1, static_cast<int>(std::floor((x + 1) * sx)));
          const int y0 = static_cast<int>(std::floor(y * sy));
          const int y1 = std::max(y0 + 1, static_cast<int>(std::floor((y + 1) * sy)));
          double sum = 0.0;
          for (int v = y0; v < y1; ++v) {
            for (int u = x0; u < x1; ++u) sum += texel(u, v, c);
          }
          value = sum / static_cast<double>((x1 - x0) * (y1 - y0));
        } else {
          const double u = (x + 0.5) * sx - 0.5;
          const double v = (y + 0.5) * sy - 0.5;
          const int u0 = static_cast<int>(std::floor(u));
          const int v0 = static_cast<int>(std::floor(v));
          const double fu = u - u0;
          const double fv = v - v0;
          value = (texel(u0, v0, c) * (1 - fu) + texel(u0 + 1, v0, c) * fu) * (1 - fv) +
                  (texel(u0, v0 + 1, c) * (1 - fu) + texel(u0 + 1, v0 + 1, c) * fu) * fv;
        }
        out.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                    static_cast<std::size_t>(x)) *
                       static_cast<std::size_t>(channels) +
                   static_cast<std::size_t>(c)] =
            static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
    }
  }
  return out;
}

Result<CoatAtlas> pack_coat_atlas(Model& model, int max_size, std::vector<std::string>* warnings) {
  if (max_size < 1 || max_size > max_atlas_size) {
    return Error{"coat atlas: size " + std::to_string(max_size) + " is not in 1.." +
                 std::to_string(max_atlas_size)};
  }
  // The distinct textures, in the order the primitives first draw them: the first is the coat's.
  std::vector<int> drawn;
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      const int image = texture_of(model, primitive);
      if (image >= 0 && std::find(drawn.begin(), drawn.end(), image) == drawn.end()) drawn.push_back(image);
    }
  }
  if (drawn.size() < 2) return CoatAtlas{};
  std::vector<int> packed;
  for (const int image : drawn) {
    if (tiles(model, image)) {
      if (warnings != nullptr) {
        warnings->push_back(
            "images[" + std::to_string(image) + "] \"" + model.images[static_cast<std::size_t>(image)].name +
            "\": its UVs leave 0..1 (a tiling texture), so it cannot share the coat; drawn as it is, "
            "not varied");
      }
      // The coat's own texture tiling: nothing else can join it.
      if (image == drawn.front()) return CoatAtlas{};
      continue;
    }
    packed.push_back(image);
  }
  if (packed.size() < 2) return CoatAtlas{};

  CoatAtlas result;
  result.textures = static_cast<int>(packed.size());
  result.cells = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(packed.size()))));
  int largest = 1;
  int channels = 3;
  for (const int image : packed) {
    const Image& texture = model.images[static_cast<std::size_t>(image)];
    largest = std::max({largest, texture.width, texture.height});
    channels = std::max(channels, texture.channels == 2 ? 4 : texture.channels);
  }
  result.size = std::min(power_of_two_at_least(result.cells * largest), power_of_two_at_most(max_size));
  const int cell = result.size / result.cells;
  if (cell < 1)
    return Error{"coat atlas: " + std::to_string(packed.size()) + " textures do not fit " +
                 std::to_string(result.size) + " texels"};

  Image atlas = blank("coat_atlas", result.size, channels);
  const auto cell_origin = [&](std::size_t k) {
    return glm::ivec2(static_cast<int>(k) % result.cells * cell, static_cast<int>(k) / result.cells * cell);
  };
  for (std::size_t k = 0; k < packed.size(); ++k) {
    const glm::ivec2 at = cell_origin(k);
    blit(resize_image(model.images[static_cast<std::size_t>(packed[k])], cell, cell), atlas, at.x, at.y);
  }
  // UVs into their texture's cell.
  const float scale = static_cast<float>(cell) / static_cast<float>(result.size);
  for (Mesh& mesh : model.meshes) {
    for (Primitive& primitive : mesh.primitives) {
      const auto k = std::find(packed.begin(), packed.end(), texture_of(model, primitive));
      if (k == packed.end()) continue;
      const glm::vec2 origin = glm::vec2(cell_origin(static_cast<std::size_t>(k - packed.begin()))) /
                               static_cast<float>(result.size);
      for (glm::vec2& uv : primitive.uvs) uv = origin + glm::clamp(uv, 0.0f, 1.0f) * scale;
    }
  }
  // Masks (one channel), made for the coat's texture, into its cell.
  for (Image& mask : model.masks) {
    Image placed = blank(mask.name, result.size, mask.channels);
    blit(resize_image(mask, cell, cell), placed, 0, 0);
    mask = std::move(placed);
  }
  // The atlas in the coat's place; the other packed images go, the materials follow.
  const int coat = packed.front();
  std::vector<int> renumbered(model.images.size(), -1);
  std::vector<Image> images;
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const bool gone = std::find(packed.begin() + 1, packed.end(), static_cast<int>(i)) != packed.end();
    if (gone) continue;
    renumbered[i] = static_cast<int>(images.size());
    images.push_back(static_cast<int>(i) == coat ? std::move(atlas) : std::move(model.images[i]));
  }
  for (Material& material : model.materials) {
    const int image = material.base_color_texture;
    if (image < 0 || image >= static_cast<int>(renumbered.size())) continue;
    const bool in_atlas = std::find(packed.begin(), packed.end(), image) != packed.end();
    material.base_color_texture =
        in_atlas ? renumbered[static_cast<std::size_t>(coat)] : renumbered[static_cast<std::size_t>(image)];
  }
  model.images = std::move(images);
  return result;
}

}  // namespace herd::anim
