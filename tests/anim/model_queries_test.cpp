#include "herd/anim/model_queries.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace herd::anim {
namespace {

Image image(const std::string& name, std::uint8_t value) {
  return Image{name, 2, 2, 1, {value, value, value, value}};
}

Primitive primitive(int material) {
  Primitive p;
  p.material = material;
  return p;
}

// Materials listed in another order than the primitives use them, so "the first textured
// material" and "the first primitive's textured material" name different images.
Model two_coat_model() {
  Model model;
  model.images = {image("eyes", 10), image("coat", 20), image("spare", 30)};
  model.materials = {Material{"eyes", glm::vec4(1.0f), 0}, Material{"plain", glm::vec4(1.0f), -1},
                     Material{"coat", glm::vec4(1.0f), 1}};
  Mesh first;
  first.primitives = {primitive(1), primitive(-1), primitive(7)};  // untextured, none, out of range
  Mesh second;
  second.primitives = {primitive(2), primitive(0)};
  model.meshes = {first, second};
  return model;
}

TEST(ModelQueries, TheBaseCoatIsTheFirstPrimitivesTexture) {
  const Model model = two_coat_model();
  Result<Image> coat = base_coat_image(model, 64);
  ASSERT_TRUE(coat.has_value()) << coat.error().message;
  EXPECT_EQ(coat->name, "coat");
  EXPECT_EQ(coat->pixels, model.images[1].pixels);
}

TEST(ModelQueries, ATextureIndexOutOfRangeIsPassedOver) {
  Model model = two_coat_model();
  model.materials[2].base_color_texture = 9;
  Result<Image> coat = base_coat_image(model, 64);
  ASSERT_TRUE(coat.has_value()) << coat.error().message;
  EXPECT_EQ(coat->name, "eyes");
}

TEST(ModelQueries, AModelWithNoTextureHasNoBaseCoat) {
  Model model = two_coat_model();
  for (Material& material : model.materials) material.base_color_texture = -1;
  Result<Image> coat = base_coat_image(model, 64);
  ASSERT_FALSE(coat.has_value());
  EXPECT_EQ(coat.error().message, "model: materials: no base-colour texture to vary");
  Result<std::size_t> index = base_coat_index(model);
  ASSERT_FALSE(index.has_value());
  EXPECT_EQ(index.error().message, "model: materials: no base-colour texture to vary");
}

TEST(ModelQueries, TheBaseCoatIndexIsWhereTheImageIsRead) {
  const Model model = two_coat_model();
  Result<std::size_t> index = base_coat_index(model);
  ASSERT_TRUE(index.has_value()) << index.error().message;
  EXPECT_EQ(*index, 1u);
}

TEST(ModelQueries, TheWalkIsTheClipNamedWalkElseTheFirst) {
  Model model;
  EXPECT_EQ(walk_clip(model).error().message, "model: animations: no clip to walk");
  model.clips = {RawClip{"idle", 1.0f, {}}, RawClip{"Walk", 1.0f, {}}, RawClip{"walk", 1.0f, {}}};
  ASSERT_TRUE(walk_clip(model).has_value());
  EXPECT_EQ(*walk_clip(model), 2u);
  model.clips.pop_back();
  EXPECT_EQ(*walk_clip(model), 0u);
}

}  // namespace
}  // namespace herd::anim
