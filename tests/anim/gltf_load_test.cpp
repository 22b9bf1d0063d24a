#include <gtest/gtest.h>

#include <random>

#include "gltf_test_support.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/anim/limits.hpp"

namespace herd::anim {
namespace {

using test::GlbParts;
using test::ScratchDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool any_contains(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& line : lines) {
    if (contains(line, part)) return true;
  }
  return false;
}

// The quad, saved and split so a test can spoil one element and write it back.
class GltfLoad : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(save_glb(test::two_joint_quad(), dir_ / "quad.glb").has_value());
    parts_ = test::split_glb(test::read_bytes(dir_ / "quad.glb"));
  }

  std::filesystem::path write(const GlbParts& parts, const std::string& name = "spoilt.glb") {
    const auto path = dir_ / name;
    test::write_bytes(path, test::join_glb(parts));
    return path;
  }

  // Loads and expects an error "PATH: <part>..." on one line.
  std::string expect_error(const std::filesystem::path& path, const std::string& part) {
    auto loaded = load_gltf(path);
    EXPECT_FALSE(loaded.has_value()) << "expected an error containing: " << part;
    if (loaded.has_value()) return {};
    const std::string& message = loaded.error().message;
    EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
    EXPECT_TRUE(contains(message, part)) << message;
    EXPECT_FALSE(contains(message, "\n")) << message;
    return message;
  }

  nlohmann::json& primitive() { return parts_.json["meshes"][0]["primitives"][0]; }

  ScratchDir dir_;
  GlbParts parts_;
};

TEST_F(GltfLoad, MissingUvsNameTheFileAndPrimitive) {
  primitive()["attributes"].erase("TEXCOORD_0");
  const auto path = write(parts_);
  auto loaded = load_gltf(path);
  ASSERT_FALSE(loaded.has_value());
  EXPECT_EQ(loaded.error().message, path.string() + ": meshes[0].primitives[0] (\"" +
                                        parts_.json["meshes"][0]["name"].get<std::string>() +
                                        "\"): no TEXCOORD_0 (herd paints coats and their masks in UV space)");
}

TEST_F(GltfLoad, MissingSkin) {
  parts_.json.erase("skins");
  for (auto& node : parts_.json["nodes"]) node.erase("skin");
  expect_error(write(parts_), "no skin");
}

TEST_F(GltfLoad, MissingJointsOrPosition) {
  primitive()["attributes"].erase("JOINTS_0");
  expect_error(write(parts_), "meshes[0].primitives[0]: no JOINTS_0/WEIGHTS_0");
  primitive()["attributes"].erase("POSITION");
  expect_error(write(parts_), "meshes[0].primitives[0]: no POSITION");
}

TEST_F(GltfLoad, AccessorIndexOutOfRange) {
  primitive()["attributes"]["POSITION"] = 999;
  expect_error(write(parts_), "meshes[0].primitives[0].attributes.POSITION: accessor 999 out of range");
}

TEST_F(GltfLoad, AccessorLongerThanItsBufferView) {
  parts_.json["accessors"][primitive()["attributes"]["NORMAL"].get<int>()]["count"] = 1000;
  expect_error(write(parts_), "do not fit");
}

TEST_F(GltfLoad, BufferViewOutsideTheBuffer) {
  parts_.json["bufferViews"][0]["byteOffset"] = 1u << 30;
  expect_error(write(parts_), "lie outside buffer 0");
}

TEST_F(GltfLoad, ImageBufferViewOutsideTheBuffer) {
  parts_.json["bufferViews"][parts_.json["images"][0]["bufferView"].get<int>()]["byteLength"] = 1u << 30;
  expect_error(write(parts_), "images[0] (\"coat_texture\"): bufferViews[");
}

TEST_F(GltfLoad, WrongAccessorFormat) {
  parts_.json["accessors"][primitive()["attributes"]["POSITION"].get<int>()]["type"] = "VEC2";
  expect_error(write(parts_), "unexpected format VEC2 of FLOAT");
}

