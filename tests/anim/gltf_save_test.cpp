#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "gltf_test_support.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/image_io.hpp"

namespace herd::anim {
namespace {

using test::expect_same_model;
using test::GlbParts;
using test::ScratchDir;

TEST(GltfSave, RoundTripGivesBackTheSameModel) {
  ScratchDir dir;
  const Model model = test::two_joint_quad();
  const auto path = dir / "quad.glb";
  ASSERT_TRUE(save_glb(model, path).has_value());
  std::vector<std::string> warnings;
  auto loaded = load_gltf(path, &warnings);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  expect_same_model(model, *loaded);
  // A second round trip is byte-identical: nothing drifts.
  const auto again = dir / "again.glb";
  ASSERT_TRUE(save_glb(*loaded, again).has_value());
  EXPECT_TRUE(test::read_bytes(path) == test::read_bytes(again));
}

TEST(GltfSave, WritesAWellFormedGlb) {
  ScratchDir dir;
  const auto path = dir / "quad.glb";
  ASSERT_TRUE(save_glb(test::two_joint_quad(), path).has_value());
  const auto bytes = test::read_bytes(path);
  ASSERT_GE(bytes.size(), 28u);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), "glTF");
  EXPECT_EQ(test::u32_at(bytes, 4), 2u);
  EXPECT_EQ(test::u32_at(bytes, 8), bytes.size());
  const std::uint32_t json_length = test::u32_at(bytes, 12);
  EXPECT_EQ(json_length % 4, 0u);
  EXPECT_EQ(test::u32_at(bytes, 16), 0x4E4F534Au);
  const std::size_t bin_at = 20 + json_length;
  EXPECT_EQ(test::u32_at(bytes, bin_at + 4), 0x004E4942u);
  EXPECT_EQ(bin_at + 8 + test::u32_at(bytes, bin_at), bytes.size());

  const GlbParts parts = test::split_glb(bytes);
  const auto& json = parts.json;
  EXPECT_EQ(json["asset"]["version"], "2.0");
  EXPECT_EQ(json["buffers"][0]["byteLength"], parts.bin.size());
  EXPECT_FALSE(json["buffers"][0].contains("uri"));
  for (const auto& view : json["bufferViews"]) {
    EXPECT_EQ(view.value("byteOffset", std::size_t{0}) % 4, 0u);
    EXPECT_LE(view.value("byteOffset", std::size_t{0}) + view.value("byteLength", std::size_t{0}),
              parts.bin.size());
    EXPECT_FALSE(view.contains("byteStride"));
  }
  EXPECT_EQ(json["scene"], 0);
  EXPECT_EQ(json["skins"][0]["skeleton"], 0);
  EXPECT_EQ(json["skins"][0]["joints"], nlohmann::json::array({0, 1}));
  const auto& ibm = json["accessors"][json["skins"][0]["inverseBindMatrices"].get<int>()];
  EXPECT_EQ(ibm["type"], "MAT4");
  EXPECT_EQ(ibm["count"], 2);
  EXPECT_FALSE(json["bufferViews"][ibm["bufferView"].get<int>()].contains("target"));

