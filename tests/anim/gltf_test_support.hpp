#pragma once
// Shared by the glTF tests: a small skinned, textured, animated model built in code, GLB
// packing/unpacking so tests can forge malformed files, and a scratch directory per test.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "herd/anim/model.hpp"

namespace herd::anim::test {

/// A fresh, empty directory for one test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("herd_gltf_" + std::string(info->test_suite_name()) + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline Image make_image(std::string name, int width, int height, int channels, int seed) {
  Image image;
  image.name = std::move(name);
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.pixels.resize(std::size_t(width * height * channels));
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = std::uint8_t((i * 37 + std::size_t(seed) * 11) % 256);
  return image;
}

/// Two joints (root, tip 1 m above it), a quad skinned across them, a 4x4 RGB texture, a 4x4
/// mask, and a clip with a step, a linear and a cubic-spline channel.
inline Model two_joint_quad() {
  Model model;
  model.skeleton.name = "quad_rig";
  RawJoint root;
  root.name = "root";
  root.rest.translation = glm::vec3(0.0f, 0.0f, 0.25f);
  root.inverse_bind = glm::inverse(glm::translate(glm::mat4(1.0f), root.rest.translation));
  RawJoint tip;
  tip.name = "tip";
  tip.parent = 0;
  tip.rest.translation = glm::vec3(0.0f, 1.0f, 0.0f);
  tip.rest.rotation = glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f));
  tip.rest.scale = glm::vec3(1.0f, 1.5f, 1.0f);
  tip.inverse_bind = glm::inverse(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.0f, 0.25f)));
  model.skeleton.joints = {root, tip};

  Primitive quad;
  quad.positions = {{-0.5f, 0.0f, 0.25f}, {0.5f, 0.0f, 0.25f}, {0.5f, 2.0f, 0.25f}, {-0.5f, 2.0f, 0.25f}};
  quad.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
  quad.uvs = {{0.0f, 1.0f}, {1.0f, 1.0f}, {1.0f, 0.0f}, {0.0f, 0.0f}};
  quad.joints = {{0, 1, 0, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  quad.weights = {{1.0f, 0.0f, 0.0f, 0.0f},
                  {0.75f, 0.25f, 0.0f, 0.0f},
                  {0.5f, 0.5f, 0.0f, 0.0f},
                  {1.0f, 0.0f, 0.0f, 0.0f}};
  quad.indices = {0, 1, 2, 0, 2, 3};
  quad.material = 0;
  model.meshes.push_back(Mesh{"quad", {quad}});

  Material material;
  material.name = "coat";
  material.base_color = glm::vec4(0.8f, 0.6f, 0.4f, 1.0f);
  material.base_color_texture = 0;
  model.materials.push_back(material);
  model.images.push_back(make_image("coat_texture", 4, 4, 3, 1));
  model.masks.push_back(make_image("coat", 4, 4, 1, 2));

  RawClip clip;
  clip.name = "wave";
  clip.duration = 1.0f;  // longer than the last key: the loop holds before wrapping
  RawChannel bend;
  bend.joint = 1;
  bend.target = ChannelTarget::rotation;
  bend.interpolation = Interpolation::linear;
  bend.times = {0.0f, 0.4f, 0.9f};
  const glm::quat q = glm::normalize(glm::quat(0.8f, 0.0f, 0.0f, 0.6f));
  bend.values = {0, 0, 0, 1, q.x, q.y, q.z, q.w, 0, 0, 0, 1};
  RawChannel hop;
  hop.joint = 0;
  hop.target = ChannelTarget::translation;
  hop.interpolation = Interpolation::step;
  hop.times = {0.0f, 0.5f};
  hop.values = {0.0f, 0.0f, 0.25f, 0.0f, 0.1f, 0.25f};
  RawChannel grow;
  grow.joint = 1;
  grow.target = ChannelTarget::scale;
  grow.interpolation = Interpolation::cubic_spline;
  grow.times = {0.0f, 0.9f};
  grow.values = {0, 0, 0, 1, 1.5f, 1, 0.5f, 0, 0, 0, 0, 0, 1, 2, 1, 0, 0, 0};
  clip.channels = {bend, hop, grow};
  model.clips.push_back(clip);
  return model;
}

/// A GLB split into its JSON and its BIN chunk.
struct GlbParts {
  nlohmann::json json;
  std::vector<std::uint8_t> bin;
};

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

inline void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline std::uint32_t u32_at(const std::vector<std::uint8_t>& bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

inline void put_u32(std::vector<std::uint8_t>& bytes, std::uint32_t v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  bytes.insert(bytes.end(), p, p + 4);
}

inline GlbParts split_glb(const std::vector<std::uint8_t>& bytes) {
  GlbParts parts;
  const std::uint32_t json_length = u32_at(bytes, 12);
  parts.json = nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_length);
  const std::size_t bin_at = 20 + json_length;
  if (bin_at + 8 <= bytes.size()) {
    const std::uint32_t bin_length = u32_at(bytes, bin_at);
    parts.bin.assign(bytes.begin() + std::ptrdiff_t(bin_at + 8),
                     bytes.begin() + std::ptrdiff_t(bin_at + 8 + bin_length));
  }
  return parts;
}

inline std::vector<std::uint8_t> join_glb(const GlbParts& parts) {
  std::string json = parts.json.dump();
  while (json.size() % 4 != 0) json.push_back(' ');
  std::vector<std::uint8_t> bin = parts.bin;
  while (bin.size() % 4 != 0) bin.push_back(0);
  std::vector<std::uint8_t> out = {'g', 'l', 'T', 'F'};
  put_u32(out, 2);
  put_u32(out, std::uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put_u32(out, std::uint32_t(json.size()));
  put_u32(out, 0x4E4F534A);
  out.insert(out.end(), json.begin(), json.end());
  if (!bin.empty()) {
    put_u32(out, std::uint32_t(bin.size()));
    put_u32(out, 0x004E4942);
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

/// Appends raw data to the BIN chunk as a new buffer view plus accessor; returns the accessor.
inline int append_accessor(GlbParts& parts, const void* data, std::size_t bytes, int component_type,
                           const std::string& type, std::size_t count, bool normalized) {
  while (parts.bin.size() % 4 != 0) parts.bin.push_back(0);
  const std::size_t offset = parts.bin.size();
  const auto* p = static_cast<const std::uint8_t*>(data);
  parts.bin.insert(parts.bin.end(), p, p + bytes);
  while (parts.bin.size() % 4 != 0) parts.bin.push_back(0);
  parts.json["buffers"][0]["byteLength"] = parts.bin.size();
  parts.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
  nlohmann::json accessor = {{"bufferView", parts.json["bufferViews"].size() - 1},
                             {"componentType", component_type},
                             {"type", type},
                             {"count", count}};
  if (normalized) accessor["normalized"] = true;
  parts.json["accessors"].push_back(accessor);
  return int(parts.json["accessors"].size() - 1);
}

inline std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t chunk = std::uint32_t(bytes[i]) << 16 |
                                (i + 1 < bytes.size() ? std::uint32_t(bytes[i + 1]) << 8 : 0) |
                                (i + 2 < bytes.size() ? std::uint32_t(bytes[i + 2]) : 0);
    out.push_back(alphabet[(chunk >> 18) & 63]);
    out.push_back(alphabet[(chunk >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? alphabet[(chunk >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? alphabet[chunk & 63] : '=');
  }
  return out;
}

/// A PNG whose header claims width x height, with the pixels of a small image after it: what a
/// file made to hurt looks like, costing nothing to build.
inline std::vector<std::uint8_t> png_claiming(const std::vector<std::uint8_t>& png, std::uint32_t width,
                                              std::uint32_t height) {
  std::vector<std::uint8_t> out = png;
  auto put_be = [&](std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out[at + std::size_t(i)] = std::uint8_t(v >> (24 - 8 * i));
  };
  put_be(16, width);  // IHDR data starts at 16: width, height, ...
  put_be(20, height);
  std::uint32_t crc = 0xffffffffu;  // over the chunk type and its 13 data bytes
  for (std::size_t i = 12; i < 29; ++i) {
    crc ^= out[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  put_be(29, crc ^ 0xffffffffu);
  return out;
}

inline void expect_same_images(const std::vector<Image>& a, const std::vector<Image>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].width, b[i].width);
    EXPECT_EQ(a[i].height, b[i].height);
    EXPECT_EQ(a[i].channels, b[i].channels);
    EXPECT_TRUE(a[i].pixels == b[i].pixels) << "pixels of image " << a[i].name;
  }
}

// Same influences, compared as (joint, weight) pairs with non-zero weight: the writer puts
// joint 0 in unused slots, as glTF validators want.
inline void expect_same_influences(const Primitive& a, const Primitive& b) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (std::size_t v = 0; v < a.joints.size(); ++v) {
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(a.weights[v][k], b.weights[v][k], 1e-6f) << "vertex " << v;
      if (a.weights[v][k] > 0.0f) {
        EXPECT_EQ(a.joints[v][std::size_t(k)], b.joints[v][std::size_t(k)]) << "vertex " << v;
      }
    }
  }
}

/// Expects two models to hold the same joints, meshes, materials, images, masks and clips.
inline void expect_same_model(const Model& a, const Model& b) {
  EXPECT_EQ(a.skeleton.name, b.skeleton.name);
  ASSERT_EQ(a.skeleton.joints.size(), b.skeleton.joints.size());
  for (std::size_t j = 0; j < a.skeleton.joints.size(); ++j) {
    const RawJoint& x = a.skeleton.joints[j];
    const RawJoint& y = b.skeleton.joints[j];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.rest.translation, y.rest.translation) << x.name;
    EXPECT_EQ(x.rest.rotation, y.rest.rotation) << x.name;
    EXPECT_EQ(x.rest.scale, y.rest.scale) << x.name;
    EXPECT_EQ(x.inverse_bind, y.inverse_bind) << x.name;
  }
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (std::size_t m = 0; m < a.meshes.size(); ++m) {
    EXPECT_EQ(a.meshes[m].name, b.meshes[m].name);
    ASSERT_EQ(a.meshes[m].primitives.size(), b.meshes[m].primitives.size());
    for (std::size_t p = 0; p < a.meshes[m].primitives.size(); ++p) {
      const Primitive& x = a.meshes[m].primitives[p];
      const Primitive& y = b.meshes[m].primitives[p];
      EXPECT_TRUE(x.positions == y.positions);
      EXPECT_TRUE(x.normals == y.normals);
      EXPECT_TRUE(x.uvs == y.uvs);
      EXPECT_TRUE(x.indices == y.indices);
      EXPECT_EQ(x.material, y.material);
      expect_same_influences(x, y);
    }
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].base_color, b.materials[i].base_color);
    EXPECT_EQ(a.materials[i].base_color_texture, b.materials[i].base_color_texture);
  }
  expect_same_images(a.images, b.images);
  expect_same_images(a.masks, b.masks);
  ASSERT_EQ(a.clips.size(), b.clips.size());
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    EXPECT_EQ(a.clips[c].name, b.clips[c].name);
    EXPECT_EQ(a.clips[c].duration, b.clips[c].duration);
    ASSERT_EQ(a.clips[c].channels.size(), b.clips[c].channels.size());
    for (std::size_t k = 0; k < a.clips[c].channels.size(); ++k) {
      const RawChannel& x = a.clips[c].channels[k];
      const RawChannel& y = b.clips[c].channels[k];
      EXPECT_EQ(x.joint, y.joint);
      EXPECT_EQ(x.target, y.target);
      EXPECT_EQ(x.interpolation, y.interpolation);
      EXPECT_TRUE(x.times == y.times);
      EXPECT_TRUE(x.values == y.values) << "clip " << c << " channel " << k;
    }
  }
}

}  // namespace herd::anim::test
