#include "herd/anim/model_queries.hpp"

namespace herd::anim {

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
  (void)flat_size;  // the edge of the flat coat of an untextured model, which is not made yet
  Result<std::size_t> index = base_coat_index(model);
  if (!index) return index.error();
  return model.images[*index];
}

Result<std::size_t> walk_clip(const Model& model) {
  if (model.clips.empty()) return Error{"model: animations: no clip to walk"};
  for (std::size_t i = 0; i < model.clips.size(); ++i) {
    if (model.clips[i].name == "walk") return i;
  }
  return std::size_t{0};
}

}  // namespace herd::anim