TEST_F(GltfLoad, JointIndexBeyondTheSkin) {
  parts_.json["skins"][0]["joints"] = nlohmann::json::array({0});
  expect_error(write(parts_), "JOINTS_0: vertex 1 uses joint 1, the skin has 1 joints");
}

TEST_F(GltfLoad, VertexIndexBeyondTheVertices) {
  std::vector<std::uint16_t> indices = {0, 1, 7};
  primitive()["indices"] = test::append_accessor(parts_, indices.data(), 6, 5123, "SCALAR", 3, false);
  expect_error(write(parts_), "meshes[0].primitives[0].indices: index 7 at position 2");
}

TEST_F(GltfLoad, NodeLoopAndSharedChild) {
  parts_.json["nodes"][2]["children"] = nlohmann::json::array({1});
  expect_error(write(parts_), "nodes[2].children: nodes[1] has more than one parent");
  parts_.json["nodes"][2].erase("children");
  parts_.json["scenes"][0]["nodes"] = nlohmann::json::array({2});
  parts_.json["nodes"][1]["children"] = nlohmann::json::array({0});
  parts_.json["nodes"][0]["children"] = nlohmann::json::array({1});
  expect_error(write(parts_), "node loop");
}

TEST_F(GltfLoad, UnsupportedFeatures) {
  parts_.json["extensionsUsed"] = nlohmann::json::array({"KHR_draco_mesh_compression"});
  parts_.json["extensionsRequired"] = nlohmann::json::array({"KHR_draco_mesh_compression"});
  expect_error(write(parts_), "extensionsRequired: KHR_draco_mesh_compression is not supported");
  parts_.json.erase("extensionsUsed");
  parts_.json.erase("extensionsRequired");
  auto& normal = parts_.json["accessors"][primitive()["attributes"]["NORMAL"].get<int>()];
  normal["sparse"] = {{"count", 1},
                      {"indices", {{"bufferView", normal["bufferView"]}, {"componentType", 5123}}},
                      {"values", {{"bufferView", normal["bufferView"]}}}};
  expect_error(write(parts_), "sparse accessors are not supported");
}

TEST_F(GltfLoad, MorphTargetsAreIgnoredWithAWarning) {
  primitive()["targets"] = nlohmann::json::array({{{"POSITION", primitive()["attributes"]["NORMAL"]}}});
  std::vector<std::string> warnings;
  auto loaded = load_gltf(write(parts_), &warnings);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_TRUE(any_contains(warnings, "meshes[0].primitives[0]: morph targets are ignored"));
}

TEST_F(GltfLoad, TruncatedAndMalformedContainers) {
  const auto bytes = test::join_glb(parts_);
  const auto header_only = dir_ / "header.glb";
  test::write_bytes(header_only, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + 10));
  expect_error(header_only, "truncated GLB header (10 bytes, 12 needed)");

  const auto half = dir_ / "half.glb";
  test::write_bytes(
      half, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + std::ptrdiff_t(bytes.size() / 2)));
  expect_error(half, "truncated: the GLB header declares");

  auto long_json = bytes;
  const std::uint32_t huge = 1u << 30;
  std::memcpy(long_json.data() + 12, &huge, 4);
  const auto bad_chunk = dir_ / "bad_chunk.glb";
  test::write_bytes(bad_chunk, long_json);
  expect_error(bad_chunk, "JSON chunk length 1073741824 runs past the end of the file");

  auto long_bin = bytes;
  const std::size_t bin_at = 20 + test::u32_at(bytes, 12);
  std::memcpy(long_bin.data() + bin_at, &huge, 4);
  test::write_bytes(bad_chunk, long_bin);
  expect_error(bad_chunk, "BIN chunk length 1073741824 runs past the end of the file");

  auto version = bytes;
  version[4] = 1;
  test::write_bytes(bad_chunk, version);
  expect_error(bad_chunk, "GLB version 1 (2 expected)");

  const auto json = dir_ / "broken.gltf";
  test::write_bytes(json, {'{', '"', 'a', 's', 's', 'e', 't', '"', ':', ' '});
  expect_error(json, "malformed glTF");

  const auto noise = dir_ / "noise.glb";
  test::write_bytes(noise, {0x00, 0x01, 0x02, 0x03, 0x04});
  expect_error(noise, "not a glTF file");

  expect_error(dir_ / "absent.glb", "cannot open");
}

