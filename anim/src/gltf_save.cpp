// GLB export: the model is checked, laid out in one binary buffer (every view 4-byte aligned,
// vertex views with ARRAY_BUFFER/ELEMENT_ARRAY_BUFFER targets, no strides since no view is
// shared), serialised by tinygltf, and written to a temporary file renamed into place.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include <tiny_gltf.h>
#include <glm/gtc/type_ptr.hpp>

#include "herd/anim/gltf.hpp"
#include "herd/anim/image_io.hpp"

namespace herd::anim {
namespace {

namespace fs = std::filesystem;

std::string joint_label(const RawSkeleton& skeleton, std::size_t j) {
  return "skeleton.joints[" + std::to_string(j) + "] (\"" + skeleton.joints[j].name + "\")";
}

// Everything the writer relies on, so an inconsistent model is refused before a byte is written.
Status check_model(const Model& model) {
  const RawSkeleton& skeleton = model.skeleton;
  if (skeleton.joints.empty()) return Error{"skeleton: no joints"};
  if (skeleton.joints.size() > 65535) return Error{"skeleton: more than 65535 joints"};
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent < -1 || parent >= int(j)) {
      return Error{joint_label(skeleton, j) + ": parent " + std::to_string(parent) +
                   " does not come before it"};
    }
  }
  if (model.meshes.empty()) return Error{"meshes: none"};
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    if (model.meshes[m].primitives.empty()) return Error{"meshes[" + std::to_string(m) + "]: no primitives"};
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      const Primitive& primitive = model.meshes[m].primitives[p];
      const std::string element = "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]";
      const std::size_t n = primitive.positions.size();
      if (n == 0) return Error{element + ": no vertices"};
      if (n > std::numeric_limits<std::uint32_t>::max() - 1) return Error{element + ": too many vertices"};
      if (!primitive.normals.empty() && primitive.normals.size() != n)
        return Error{element + ": normals do not match positions"};
      if (primitive.uvs.size() != n) return Error{element + ": UVs do not match positions"};
      if (primitive.joints.size() != n || primitive.weights.size() != n) {
        return Error{element + ": joints/weights do not match positions"};
      }
      if (primitive.indices.empty() || primitive.indices.size() % 3 != 0) {
        return Error{element + ": index count " + std::to_string(primitive.indices.size()) +
                     " is not a positive multiple of 3"};
      }
      for (std::uint32_t index : primitive.indices) {
        if (index >= n)
          return Error{element + ": index " + std::to_string(index) + " is not below the vertex count"};
      }
      for (std::size_t v = 0; v < n; ++v) {
        const glm::vec3& position = primitive.positions[v];
        if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z)) {
          return Error{element + ": vertex " + std::to_string(v) + " has a non-finite position"};
        }
        float sum = 0.0f;
        for (int k = 0; k < 4; ++k) {
          const float w = primitive.weights[v][k];
          if (!(w >= 0.0f) || !std::isfinite(w))
            return Error{element + ": vertex " + std::to_string(v) + " has an invalid weight"};
          if (w > 0.0f && primitive.joints[v][std::size_t(k)] >= skeleton.joints.size()) {
            return Error{element + ": vertex " + std::to_string(v) + " uses joint " +
                         std::to_string(primitive.joints[v][std::size_t(k)]) + ", the skeleton has " +
                         std::to_string(skeleton.joints.size())};
          }
          sum += w;
        }
        if (!(sum > 0.0f)) return Error{element + ": vertex " + std::to_string(v) + " has no weight"};
      }
      if (primitive.material < -1 || primitive.material >= int(model.materials.size())) {
        return Error{element + ": material " + std::to_string(primitive.material) + " out of range"};
      }
    }
  }
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const int texture = model.materials[i].base_color_texture;
    if (texture < -1 || texture >= int(model.images.size())) {
      return Error{"materials[" + std::to_string(i) + "]: image " + std::to_string(texture) +
                   " out of range"};
    }
  }
  for (std::size_t c = 0; c < model.clips.size(); ++c) {
    const RawClip& clip = model.clips[c];
    const std::string element = "clips[" + std::to_string(c) + "] (\"" + clip.name + "\")";
    if (clip.channels.empty()) return Error{element + ": no channels"};
    for (std::size_t k = 0; k < clip.channels.size(); ++k) {
      const RawChannel& channel = clip.channels[k];
      const std::string where = element + ".channels[" + std::to_string(k) + "]";
      if (channel.joint < 0 || std::size_t(channel.joint) >= skeleton.joints.size()) {
        return Error{where + ": joint " + std::to_string(channel.joint) + " out of range"};
      }
      if (channel.times.empty()) return Error{where + ": no keys"};
      for (std::size_t t = 0; t < channel.times.size(); ++t) {
        if (!(channel.times[t] >= 0.0f) || !std::isfinite(channel.times[t]) ||
            (t > 0 && !(channel.times[t] > channel.times[t - 1]))) {
          return Error{where + ": times must be finite, non-negative and increasing (key " +
                       std::to_string(t) + ")"};
        }
      }
      const std::size_t components = channel.target == ChannelTarget::rotation ? 4 : 3;
      const std::size_t per_key = channel.interpolation == Interpolation::cubic_spline ? 3 : 1;
      if (channel.values.size() != channel.times.size() * components * per_key) {
        return Error{where + ": " + std::to_string(channel.values.size()) + " values for " +
                     std::to_string(channel.times.size()) + " keys"};
      }
      for (float value : channel.values) {
        if (!std::isfinite(value)) return Error{where + ": non-finite value"};
      }
      for (std::size_t other = 0; other < k; ++other) {
        if (clip.channels[other].joint == channel.joint && clip.channels[other].target == channel.target) {
          return Error{where + ": a second channel for the same joint and target"};
        }
      }
    }
  }
  for (std::size_t i = 0; i < model.masks.size(); ++i) {
    if (model.masks[i].name.empty()) return Error{"masks[" + std::to_string(i) + "]: no name"};
  }
  return Ok{};
}