  const auto& primitive = json["meshes"][0]["primitives"][0];
  const auto& position = json["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(position["min"], nlohmann::json::array({-0.5, 0.0, 0.25}));
  EXPECT_EQ(position["max"], nlohmann::json::array({0.5, 2.0, 0.25}));
  EXPECT_EQ(json["bufferViews"][position["bufferView"].get<int>()]["target"], 34962);
  const auto& joints = json["accessors"][primitive["attributes"]["JOINTS_0"].get<int>()];
  EXPECT_EQ(joints["componentType"], 5121);  // UNSIGNED_BYTE for two joints
  EXPECT_EQ(joints["type"], "VEC4");
  const auto& indices = json["accessors"][primitive["indices"].get<int>()];
  EXPECT_EQ(indices["componentType"], 5123);
  EXPECT_EQ(json["bufferViews"][indices["bufferView"].get<int>()]["target"], 34963);

  // The mesh node is a scene root with its skin; the texture has a sampler and a PNG source.
  const auto& scene_nodes = json["scenes"][0]["nodes"];
  EXPECT_EQ(scene_nodes, nlohmann::json::array({0, 2}));
  EXPECT_EQ(json["nodes"][2]["mesh"], 0);
  EXPECT_EQ(json["nodes"][2]["skin"], 0);
  EXPECT_EQ(json["textures"][0]["sampler"], 0);
  EXPECT_EQ(json["images"][0]["mimeType"], "image/png");
  EXPECT_EQ(json["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
  EXPECT_EQ(json["extras"]["herd_masks"][0]["name"], "coat");
  EXPECT_EQ(json["extras"]["herd_masks"][0]["image"], 1);

  // Every animation input has bounds; the two channels keyed at {0, 0.9} share one.
  std::set<int> inputs;
  for (const auto& sampler : json["animations"][0]["samplers"]) {
    const auto& input = json["accessors"][sampler["input"].get<int>()];
    EXPECT_TRUE(input.contains("min") && input.contains("max"));
    inputs.insert(sampler["input"].get<int>());
  }
  EXPECT_EQ(inputs.size(), 3u);
  EXPECT_EQ(json["animations"][0]["samplers"][2]["interpolation"], "CUBICSPLINE");
  EXPECT_EQ(json["animations"][0]["extras"]["duration"], 1.0);
}

TEST(GltfSave, ManyJointsUseShortJointIndices) {
  ScratchDir dir;
  Model model = test::two_joint_quad();
  for (int j = 2; j < 300; ++j) {
    RawJoint joint;
    joint.name = "extra_" + std::to_string(j);
    joint.parent = j - 1;
    model.skeleton.joints.push_back(joint);
  }
  model.meshes[0].primitives[0].joints[3] = {299, 0, 0, 0};
  const auto path = dir / "many.glb";
  ASSERT_TRUE(save_glb(model, path).has_value());
  const auto parts = test::split_glb(test::read_bytes(path));
  const auto& primitive = parts.json["meshes"][0]["primitives"][0];
  EXPECT_EQ(parts.json["accessors"][primitive["attributes"]["JOINTS_0"].get<int>()]["componentType"], 5123);
  auto loaded = load_gltf(path);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_EQ(loaded->skeleton.joints.size(), 300u);
  EXPECT_EQ(loaded->meshes[0].primitives[0].joints[3][0], 299);
}

TEST(GltfSave, WritesValidatorFriendlyInfluences) {
  ScratchDir dir;
  Model model = test::two_joint_quad();
  Primitive& quad = model.meshes[0].primitives[0];
  quad.weights[0] = {0.3f, 0.3f, 0.3f, 0.0f};  // sums to 0.9
  quad.joints[0] = {1, 0, 1, 1};               // joint 1 twice, and a zero-weight slot with joint 1
  const auto path = dir / "influences.glb";
  ASSERT_TRUE(save_glb(model, path).has_value());
  auto loaded = load_gltf(path);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const Primitive& back = loaded->meshes[0].primitives[0];
  EXPECT_FLOAT_EQ(back.weights[0][0], 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(back.weights[0][1], 1.0f / 3.0f);
  EXPECT_EQ(back.weights[0][2], 0.0f);
  EXPECT_EQ(back.joints[0][0], 1);
  EXPECT_EQ(back.joints[0][1], 0);
  EXPECT_EQ(back.joints[0][2], 0);
  EXPECT_EQ(back.joints[0][3], 0);
  for (const glm::vec4& w : back.weights) {
    EXPECT_NEAR(double(w.x) + double(w.y) + double(w.z) + double(w.w), 1.0, 1e-7);
  }
}

TEST(GltfSave, RefusesAnInconsistentModelAndWritesNothing) {
  ScratchDir dir;
  const auto path = dir / "bad.glb";
  struct Case {
    const char* expected;
    void (*spoil)(Model&);
  };
  const Case cases[] = {
      {"skeleton: no joints", [](Model& m) { m.skeleton.joints.clear(); }},
      {"does not come before it", [](Model& m) { m.skeleton.joints[0].parent = 1; }},
      {"UVs do not match positions", [](Model& m) { m.meshes[0].primitives[0].uvs.pop_back(); }},
      {"is not below the vertex count", [](Model& m) { m.meshes[0].primitives[0].indices[2] = 4; }},
      {"uses joint 7", [](Model& m) { m.meshes[0].primitives[0].joints[1][0] = 7; }},
      {"material 3 out of range", [](Model& m) { m.meshes[0].primitives[0].material = 3; }},
      {"image 2 out of range", [](Model& m) { m.materials[0].base_color_texture = 2; }},
      {"increasing", [](Model& m) { m.clips[0].channels[0].times[1] = 0.0f; }},
      {"values for", [](Model& m) { m.clips[0].channels[0].values.pop_back(); }},
      {"pixel bytes", [](Model& m) { m.images[0].pixels.pop_back(); }},
  };
  for (const Case& c : cases) {
    Model model = test::two_joint_quad();
    c.spoil(model);
    const Status status = save_glb(model, path);
    ASSERT_FALSE(status.has_value()) << c.expected;
    EXPECT_NE(status.error().message.find(c.expected), std::string::npos) << status.error().message;
    EXPECT_EQ(status.error().message.rfind(path.string() + ": ", 0), 0u) << status.error().message;
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  }
}

// An image handed in already encoded is embedded as it is: the file is the one save_glb makes
// by encoding it. One of another size, or bytes that are no PNG, are refused; nothing is written.
TEST(GltfSave, EmbedsImagesGivenAlreadyEncoded) {
  ScratchDir dir;
  const Model model = test::two_joint_quad();
  ASSERT_FALSE(model.images.empty());
  const auto encoding = dir / "encoding.glb";
  ASSERT_TRUE(save_glb(model, encoding).has_value());
  auto png = encode_png(model.images[0]);
  ASSERT_TRUE(png.has_value()) << png.error().message;
  const auto given = dir / "given.glb";
  std::vector<std::vector<std::uint8_t>> encoded(model.images.size());
  encoded[0] = *png;
  const Status saved = save_glb(model, given, encoded);
  ASSERT_TRUE(saved.has_value()) << saved.error().message;
  EXPECT_TRUE(test::read_bytes(encoding) == test::read_bytes(given));

  Image other = model.images[0];
  other.width *= 2;
  other.pixels.resize(other.pixels.size() * 2);
  auto wrong_size = encode_png(other);
  ASSERT_TRUE(wrong_size.has_value());
  const auto refused = dir / "refused.glb";
  for (const auto& [bytes, expected] :
       {std::pair{*wrong_size, std::string("the PNG given for it is ")},
        std::pair{std::vector<std::uint8_t>(40, 7), std::string("the bytes given for it are not a PNG")}}) {
    encoded[0] = bytes;
    const Status status = save_glb(model, refused, encoded);
    ASSERT_FALSE(status.has_value()) << expected;
    EXPECT_NE(status.error().message.find("images[0]: " + expected), std::string::npos)
        << status.error().message;
    EXPECT_EQ(status.error().message.rfind(refused.string() + ": ", 0), 0u) << status.error().message;
    EXPECT_FALSE(std::filesystem::exists(refused));
  }
}

TEST(GltfSave, ReportsAnUnwritablePath) {
  ScratchDir dir;
  const auto path = dir / "no_such_dir" / "x.glb";
  const Status status = save_glb(test::two_joint_quad(), path);
  ASSERT_FALSE(status.has_value());
  EXPECT_NE(status.error().message.find("cannot open for writing"), std::string::npos)
      << status.error().message;
}

TEST(GltfSave, HorseRoundTrip) {
  ScratchDir dir;
  const Model horse = build_horse();
  const auto path = dir / "horse.glb";
  const Status saved = save_glb(horse, path);
  ASSERT_TRUE(saved.has_value()) << saved.error().message;
  std::vector<std::string> warnings;
  auto loaded = load_gltf(path, &warnings);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(loaded->skeleton.joints.size(), 48u);
  EXPECT_EQ(loaded->masks.size(), horse.masks.size());
  expect_same_model(horse, *loaded);
}

}  // namespace
}  // namespace herd::anim