TEST_F(GltfLoad, NoInputCrashes) {
  // Random byte damage anywhere in the file: every load returns a model or an error.
  const auto bytes = test::join_glb(parts_);
  std::mt19937 random(12345);
  const auto path = dir_ / "damaged.glb";
  int errors = 0;
  for (int trial = 0; trial < 120; ++trial) {
    auto damaged = bytes;
    const int hits = 1 + int(random() % 4);
    for (int h = 0; h < hits; ++h) damaged[random() % damaged.size()] = std::uint8_t(random());
    if (trial % 10 == 0) damaged.resize(random() % damaged.size());
    test::write_bytes(path, damaged);
    auto loaded = load_gltf(path);
    if (!loaded.has_value()) {
      ++errors;
      EXPECT_FALSE(contains(loaded.error().message, "\n")) << loaded.error().message;
    }
  }
  EXPECT_GT(errors, 0);
}

TEST_F(GltfLoad, MissingExternalImageFallsBackToTheBaseColour) {
  // A .gltf beside an external .bin, whose texture points at a file that is not there.
  auto json = parts_.json;
  test::write_bytes(dir_ / "quad.bin", parts_.bin);
  json["buffers"][0]["uri"] = "quad.bin";
  json["images"][0].erase("bufferView");
  json["images"][0].erase("mimeType");
  json["images"][0]["uri"] = "missing.png";
  const std::string text = json.dump(2);
  const auto path = dir_ / "quad.gltf";
  test::write_bytes(path, std::vector<std::uint8_t>(text.begin(), text.end()));
  std::vector<std::string> warnings;
  auto loaded = load_gltf(path, &warnings);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_EQ(loaded->materials[0].base_color_texture, -1);
  EXPECT_EQ(loaded->materials[0].base_color, glm::vec4(0.8f, 0.6f, 0.4f, 1.0f));
  EXPECT_TRUE(
      any_contains(warnings, "materials[0] (\"coat\").pbrMetallicRoughness.baseColorTexture: images[0]"))
      << (warnings.empty() ? std::string("no warnings") : warnings.front());
  EXPECT_TRUE(any_contains(warnings, "could not be loaded; the base colour is used"));
  EXPECT_EQ(loaded->masks.size(), 1u);  // the mask is still in the buffer
}

TEST_F(GltfLoad, ExternalAndDataUriResources) {
  const Model original = test::two_joint_quad();
  auto png = encode_png(original.images[0]);
  ASSERT_TRUE(png.has_value());

  auto external = parts_.json;
  test::write_bytes(dir_ / "quad.bin", parts_.bin);
  test::write_bytes(dir_ / "coat.png", *png);
  external["buffers"][0]["uri"] = "quad.bin";
  external["images"][0].erase("bufferView");
  external["images"][0].erase("mimeType");
  external["images"][0]["uri"] = "coat.png";
  std::string text = external.dump();
  test::write_bytes(dir_ / "external.gltf", std::vector<std::uint8_t>(text.begin(), text.end()));
  auto loaded = load_gltf(dir_ / "external.gltf");
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  ASSERT_EQ(loaded->materials[0].base_color_texture, 0);
  EXPECT_TRUE(loaded->images[0].pixels == original.images[0].pixels);

  auto embedded = parts_.json;
  embedded["buffers"][0]["uri"] = "data:application/octet-stream;base64," + test::base64(parts_.bin);
  embedded["images"][0].erase("bufferView");
  embedded["images"][0]["uri"] = "data:image/png;base64," + test::base64(*png);
  text = embedded.dump();
  test::write_bytes(dir_ / "embedded.gltf", std::vector<std::uint8_t>(text.begin(), text.end()));
  loaded = load_gltf(dir_ / "embedded.gltf");
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  ASSERT_EQ(loaded->materials[0].base_color_texture, 0);
  EXPECT_TRUE(loaded->images[0].pixels == original.images[0].pixels);
  test::expect_same_model(original, *loaded);
}

