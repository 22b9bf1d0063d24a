#include "herd/anim/model_queries.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

TEST(ModelQueries, AModelWithNoTextureHasNoBaseCoatIndex) {
  Model model = two_coat_model();
  for (Material& material : model.materials) material.base_color_texture = -1;
  Result<std::size_t> index = base_coat_index(model);
  ASSERT_FALSE(index.has_value());
  EXPECT_EQ(index.error().message, "model: materials: no base-colour texture to vary");
  // Its flat coat is drawn in UV space, which these primitives have not.
  model.meshes[0].name = "body";
  Result<Image> coat = base_coat_image(model, 64);
  ASSERT_FALSE(coat.has_value());
  EXPECT_EQ(coat.error().message,
            "model: mesh 'body' primitive 0: no TEXCOORD_0 (herd paints coats and their masks in UV space)");
}

// Two untextured primitives on one skin: the left half of UV space in a red factor, the right
// half in white times vertex colours running from black (u = 0.5) to green (u = 1).
Model flat_model() {
  Model model;
  model.materials = {Material{"red", glm::vec4(1.0f, 0.0f, 0.0f, 1.0f), -1},
                     Material{"white", glm::vec4(1.0f), -1}};
  const auto quad = [](float u0, float u1, int material) {
    Primitive p = primitive(material);
    p.positions = {glm::vec3(u0, 0, 0), glm::vec3(u1, 0, 0), glm::vec3(u1, 1, 0), glm::vec3(u0, 1, 0)};
    p.uvs = {glm::vec2(u0, 0), glm::vec2(u1, 0), glm::vec2(u1, 1), glm::vec2(u0, 1)};
    p.indices = {0, 1, 2, 0, 2, 3};
    return p;
  };
  Mesh left{"left", {quad(0.0f, 0.5f, 0)}};
  Mesh right{"right", {quad(0.5f, 1.0f, 1)}};
  right.primitives[0].colors = {glm::vec4(0, 0, 0, 1), glm::vec4(0, 1, 0, 1), glm::vec4(0, 1, 0, 1),
                                glm::vec4(0, 0, 0, 1)};
  model.meshes = {left, right};
  return model;
}

TEST(ModelQueries, WithoutATextureTheCoatIsFlatFactorsAndVertexColours) {
  const Model model = flat_model();
  Result<Image> coat = base_coat_image(model, 16);
  ASSERT_TRUE(coat.has_value()) << coat.error().message;
  EXPECT_EQ(coat->width, 16);
  EXPECT_EQ(coat->height, 16);
  ASSERT_EQ(coat->channels, 3);
  const auto texel = [&](int x, int y) {
    const std::size_t i = (std::size_t(y) * 16 + std::size_t(x)) * 3;
    return glm::ivec3(coat->pixels[i], coat->pixels[i + 1], coat->pixels[i + 2]);
  };
  EXPECT_EQ(texel(2, 5), glm::ivec3(255, 0, 0));  // the red factor, sRGB-encoded
  // The vertex colours rise with u (linear), encoded as sRGB: texel 15's centre is u = 31/32.
  const auto srgb = [](double linear) { return 255.0 * (1.055 * std::pow(linear, 1.0 / 2.4) - 0.055); };
  EXPECT_NEAR(texel(15, 8).y, srgb(30.0 / 32.0), 1.0);
  EXPECT_GT(texel(15, 8).y, texel(10, 8).y);
  EXPECT_EQ(texel(15, 8).x, 0);
  EXPECT_NEAR(texel(8, 8).y, srgb(2.0 / 32.0), 1.0);
  EXPECT_EQ(texel(8, 8).x + texel(8, 8).z, 0);
  // Both primitives are on it.
  EXPECT_TRUE(on_base_coat(model, model.meshes[0].primitives[0]));
  EXPECT_TRUE(on_base_coat(model, model.meshes[1].primitives[0]));
  EXPECT_FALSE(base_coat_image(model, 0).has_value());
}

TEST(ModelQueries, ABakedFlatCoatMakesTheModelTextured) {
  Model model = flat_model();
  model.meshes[1].primitives.push_back(model.meshes[1].primitives[0]);
  model.meshes[1].primitives[1].material = -1;  // a primitive with no material gets one
  const Result<Image> flat = base_coat_image(model, 16);
  ASSERT_TRUE(flat.has_value());
  ASSERT_TRUE(bake_flat_coat(model, 16).has_value());
  Result<std::size_t> index = base_coat_index(model);
  ASSERT_TRUE(index.has_value()) << index.error().message;
  EXPECT_EQ(model.images[*index].pixels, flat->pixels);
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& p : mesh.primitives) {
      EXPECT_TRUE(on_base_coat(model, p));
      EXPECT_EQ(model.materials[std::size_t(p.material)].base_color, glm::vec4(1.0f));
    }
  }
  // Baking again changes nothing: the model is textured now.
  const std::size_t images = model.images.size();
  ASSERT_TRUE(bake_flat_coat(model, 16).has_value());
  EXPECT_EQ(model.images.size(), images);
}

TEST(ModelQueries, APrimitiveWithAnotherTextureIsNotOnTheCoat) {
  const Model model = two_coat_model();  // the coat is image 1; "eyes" (image 0) is another
  EXPECT_TRUE(on_base_coat(model, model.meshes[1].primitives[0]));
  EXPECT_FALSE(on_base_coat(model, model.meshes[1].primitives[1]));
  EXPECT_FALSE(on_base_coat(model, model.meshes[0].primitives[0]));  // untextured
  EXPECT_FALSE(on_base_coat(model, model.meshes[0].primitives[1]));  // no material
}

TEST(ModelQueries, TheBaseCoatIndexIsWhereTheImageIsRead) {
  const Model model = two_coat_model();
  Result<std::size_t> index = base_coat_index(model);
  ASSERT_TRUE(index.has_value()) << index.error().message;
  EXPECT_EQ(*index, 1u);
}

TEST(ModelQueries, TheWalkIsTheRequestedClipElseOneNamedWalkElseTheFirst) {
  Model model;
  EXPECT_EQ(walk_clip(model).error().message, "model: animations: no clip to walk");
  EXPECT_EQ(walk_clip(model, "Run").error().message, "model: animations: no clip to walk");
  model.clips = {RawClip{"idle", 1.0f, {}}, RawClip{"Slow_WALK_loop", 1.0f, {}}, RawClip{"walk", 1.0f, {}}};
  ASSERT_TRUE(walk_clip(model).has_value());
  EXPECT_EQ(*walk_clip(model), 1u);  // the first whose name contains "walk", in any case
  EXPECT_EQ(*walk_clip(model, "walk"), 2u);
  EXPECT_EQ(*walk_clip(model, "idle"), 0u);
  EXPECT_EQ(walk_clip(model, "Run").error().message,
            "model: animations: no clip 'Run' (the clips: 'idle', 'Slow_WALK_loop', 'walk')");
  EXPECT_EQ(walk_clip(model, "IDLE").error().message,
            "model: animations: no clip 'IDLE' (the clips: 'idle', 'Slow_WALK_loop', 'walk')");
  model.clips.erase(model.clips.begin() + 1, model.clips.end());
  model.clips.push_back(RawClip{"trot", 1.0f, {}});
  EXPECT_EQ(*walk_clip(model), 0u);
}

}  // namespace
}  // namespace herd::anim