class Writer {
 public:
  Writer(const Model& model, std::span<const std::vector<std::uint8_t>> encoded_images)
      : model_(model), encoded_images_(encoded_images) {}
  Result<tinygltf::Model> run();

 private:
  int add_view(const void* data, std::size_t bytes, int target);
  int add_accessor(int view, int component_type, int type, std::size_t count, bool normalized = false,
                   std::vector<double> min = {}, std::vector<double> max = {});
  template <class T>
  int add_data(const std::vector<T>& values, int target) {
    return add_view(values.data(), values.size() * sizeof(T), target);
  }
  void write_skeleton();
  void write_meshes();
  Status write_images();
  void write_materials();
  void write_clips();
  int add_times(const std::vector<float>& times);

  const Model& model_;
  std::span<const std::vector<std::uint8_t>> encoded_images_;  // PNGs of model_.images, where given
  tinygltf::Model out_;
  std::vector<unsigned char> bin_;
  std::vector<int> texture_of_image_;
  std::vector<std::pair<const std::vector<float>*, int>> time_accessors_;  // shared key times
};

int Writer::add_view(const void* data, std::size_t bytes, int target) {
  bin_.resize((bin_.size() + 3) / 4 * 4, 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = bin_.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* begin = static_cast<const unsigned char*>(data);
  bin_.insert(bin_.end(), begin, begin + bytes);
  out_.bufferViews.push_back(view);
  return int(out_.bufferViews.size() - 1);
}

int Writer::add_accessor(int view, int component_type, int type, std::size_t count, bool normalized,
                         std::vector<double> min, std::vector<double> max) {
  tinygltf::Accessor accessor;
  accessor.bufferView = view;
  accessor.byteOffset = 0;
  accessor.componentType = component_type;
  accessor.type = type;
  accessor.count = count;
  accessor.normalized = normalized;
  accessor.minValues = std::move(min);
  accessor.maxValues = std::move(max);
  out_.accessors.push_back(std::move(accessor));
  return int(out_.accessors.size() - 1);
}

void Writer::write_skeleton() {
  const RawSkeleton& skeleton = model_.skeleton;
  tinygltf::Skin skin;
  skin.name = skeleton.name;
  std::vector<float> inverse_binds;
  inverse_binds.reserve(skeleton.joints.size() * 16);
  int roots = 0;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const RawJoint& joint = skeleton.joints[j];
    tinygltf::Node node;
    node.name = joint.name;
    const Transform& rest = joint.rest;
    if (rest.translation != glm::vec3(0.0f))
      node.translation = {rest.translation.x, rest.translation.y, rest.translation.z};
    if (rest.rotation != glm::quat(1.0f, 0.0f, 0.0f, 0.0f)) {
      glm::quat q = rest.rotation;
      const float length = glm::length(q);
      if (std::abs(length - 1.0f) > 1e-6f && length > 0.0f) q /= length;  // glTF requires unit rotations
      node.rotation = {q.x, q.y, q.z, q.w};
    }
    if (rest.scale != glm::vec3(1.0f)) node.scale = {rest.scale.x, rest.scale.y, rest.scale.z};
    out_.nodes.push_back(std::move(node));
    if (joint.parent >= 0) {
      out_.nodes[std::size_t(joint.parent)].children.push_back(int(j));
    } else {
      ++roots;
      out_.scenes.resize(1);
      out_.scenes[0].nodes.push_back(int(j));
      skin.skeleton = int(j);
    }
    skin.joints.push_back(int(j));
    const float* m = glm::value_ptr(joint.inverse_bind);
    inverse_binds.insert(inverse_binds.end(), m, m + 16);
  }
  // skin.skeleton must be the joints' common root; several roots have none.
  if (roots != 1) skin.skeleton = -1;
  skin.inverseBindMatrices = add_accessor(add_data(inverse_binds, 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                          TINYGLTF_TYPE_MAT4, skeleton.joints.size());
  out_.skins.push_back(std::move(skin));
}

void Writer::write_meshes() {
  const std::size_t joint_count = model_.skeleton.joints.size();
  for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
    const Mesh& mesh = model_.meshes[m];
    tinygltf::Mesh out;
    out.name = mesh.name;
    for (const Primitive& primitive : mesh.primitives) {
      tinygltf::Primitive p;
      p.mode = TINYGLTF_MODE_TRIANGLES;
      p.material = primitive.material;
      const std::size_t n = primitive.positions.size();

      std::vector<double> min(3, std::numeric_limits<double>::infinity());
      std::vector<double> max(3, -std::numeric_limits<double>::infinity());
      for (const glm::vec3& position : primitive.positions) {
        for (int k = 0; k < 3; ++k) {
          min[std::size_t(k)] = std::min(min[std::size_t(k)], double(position[k]));
          max[std::size_t(k)] = std::max(max[std::size_t(k)], double(position[k]));
        }
      }
      p.attributes["POSITION"] =
          add_accessor(add_data(primitive.positions, TINYGLTF_TARGET_ARRAY_BUFFER),
                       TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n, false, min, max);
      if (!primitive.normals.empty()) {
        std::vector<glm::vec3> normals = primitive.normals;
        for (glm::vec3& normal : normals) {
          // glTF requires unit normals; only visibly wrong ones are touched.
          const float length = glm::length(normal);
          if (!(length > 0.0f) || !std::isfinite(length)) {
            normal = glm::vec3(0.0f, 1.0f, 0.0f);
          } else if (std::abs(length - 1.0f) > 1e-4f) {
            normal /= length;
          }
        }
        p.attributes["NORMAL"] = add_accessor(add_data(normals, TINYGLTF_TARGET_ARRAY_BUFFER),
                                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
      }
      p.attributes["TEXCOORD_0"] = add_accessor(add_data(primitive.uvs, TINYGLTF_TARGET_ARRAY_BUFFER),
                                                TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n);

      // Influences as the validator wants them: a joint index once per vertex, index 0 where
      // the weight is 0, and weights whose float sum is as close to 1 as floats allow.
      std::vector<std::array<std::uint16_t, 4>> joints(n);
      std::vector<glm::vec4> weights(n);
      for (std::size_t v = 0; v < n; ++v) {
        std::array<std::uint16_t, 4> j = primitive.joints[v];
        glm::vec4 w = primitive.weights[v];
        for (int a = 0; a < 4; ++a) {
          for (int b = 0; b < a; ++b) {
            if (w[a] > 0.0f && w[b] > 0.0f && j[std::size_t(a)] == j[std::size_t(b)]) {
              w[b] += w[a];
              w[a] = 0.0f;
            }
          }
        }
        double sum = 0.0;
        int largest = 0;
        for (int k = 0; k < 4; ++k) {
          if (w[k] == 0.0f) j[std::size_t(k)] = 0;
          sum += w[k];
          if (w[k] > w[largest]) largest = k;
        }
        if (sum != 1.0) {
          for (int k = 0; k < 4; ++k) w[k] = float(w[k] / sum);
          double others = 0.0;
          for (int k = 0; k < 4; ++k) others += k == largest ? 0.0 : double(w[k]);
          w[largest] = float(1.0 - others);
        }
        joints[v] = j;
        weights[v] = w;
      }
      if (joint_count <= 256) {
        std::vector<std::uint8_t> small(n * 4);
        for (std::size_t v = 0; v < n; ++v) {
          for (std::size_t k = 0; k < 4; ++k) small[v * 4 + k] = std::uint8_t(joints[v][k]);
        }
        p.attributes["JOINTS_0"] = add_accessor(add_data(small, TINYGLTF_TARGET_ARRAY_BUFFER),
                                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, n);
      } else {
        p.attributes["JOINTS_0"] =
            add_accessor(add_data(joints, TINYGLTF_TARGET_ARRAY_BUFFER),
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, n);
      }
      p.attributes["WEIGHTS_0"] = add_accessor(add_data(weights, TINYGLTF_TARGET_ARRAY_BUFFER),
                                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, n);

      // 16-bit indices when they fit; 65535 is left out because it means primitive restart.
      if (n <= 65535) {
        std::vector<std::uint16_t> small(primitive.indices.begin(), primitive.indices.end());
        p.indices = add_accessor(add_data(small, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, small.size());
      } else {
        p.indices = add_accessor(add_data(primitive.indices, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                 primitive.indices.size());
      }
      out.primitives.push_back(std::move(p));
    }
    out_.meshes.push_back(std::move(out));

    // Skinned mesh nodes sit at the scene root with no transform of their own, as glTF advises.
    tinygltf::Node node;
    node.name = mesh.name;
    node.mesh = int(m);
    node.skin = 0;
    out_.nodes.push_back(std::move(node));
    out_.scenes[0].nodes.push_back(int(out_.nodes.size() - 1));
  }
}

// The width and height a PNG's header gives (its IHDR chunk, which the format puts first);
// nullopt when the bytes do not start as a PNG does.
std::optional<std::pair<std::uint32_t, std::uint32_t>> png_size(const std::vector<std::uint8_t>& png) {
  static constexpr std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (png.size() < 24 || !std::equal(std::begin(signature), std::end(signature), png.begin()) ||
      !std::equal(png.begin() + 12, png.begin() + 16, "IHDR")) {
    return std::nullopt;
  }
  const auto big_endian = [&](std::size_t at) {
    return std::uint32_t{png[at]} << 24 | std::uint32_t{png[at + 1]} << 16 | std::uint32_t{png[at + 2]} << 8 |
           std::uint32_t{png[at + 3]};
  };
  return std::pair{big_endian(16), big_endian(20)};
}

Status Writer::write_images() {
  auto add_image = [this](const Image& image, const std::vector<std::uint8_t>* encoded) -> Result<int> {
    std::vector<std::uint8_t> png;
    if (encoded != nullptr) {
      const auto size = png_size(*encoded);
      if (!size) return Error{"the bytes given for it are not a PNG"};
      if (size->first != std::uint32_t(image.width) || size->second != std::uint32_t(image.height)) {
        return Error{"the PNG given for it is " + std::to_string(size->first) + "x" +
                     std::to_string(size->second) + ", the image " + std::to_string(image.width) + "x" +
                     std::to_string(image.height)};
      }
    } else {
      auto made = encode_png(image);
      if (!made) return made.error();
      png = std::move(made).value();
    }
    tinygltf::Image out;
    out.name = image.name;
    out.mimeType = "image/png";
    out.bufferView = add_data(encoded != nullptr ? *encoded : png, 0);
    out_.images.push_back(std::move(out));
    return int(out_.images.size() - 1);
  };
  for (std::size_t i = 0; i < model_.images.size(); ++i) {
    const bool given = i < encoded_images_.size() && !encoded_images_[i].empty();
    auto index = add_image(model_.images[i], given ? &encoded_images_[i] : nullptr);
    if (!index) return Error{"images[" + std::to_string(i) + "]: " + index.error().message};
  }
  tinygltf::Value::Array masks;
  for (std::size_t i = 0; i < model_.masks.size(); ++i) {
    auto index = add_image(model_.masks[i], nullptr);
    if (!index) return Error{"masks[" + std::to_string(i) + "]: " + index.error().message};
    tinygltf::Value::Object entry;
    entry["name"] = tinygltf::Value(model_.masks[i].name);
    entry["image"] = tinygltf::Value(*index);
    masks.emplace_back(std::move(entry));
  }
  if (!masks.empty()) {
    tinygltf::Value::Object extras;
    extras["herd_masks"] = tinygltf::Value(std::move(masks));
    out_.extras = tinygltf::Value(std::move(extras));
  }
  return Ok{};
}

void Writer::write_materials() {
  texture_of_image_.assign(model_.images.size(), -1);
  for (const Material& material : model_.materials) {
    tinygltf::Material out;
    out.name = material.name;
    const glm::vec4& c = material.base_color;
    out.pbrMetallicRoughness.baseColorFactor = {c.r, c.g, c.b, c.a};
    // Hair and hoof are dielectric and rough; glTF's defaults (metal, 1) would render as chrome.
    out.pbrMetallicRoughness.metallicFactor = 0.0;
    out.pbrMetallicRoughness.roughnessFactor = 0.9;
    if (material.base_color_texture >= 0) {
      int& texture = texture_of_image_[std::size_t(material.base_color_texture)];
      if (texture < 0) {
        if (out_.samplers.empty()) {
          tinygltf::Sampler sampler;
          sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
          sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
          sampler.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
          sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
          out_.samplers.push_back(sampler);
        }
        tinygltf::Texture t;
        t.name = model_.images[std::size_t(material.base_color_texture)].name;
        t.sampler = 0;
        t.source = material.base_color_texture;  // model images come first in out_.images
        out_.textures.push_back(std::move(t));
        texture = int(out_.textures.size() - 1);
      }
      out.pbrMetallicRoughness.baseColorTexture.index = texture;
    }
    out_.materials.push_back(std::move(out));
  }
}

int Writer::add_times(const std::vector<float>& times) {
  // The walk's channels share their key times: one accessor for all of them.
  for (const auto& [existing, accessor] : time_accessors_) {
    if (*existing == times) return accessor;
  }
  const auto [low, high] = std::minmax_element(times.begin(), times.end());
  const int accessor = add_accessor(add_data(times, 0), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR,
                                    times.size(), false, {double(*low)}, {double(*high)});
  time_accessors_.emplace_back(&times, accessor);
  return accessor;
}

void Writer::write_clips() {
  for (const RawClip& clip : model_.clips) {
    tinygltf::Animation animation;
    animation.name = clip.name;
    for (const RawChannel& channel : clip.channels) {
      tinygltf::AnimationSampler sampler;
      sampler.input = add_times(channel.times);
      std::vector<float> values = channel.values;
      const bool rotation = channel.target == ChannelTarget::rotation;
      const std::size_t per_key = channel.interpolation == Interpolation::cubic_spline ? 3 : 1;
      if (rotation) {
        for (std::size_t k = 0; k < channel.times.size(); ++k) {
          // glTF requires unit value quaternions (tangents are free).
          float* q = values.data() + (k * per_key + (per_key == 3 ? 1 : 0)) * 4;
          const float length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
          if (length > 0.0f && std::abs(length - 1.0f) > 1e-6f) {
            for (int i = 0; i < 4; ++i) q[i] /= length;
          }
        }
      }
      const int components = rotation ? 4 : 3;
      sampler.output = add_accessor(add_data(values, 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                    rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                                    values.size() / std::size_t(components));
      sampler.interpolation = channel.interpolation == Interpolation::step     ? "STEP"
                              : channel.interpolation == Interpolation::linear ? "LINEAR"
                                                                               : "CUBICSPLINE";
      animation.samplers.push_back(std::move(sampler));
      tinygltf::AnimationChannel out;
      out.sampler = int(animation.samplers.size() - 1);
      out.target_node = channel.joint;
      out.target_path = channel.target == ChannelTarget::translation ? "translation"
                        : rotation                                   ? "rotation"
                                                                     : "scale";
      animation.channels.push_back(std::move(out));
    }
    // glTF has no clip length; a loop may last longer than its last key.
    tinygltf::Value::Object extras;
    extras["duration"] = tinygltf::Value(double(clip.duration));
    animation.extras = tinygltf::Value(std::move(extras));
    out_.animations.push_back(std::move(animation));
  }
}

Result<tinygltf::Model> Writer::run() {
  out_.asset.version = "2.0";
  out_.asset.generator = "herd";
  out_.scenes.resize(1);
  out_.defaultScene = 0;
  write_skeleton();
  write_meshes();
  if (auto ok = write_images(); !ok) return ok.error();
  write_materials();
  write_clips();
  bin_.resize((bin_.size() + 3) / 4 * 4, 0);  // the BIN chunk and buffer lengths then agree
  tinygltf::Buffer buffer;
  buffer.data = std::move(bin_);
  out_.buffers.push_back(std::move(buffer));
  return std::move(out_);
}

// Images are already PNG in buffer views; this writer is only there so tinygltf never falls
// back to its own stb-based one.
bool refuse_image_write(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*,
                        void*) {
  return false;
}

}  // namespace

Status save_glb(const Model& model, const std::filesystem::path& path,
                std::span<const std::vector<std::uint8_t>> encoded_images) {
  const std::string file = path.string();
  try {
    if (auto ok = check_model(model); !ok) return Error{file + ": " + ok.error().message};
    auto gltf = Writer(model, encoded_images).run();
    if (!gltf) return Error{file + ": " + gltf.error().message};
    if (gltf->buffers[0].data.size() > std::numeric_limits<std::uint32_t>::max() - 4096) {
      return Error{file + ": the model needs more than 4 GiB, the GLB limit"};
    }

    tinygltf::TinyGLTF writer;
    writer.SetImageWriter(&refuse_image_write, nullptr);
    std::ostringstream stream(std::ios::binary);
    if (!writer.WriteGltfSceneToStream(&*gltf, stream, false, true))
      return Error{file + ": cannot serialise glTF"};
    const std::string bytes = std::move(stream).str();

    // Write beside the target, then rename: a failed write never leaves half a file behind.
    fs::path temporary = path;
    temporary += ".tmp";
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) return Error{file + ": cannot open for writing (" + std::strerror(errno) + ")"};
      out.write(bytes.data(), std::streamsize(bytes.size()));
      out.close();
      if (!out) {
        std::error_code ignored;
        fs::remove(temporary, ignored);
        return Error{file + ": write failed"};
      }
    }
    std::error_code error;
    fs::rename(temporary, path, error);
    if (error) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      return Error{file + ": cannot write (" + error.message() + ")"};
    }
    return Ok{};
  } catch (const std::exception& exception) {
    return Error{file + ": " + exception.what()};
  }
}

}  // namespace herd::anim