TEST_F(GltfLoad, IntegerJointsWeightsAndUvs) {
  // JOINTS_0 as u16, WEIGHTS_0 as normalised u8 (renormalised), TEXCOORD_0 as normalised u16.
  std::vector<std::uint16_t> joints = {0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  std::vector<std::uint8_t> weights = {255, 0, 0, 0, 100, 100, 0, 0, 51, 204, 0, 0, 255, 0, 0, 0};
  std::vector<std::uint16_t> uvs = {0, 65535, 65535, 65535, 65535, 0, 0, 0};
  primitive()["attributes"]["JOINTS_0"] =
      test::append_accessor(parts_, joints.data(), 32, 5123, "VEC4", 4, false);
  primitive()["attributes"]["WEIGHTS_0"] =
      test::append_accessor(parts_, weights.data(), 16, 5121, "VEC4", 4, true);
  primitive()["attributes"]["TEXCOORD_0"] =
      test::append_accessor(parts_, uvs.data(), 16, 5123, "VEC2", 4, true);
  auto loaded = load_gltf(write(parts_));
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const Primitive& p = loaded->meshes[0].primitives[0];
  EXPECT_EQ(p.joints[1][1], 1);
  EXPECT_FLOAT_EQ(p.weights[1][0], 0.5f);
  EXPECT_FLOAT_EQ(p.weights[1][1], 0.5f);
  EXPECT_FLOAT_EQ(p.weights[2][0], 0.2f);
  EXPECT_FLOAT_EQ(p.weights[2][1], 0.8f);
  EXPECT_EQ(p.uvs[1], glm::vec2(1.0f, 1.0f));
  EXPECT_EQ(p.uvs[3], glm::vec2(0.0f, 0.0f));
}

TEST_F(GltfLoad, VertexColoursAreRead) {
  // COLOR_0 as normalised u8 RGBA, then as float RGB (alpha 1).
  std::vector<std::uint8_t> rgba = {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 51, 102, 153, 204};
  primitive()["attributes"]["COLOR_0"] =
      test::append_accessor(parts_, rgba.data(), 16, 5121, "VEC4", 4, true);
  auto loaded = load_gltf(write(parts_));
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const Primitive& p = loaded->meshes[0].primitives[0];
  ASSERT_EQ(p.colors.size(), 4u);
  EXPECT_EQ(p.colors[0], glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_FLOAT_EQ(p.colors[1].w, 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(p.colors[3].y, 0.4f);

  std::vector<float> rgb = {0.25f, 0.5f, 0.75f, 1, 1, 1, 0, 0, 0, 2.0f, -1.0f, 0.5f};
  primitive()["attributes"]["COLOR_0"] =
      test::append_accessor(parts_, rgb.data(), 48, 5126, "VEC3", 4, false);
  loaded = load_gltf(write(parts_));
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const Primitive& q = loaded->meshes[0].primitives[0];
  EXPECT_EQ(q.colors[0], glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
  EXPECT_EQ(q.colors[3], glm::vec4(1.0f, 0.0f, 0.5f, 1.0f));  // clamped to [0, 1]
  // Without COLOR_0 there are no colours.
  EXPECT_TRUE(test::two_joint_quad().meshes[0].primitives[0].colors.empty());

  primitive()["attributes"]["COLOR_0"] =
      test::append_accessor(parts_, rgb.data(), 24, 5126, "VEC3", 2, false);
  expect_error(write(parts_), "meshes[0].primitives[0].attributes.COLOR_0: 2 elements, POSITION has 4");
}

TEST_F(GltfLoad, SkippedMeshesAreSummarisedOncePerKind) {
  // Five unskinned mesh nodes and two on a second skin, each with a channel: one warning each kind.
  parts_.json["skins"].push_back(parts_.json["skins"][0]);
  for (int i = 0; i < 7; ++i) {
    nlohmann::json node = {{"name", "prop_" + std::to_string(i)}, {"mesh", 0}};
    if (i >= 5) node["skin"] = 1;
    parts_.json["nodes"].push_back(node);
    parts_.json["scenes"][0]["nodes"].push_back(parts_.json["nodes"].size() - 1);
    parts_.json["animations"][0]["channels"].push_back(
        {{"sampler", 1}, {"target", {{"node", parts_.json["nodes"].size() - 1}, {"path", "translation"}}}});
  }
  std::vector<std::string> warnings;
  auto loaded = load_gltf(write(parts_), &warnings);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_EQ(loaded->meshes.size(), 1u);
  std::size_t unskinned = 0, other = 0, channels = 0;
  for (const std::string& w : warnings) {
    unskinned += contains(w, "without a skin") ? 1 : 0;
    other += contains(w, "on another skin") ? 1 : 0;
    channels += contains(w, "not joints of the skin") ? 1 : 0;
  }
  EXPECT_EQ(unskinned, 1u);
  EXPECT_EQ(other, 1u);
  EXPECT_EQ(channels, 1u);
  EXPECT_TRUE(any_contains(warnings,
                           "5 mesh nodes without a skin skipped (nodes[3] (\"prop_0\"), nodes[4] "
                           "(\"prop_1\"), nodes[5] (\"prop_2\") and 2 more): herd draws skinned "
                           "meshes only"))
      << testing::PrintToString(warnings);
  EXPECT_TRUE(any_contains(warnings, "2 mesh nodes on another skin than skins[0]"));
  EXPECT_TRUE(any_contains(warnings,
                           "animations: 7 channels on nodes that are not joints of the skin ignored "
                           "(nodes[3] (\"prop_0\"), nodes[4] (\"prop_1\"), nodes[5] (\"prop_2\") "
                           "and 4 more)"));
}

TEST_F(GltfLoad, EightInfluencesKeepTheStrongestFour) {
  std::vector<std::uint8_t> joints1(16, 1);
  std::vector<float> weights1(16, 0.0f);
  weights1[0] = 3.0f;  // vertex 0: weight 1 on joint 0 (set 0) and 3 on joint 1 (set 1)
  primitive()["attributes"]["JOINTS_1"] =
      test::append_accessor(parts_, joints1.data(), 16, 5121, "VEC4", 4, false);
  primitive()["attributes"]["WEIGHTS_1"] =
      test::append_accessor(parts_, weights1.data(), 64, 5126, "VEC4", 4, false);
  auto loaded = load_gltf(write(parts_));
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const Primitive& p = loaded->meshes[0].primitives[0];
  EXPECT_EQ(p.joints[0][0], 1);
  EXPECT_FLOAT_EQ(p.weights[0][0], 0.75f);
  EXPECT_EQ(p.joints[0][1], 0);
  EXPECT_FLOAT_EQ(p.weights[0][1], 0.25f);
}

TEST_F(GltfLoad, JointsComeOutParentsFirst) {
  // List the skin's joints child first: the loader reorders and remaps everything.
  parts_.json["skins"][0]["joints"] = nlohmann::json::array({1, 0});
  std::vector<float> ibm(32);
  const Model original = test::two_joint_quad();
  std::memcpy(ibm.data(), &original.skeleton.joints[1].inverse_bind, 64);
  std::memcpy(ibm.data() + 16, &original.skeleton.joints[0].inverse_bind, 64);
  parts_.json["skins"][0]["inverseBindMatrices"] =
      test::append_accessor(parts_, ibm.data(), 128, 5126, "MAT4", 2, false);
  std::vector<std::uint8_t> joints = {1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0};  // slots swapped
  primitive()["attributes"]["JOINTS_0"] =
      test::append_accessor(parts_, joints.data(), 16, 5121, "VEC4", 4, false);
  auto loaded = load_gltf(write(parts_));
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  test::expect_same_model(original, *loaded);
}

TEST_F(GltfLoad, NodesAboveTheSkeletonAreFolded) {
  // An "Armature" node moving by (1, 0, 0) and scaling by 2 above the root joint.
  parts_.json["nodes"].push_back({{"name", "Armature"},
                                  {"translation", {1.0, 0.0, 0.0}},
                                  {"scale", {2.0, 2.0, 2.0}},
                                  {"children", {0}}});
  const int armature = int(parts_.json["nodes"].size() - 1);
  parts_.json["scenes"][0]["nodes"] = nlohmann::json::array({armature, 2});
  // And a channel on it, which cannot be kept.
  auto& animation = parts_.json["animations"][0];
  animation["channels"].push_back(
      {{"sampler", 1}, {"target", {{"node", armature}, {"path", "translation"}}}});
  std::vector<std::string> warnings;
  auto loaded = load_gltf(write(parts_), &warnings);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const RawJoint& root = loaded->skeleton.joints[0];
  EXPECT_EQ(root.rest.translation, glm::vec3(1.0f, 0.0f, 0.5f));
  EXPECT_EQ(root.rest.scale, glm::vec3(2.0f));
  EXPECT_EQ(loaded->skeleton.joints[1].rest.translation, glm::vec3(0.0f, 1.0f, 0.0f));
  // The root's translation keys move into the new parent space the same way.
  const RawChannel& hop = loaded->clips[0].channels[1];
  ASSERT_EQ(hop.joint, 0);
  EXPECT_FLOAT_EQ(hop.values[4], 0.2f);
  EXPECT_FLOAT_EQ(hop.values[3], 1.0f);
  EXPECT_TRUE(any_contains(warnings,
                           "animations: 1 channel on nodes that are not joints of the skin ignored "
                           "(nodes[3] (\"Armature\"))"));
}

TEST_F(GltfLoad, AnimationErrors) {
  auto& sampler = parts_.json["animations"][0]["samplers"][0];
  sampler["interpolation"] = "BOUNCY";
  expect_error(write(parts_), "animations[0].samplers[0].interpolation: unknown interpolation \"BOUNCY\"");
  sampler["interpolation"] = "CUBICSPLINE";  // three keys of output for three times: one third too few
  expect_error(write(parts_), "animations[0].samplers[0].output: 3 values for 3 keys (9 expected)");
  sampler["interpolation"] = "LINEAR";
  parts_.json["animations"][0]["channels"][0]["sampler"] = 17;
  expect_error(write(parts_), "animations[0].channels[0]: sampler 17 out of range");
}

// ---- Files made to hurt: every limit of anim/limits.hpp is one error, met before it costs.

std::filesystem::path write_text(const std::filesystem::path& path, const std::string& text) {
  test::write_bytes(path, std::vector<std::uint8_t>(text.begin(), text.end()));
  return path;
}

TEST_F(GltfLoad, DeepExtrasAreRefusedBeforeTheyRecurse) {
  // 100,000 levels overflowed the stack inside tinygltf; the depth is checked on the bytes first.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::string json = parts_.json.dump();
  json.insert(json.size() - 1, ",\"extras\":" + deep);
  GlbParts glb = parts_;
  const auto gltf = write_text(dir_ / "deep.gltf", json);
  expect_error(gltf, "JSON nests deeper than the limit of 64 levels");
  parts_.json["extras"] = nlohmann::json::array();
  nlohmann::json* at = &parts_.json["extras"];
  for (int level = 0; level < 70; ++level) {
    at->push_back(nlohmann::json::array());
    at = &(*at)[0];
  }
  expect_error(write(parts_, "deep.glb"), "JSON nests deeper than the limit of 64 levels");
  // Brackets inside strings are text, not nesting.
  glb.json["asset"]["copyright"] = std::string(1000, '[') + "\"\\";
  auto loaded = load_gltf(write(glb, "brackets.glb"));
  EXPECT_TRUE(loaded.has_value()) << loaded.error().message;
}

TEST_F(GltfLoad, TooManyJsonValues) {
  parts_.json["extras"] = std::vector<int>(limits::max_json_values, 0);
  expect_error(write(parts_), "JSON holds more than the limit of 1048576 values");
}

TEST_F(GltfLoad, FilesWithoutExtrasOrWithOddOnesLoad) {
  // tinygltf's Value::Get asserts on a value that is not an object; null extras are the common case.
  GlbParts bare = parts_;
  bare.json.erase("extras");
  bare.json["animations"][0].erase("extras");
  auto loaded = load_gltf(write(bare, "bare.glb"));
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_TRUE(loaded->masks.empty());
  parts_.json["extras"] = {{"herd_masks", {5, "mask", nullptr}}};
  parts_.json["animations"][0]["extras"] = 3;
  std::vector<std::string> warnings;
  loaded = load_gltf(write(parts_), &warnings);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_TRUE(any_contains(warnings, "extras.herd_masks[0]: not a {name, image} pair"));
}

TEST_F(GltfLoad, AccessorWithoutBufferViewIsCappedByTheFileSize) {
  // 2^24 zero positions from a file of a few kilobytes: 200 MB for nothing.
  const int position = primitive()["attributes"]["POSITION"];
  parts_.json["accessors"][position].erase("bufferView");
  parts_.json["accessors"][position]["count"] = 1 << 24;
  const std::string message = expect_error(write(parts_), "attributes.POSITION (accessors[");
  EXPECT_TRUE(contains(message,
                       "16777216 elements take the accessors past the limit of 65 MiB decoded for this file"))
      << message;
}

TEST_F(GltfLoad, TooManyNodesOrJoints) {
  GlbParts nodes = parts_;
  for (std::size_t i = 0; i < limits::max_nodes; ++i) nodes.json["nodes"].push_back(nlohmann::json::object());
  expect_error(write(nodes, "nodes.glb"),
               "nodes: " + std::to_string(nodes.json["nodes"].size()) + " nodes exceeds the limit of 65536");

  const std::size_t first = parts_.json["nodes"].size();
  for (std::size_t i = 0; i <= limits::max_joints; ++i) {
    parts_.json["nodes"].push_back(nlohmann::json::object());
    parts_.json["skins"][0]["joints"].push_back(first + i);
  }
  expect_error(write(parts_),
               "skins[0] (\"quad_rig\").joints: " + std::to_string(parts_.json["skins"][0]["joints"].size()) +
                   " joints exceeds the limit of 1024");
}

TEST_F(GltfLoad, ClipDurationAndKeys) {
  const std::vector<float> times = {0.0f, 0.5f, 1e4f};
  auto& sampler = parts_.json["animations"][0]["samplers"][0];
  GlbParts base = parts_;
  sampler["input"] = test::append_accessor(parts_, times.data(), times.size() * 4, 5126, "SCALAR", 3, false);
  parts_.json["accessors"].back()["min"] = {0.0f};
  parts_.json["accessors"].back()["max"] = {1e4f};
  expect_error(write(parts_),
               "animations[0].samplers[0].input: last key at 10000 s exceeds the limit of 600 s a clip");

  base.json["animations"][0]["extras"]["duration"] = 1e5;
  expect_error(write(base, "long.glb"),
               "animations[0] (\"wave\").extras.duration: 100000 s exceeds the limit of 600 s a clip");

  // Keys need bytes (they must increase), so a key count over the limit is a real, large file:
  // here its times accessor without a bufferView, which decodes to zeros that do not increase.
  GlbParts many = base;
  many.json["animations"][0]["extras"].erase("duration");
  const int input = many.json["animations"][0]["samplers"][0]["input"];
  many.json["accessors"][input].erase("bufferView");
  many.json["accessors"][input]["count"] = limits::max_clip_keys + 1;
  expect_error(write(many, "keys.glb"),
               "animations[0].samplers[0].input: 1048577 keys exceeds the limit of 1048576");
}

TEST_F(GltfLoad, ImagesOverTheLimitsAreErrors) {
  auto png = encode_png(test::make_image("small", 4, 4, 1, 3));
  ASSERT_TRUE(png.has_value());
  auto embed = [&](GlbParts parts, const std::vector<std::vector<std::uint8_t>>& images) {
    parts.json["images"] = nlohmann::json::array();
    for (const auto& image : images) {
      parts.json["images"].push_back({{"uri", "data:image/png;base64," + test::base64(image)}});
    }
    parts.json.erase("extras");
    return parts;
  };
  const auto wide = test::png_claiming(*png, 9000, 4);
  expect_error(write(embed(parts_, {wide}), "wide.glb"),
               "images[0]: 9000x4 pixels exceeds the limit of 8192 a side");
  // Five grey 8192² images are 320 MiB, over the 256 MiB all of a model's images may take; the
  // headers are forged, so each decodes to nothing but is charged all the same.
  const auto big = test::png_claiming(*png, 8192, 8192);
  const std::string message =
      expect_error(write(embed(parts_, std::vector(5, big)), "many.glb"), "images[4]:");
  EXPECT_TRUE(contains(message, "past the limit of 256 MiB for all of a model's images")) << message;
}

TEST_F(GltfLoad, ExternalUrisStayInsideTheModelsFolder) {
  // A .gltf in dir/model/ whose buffer or image climbs out to a file that exists.
  std::filesystem::create_directories(dir_ / "model");
  test::write_bytes(dir_ / "outside.bin", parts_.bin);
  test::write_bytes(dir_ / "model" / "quad.bin", parts_.bin);
  auto try_uri = [&](const std::string& buffer_uri, const std::string& image_uri) {
    auto json = parts_.json;
    json["buffers"][0]["uri"] = buffer_uri;
    if (!image_uri.empty()) {
      json["images"][0].erase("bufferView");
      json["images"][0].erase("mimeType");
      json["images"][0]["uri"] = image_uri;
    }
    return write_text(dir_ / "model" / "quad.gltf", json.dump());
  };
  std::string message =
      expect_error(try_uri("../outside.bin", ""), "uri \"../outside.bin\": leaves the model's folder");
  EXPECT_FALSE(contains(message, std::to_string(parts_.bin.size())))
      << "no size of a file outside: " << message;
  expect_error(try_uri("sub/../../outside.bin", ""),
               "uri \"sub/../../outside.bin\": leaves the model's folder");
  expect_error(try_uri("%2e%2e/outside.bin", ""), "uri \"../outside.bin\": leaves the model's folder");
  const std::string absolute = (dir_ / "outside.bin").string();
  expect_error(try_uri(absolute, ""),
               "uri \"" + absolute + "\": is not a relative path inside the model's folder");
  expect_error(try_uri("quad.bin", "../outside.png"), "uri \"../outside.png\": leaves the model's folder");
  auto loaded = load_gltf(try_uri("quad.bin", ""));
  EXPECT_TRUE(loaded.has_value()) << loaded.error().message;
}

TEST_F(GltfLoad, LoadsFromBytes) {
  const auto bytes = test::join_glb(parts_);
  std::vector<std::string> warnings;
  auto loaded = load_gltf(bytes, "quad.glb", &warnings);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  test::expect_same_model(test::two_joint_quad(), *loaded);
  auto json = parts_.json;
  json["buffers"][0]["uri"] = "quad.bin";
  const std::string text = json.dump();
  auto external = load_gltf(std::vector<std::uint8_t>(text.begin(), text.end()), "quad.gltf");
  ASSERT_FALSE(external.has_value());
  EXPECT_EQ(external.error().message,
            "quad.gltf: uri \"quad.bin\": external files are not read for a model given as bytes");
}

}  // namespace
}  // namespace herd::anim
