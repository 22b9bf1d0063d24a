#include "herd/anim/model_queries.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>

#include "herd/anim/uv_raster.hpp"

namespace herd::anim {
namespace {

// Linear [0, 1] to an sRGB byte: the coat's texels are sRGB, as every base-colour texture's.
std::uint8_t srgb_byte(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return static_cast<std::uint8_t>(std::lround(s * 255.0f));
}

glm::vec4 factor_of(const Model& model, const Primitive& primitive) {
  if (primitive.material < 0 || primitive.material >= static_cast<int>(model.materials.size()))
    return glm::vec4(1.0f);
  return model.materials[static_cast<std::size_t>(primitive.material)].base_color;
}

// The coat of a model with no base-colour texture: every primitive's base colour factor, times
// its vertex colours where it has them, painted at its UVs over the first primitive's factor.
Result<Image> flat_coat(const Model& model, int size) {
  if (size <= 0 || size > 8192) {
    return Error{"model: materials: no base-colour texture, and the flat coat's size " +
                 std::to_string(size) + " is not 1 to 8192"};
  }
  const Primitive* first = nullptr;
  for (const Mesh& mesh : model.meshes) {
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      if (mesh.primitives[p].uvs.empty()) {
        return Error{"model: mesh '" + mesh.name + "' primitive " + std::to_string(p) +
                     ": no TEXCOORD_0 (herd paints coats and their masks in UV space)"};
      }
      if (first == nullptr) first = &mesh.primitives[p];
    }
  }
  if (first == nullptr) return Error{"model: meshes: no primitive to make a coat for"};
  Image image;
  image.name = "flat_coat";
  image.width = size;
  image.height = size;
  image.channels = 3;
  const std::size_t texels = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  image.pixels.resize(texels * 3);
  const glm::vec4 background = factor_of(model, *first);
  for (std::size_t t = 0; t < texels; ++t) {
    for (int c = 0; c < 3; ++c) image.pixels[3 * t + static_cast<std::size_t>(c)] = srgb_byte(background[c]);
  }
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      const glm::vec4 factor = factor_of(model, primitive);
      const bool coloured =
          primitive.colors.size() == primitive.positions.size() && !primitive.colors.empty();
      if (primitive.uvs.size() != primitive.positions.size()) continue;  // a loader's model never has this
      const UvRaster raster = rasterize_uv(primitive.uvs, primitive.indices, size, size);
      for (std::size_t t = 0; t < texels; ++t) {
        const std::int32_t triangle = raster.triangle[t];
        if (triangle < 0) continue;
        glm::vec4 colour = factor;
        if (coloured) {
          const glm::vec3 b = raster.barycentric[t];
          const std::size_t at = 3 * static_cast<std::size_t>(triangle);
          colour *= b.x * primitive.colors[primitive.indices[at]] +
                    b.y * primitive.colors[primitive.indices[at + 1]] +
                    b.z * primitive.colors[primitive.indices[at + 2]];
        }
        for (int c = 0; c < 3; ++c) image.pixels[3 * t + static_cast<std::size_t>(c)] = srgb_byte(colour[c]);
      }
    }
  }
  return image;
}

}  // namespace

Result<std::size_t> base_coat_index(const Model& model) {
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      if (primitive.material < 0 || primitive.material >= static_cast<int>(model.materials.size())) continue;
      const int image = model.materials[static_cast<std::size_t>(primitive.material)].base_color_texture;
      if (image >= 0 && image < static_cast<int>(model.images.size())) return static_cast<std::size_t>(image);
    }
  }
  return Error{"model: materials: no base-colour texture to vary"};
}

Result<Image> base_coat_image(const Model& model, int flat_size) {
  Result<std::size_t> index = base_coat_index(model);
  if (!index) return flat_coat(model, flat_size);
  return model.images[*index];
}

Status bake_flat_coat(Model& model, int flat_size) {
  if (base_coat_index(model)) return Ok{};
  Result<Image> coat = flat_coat(model, flat_size);
  if (!coat) return coat.error();
  const int image = static_cast<int>(model.images.size());
  model.images.push_back(std::move(coat).value());
  int plain = -1;  // the material given to primitives that had none
  for (Mesh& mesh : model.meshes) {
    for (Primitive& primitive : mesh.primitives) {
      if (primitive.material >= 0 && primitive.material < static_cast<int>(model.materials.size())) continue;
      if (plain < 0) {
        plain = static_cast<int>(model.materials.size());
        model.materials.push_back(Material{"flat_coat", glm::vec4(1.0f), image});
      }
      primitive.material = plain;
    }
  }
  for (Material& material : model.materials) {
    material.base_color = glm::vec4(1.0f);
    material.base_color_texture = image;
  }
  return Ok{};
}

bool on_base_coat(const Model& model, const Primitive& primitive) {
  const Result<std::size_t> coat = base_coat_index(model);
  if (!coat) return true;  // the flat coat paints every primitive
  if (primitive.material < 0 || primitive.material >= static_cast<int>(model.materials.size())) return false;
  return model.materials[static_cast<std::size_t>(primitive.material)].base_color_texture ==
         static_cast<int>(*coat);
}

Result<std::size_t> walk_clip(const Model& model, std::string_view requested) {
  if (model.clips.empty()) return Error{"model: animations: no clip to walk"};
  if (!requested.empty()) {
    for (std::size_t i = 0; i < model.clips.size(); ++i) {
      if (model.clips[i].name == requested) return i;
    }
    std::string clips;
    for (const RawClip& clip : model.clips) clips += (clips.empty() ? "'" : ", '") + clip.name + "'";
    return Error{"model: animations: no clip '" + std::string(requested) + "' (the clips: " + clips + ")"};
  }
  for (std::size_t i = 0; i < model.clips.size(); ++i) {
    std::string lower = model.clips[i].name;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("walk") != std::string::npos) return i;
  }
  return std::size_t{0};
}

}  // namespace herd::anim
