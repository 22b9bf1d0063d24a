#pragma once
// A small four-legged model made in the tests, not by herd's horse builder: joints named
// nothing like the horse contract's, a walk whose feet stand exactly still on the ground while in
// contact (duty factor 0.6, lateral sequence), in place or with root motion, in metres or
// centimetres, facing any horizontal axis, as one mesh or two meshes on its one skin (with one
// texture, or a texture each).

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/model.hpp"

namespace herd::testing {

struct WalkerOptions {
  float unit = 1.0f;                    ///< model units per metre: 100 for centimetres
  glm::vec3 forward{0.0f, 0.0f, 1.0f};  ///< ±X or ±Z
  bool root_motion = false;             ///< the root travels (else the clip walks in place)
  bool two_meshes = false;              ///< body and legs as two meshes on the one skin
  bool two_textures = false;            ///< with two_meshes: the legs drawn with a texture of their own
  std::string clip_name = "Trot cycle";
};

/// The walker's figures in metres and seconds.
inline constexpr float walker_cycle = 1.0f;   ///< clip duration
inline constexpr float walker_duty = 0.6f;    ///< each foot's contact share
inline constexpr float walker_reach = 0.15f;  ///< a foot's travel each side of its rest point
inline constexpr float walker_speed = 2.0f * walker_reach / (walker_duty * walker_cycle);  ///< 0.5 m/s
inline constexpr float walker_lift = 0.08f;                                                ///< swing height

/// Joint names of the walker's four feet, in joint order.
inline const std::array<std::string, 4> walker_feet = {"paw_a", "paw_b", "paw_c", "paw_d"};

inline anim::Model walker_model(const WalkerOptions& options = {}) {
  using anim::ChannelTarget;
  using anim::Interpolation;
  const float u = options.unit;
  const glm::vec3 f = options.forward;
  const glm::vec3 side(f.z, 0.0f, -f.x);  // up × forward
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  anim::Model model;
  model.skeleton.name = "walker";
  // Model-space bind positions; rest rotations are identity, so locals are differences.
  std::vector<std::pair<std::string, int>> spec;
  std::vector<glm::vec3> at;
  const auto add = [&](std::string name, int parent, glm::vec3 position) {
    spec.emplace_back(std::move(name), parent);
    at.push_back(position * u);
    return static_cast<int>(spec.size()) - 1;
  };
  const int root = add("origin", -1, glm::vec3(0.0f));
  const int body = add("torso", root, 0.9f * up);
  add("skull", body, 1.2f * up + 0.5f * f);
  const int tail = add("tail_base", body, 0.95f * up - 0.5f * f);
  add("tail_tip", tail, 0.6f * up - 0.7f * f);
  // Lateral sequence: hind left, fore left, hind right, fore right, a quarter cycle apart.
  const std::array<glm::vec3, 4> hips = {0.4f * f + 0.2f * side, 0.4f * f - 0.2f * side,
                                         -0.4f * f + 0.2f * side, -0.4f * f - 0.2f * side};
  const std::array<float, 4> phase = {0.25f, 0.75f, 0.0f, 0.5f};
  std::array<int, 4> uppers{};
  for (int l = 0; l < 4; ++l) {
    const std::string letter(1, static_cast<char>('a' + l));
    uppers[static_cast<std::size_t>(l)] =
        add("thigh_" + letter, body, 0.8f * up + hips[static_cast<std::size_t>(l)]);
    const int lower = add("shin_" + letter, uppers[static_cast<std::size_t>(l)],
                          0.4f * up + hips[static_cast<std::size_t>(l)]);
    add("paw_" + letter, lower, hips[static_cast<std::size_t>(l)]);
  }
  for (std::size_t j = 0; j < spec.size(); ++j) {
    anim::RawJoint joint;
    joint.name = spec[j].first;
    joint.parent = spec[j].second;
    joint.rest.translation = joint.parent < 0 ? at[j] : at[j] - at[static_cast<std::size_t>(joint.parent)];
    joint.inverse_bind = glm::mat4(1.0f);
    joint.inverse_bind[3] = glm::vec4(-at[j], 1.0f);
    model.skeleton.joints.push_back(joint);
  }

  // The walk: each thigh's translation moves its whole leg; in contact the paw goes back at the
  // walking speed (so it stands still on ground that moves back under an in-place body), in
  // swing it comes forward on an arc.
  anim::RawClip clip;
  clip.name = options.clip_name;
  clip.duration = walker_cycle;
  constexpr int keys = 61;
  std::vector<float> times(keys);
  for (int k = 0; k < keys; ++k)
    times[static_cast<std::size_t>(k)] = walker_cycle * static_cast<float>(k) / (keys - 1);
  const auto foot_offset = [&](float p) {
    p -= std::floor(p);
    if (p < walker_duty) return (walker_reach - 2.0f * walker_reach * p / walker_duty) * f;
    const float s = (p - walker_duty) / (1.0f - walker_duty);
    return (-walker_reach + 2.0f * walker_reach * s) * f + walker_lift * std::sin(3.14159265f * s) * up;
  };
  for (int l = 0; l < 4; ++l) {
    const int j = uppers[static_cast<std::size_t>(l)];
    anim::RawChannel channel{j, ChannelTarget::translation, Interpolation::linear, times, {}};
    for (const float t : times) {
      glm::vec3 v = model.skeleton.joints[static_cast<std::size_t>(j)].rest.translation +
                    foot_offset(t / walker_cycle + phase[static_cast<std::size_t>(l)]) * u;
      channel.values.insert(channel.values.end(), {v.x, v.y, v.z});
    }
    clip.channels.push_back(std::move(channel));
  }
  if (options.root_motion) {
    // The root carries the travel, so a paw in contact stands still in the model's frame.
    anim::RawChannel channel{root, ChannelTarget::translation, Interpolation::linear, times, {}};
    for (const float t : times) {
      const glm::vec3 v = walker_speed * t * f * u;
      channel.values.insert(channel.values.end(), {v.x, v.y, v.z});
    }
    clip.channels.push_back(std::move(channel));
  }
  model.clips.push_back(std::move(clip));

  // A box around each joint but the root, skinned to it, with its own square of the texture.
  model.images.push_back({"walker_coat", 64, 64, 4, std::vector<std::uint8_t>(64 * 64 * 4, 0)});
  for (std::size_t i = 0; i < model.images[0].pixels.size(); i += 4) {
    const std::size_t texel = i / 4;
    model.images[0].pixels[i] = static_cast<std::uint8_t>(120 + (texel % 64) * 2);
    model.images[0].pixels[i + 1] = static_cast<std::uint8_t>(60 + (texel / 64));
    model.images[0].pixels[i + 2] = 40;
    model.images[0].pixels[i + 3] = 255;
  }
  model.materials.push_back({"walker_fur", glm::vec4(1.0f), 0});
  model.materials.push_back({"walker_legs", glm::vec4(1.0f), 0});
  if (options.two_meshes && options.two_textures) {
    // Blue-grey stockings, 32² and RGB, unlike the body's coat.
    model.images.push_back({"walker_stockings", 32, 32, 3, std::vector<std::uint8_t>(32 * 32 * 3, 0)});
    for (std::size_t i = 0; i < model.images[1].pixels.size(); i += 3) {
      const std::size_t texel = i / 3;
      model.images[1].pixels[i] = 40;
      model.images[1].pixels[i + 1] = static_cast<std::uint8_t>(70 + (texel % 32));
      model.images[1].pixels[i + 2] = static_cast<std::uint8_t>(150 + (texel / 32));
    }
    model.materials[1].base_color_texture = 1;
  }
  model.meshes.push_back({"walker_body", {anim::Primitive{}}});
  if (options.two_meshes) model.meshes.push_back({"walker_legs", {anim::Primitive{}}});
  model.meshes[0].primitives[0].material = 0;
  if (options.two_meshes) model.meshes[1].primitives[0].material = 1;
  const float h = 0.05f * u;
  for (std::size_t j = 1; j < spec.size(); ++j) {
    const bool leg = spec[j].first.find('_') != std::string::npos && spec[j].first.rfind("tail", 0) != 0;
    anim::Primitive& p = model.meshes[options.two_meshes && leg ? 1 : 0].primitives[0];
    // Four charts a row; the last paw's wraps round to the free first square. With two
    // textures, five a row, so that every chart stays inside 0..1 (textures that share a coat
    // atlas cannot tile).
    const int row = options.two_textures ? 5 : 4;
    const float pitch = 1.0f / static_cast<float>(row);
    const glm::vec2 chart(static_cast<float>(static_cast<int>(j) % row) * pitch + 0.03f,
                          static_cast<float>(static_cast<int>(j) / row) * pitch + 0.03f);
    for (int axis = 0; axis < 3; ++axis) {
      for (const float sign : {-1.0f, 1.0f}) {
        glm::vec3 n(0.0f);
        n[axis] = sign;
        glm::vec3 t1(0.0f);
        glm::vec3 t2(0.0f);
        t1[(axis + 1) % 3] = 1.0f;
        t2[(axis + 2) % 3] = 1.0f;
        const auto base = static_cast<std::uint32_t>(p.positions.size());
        for (int c = 0; c < 4; ++c) {
          const float s1 = (c & 1) != 0 ? 1.0f : -1.0f;
          const float s2 = (c & 2) != 0 ? 1.0f : -1.0f;
          p.positions.push_back(at[j] + h * (n + s1 * t1 + s2 * t2));
          p.normals.push_back(n);
          p.uvs.push_back(chart + (pitch - 0.07f) *
                                      glm::vec2((c & 1) != 0 ? 1.0f : 0.0f, (c & 2) != 0 ? 1.0f : 0.0f));
          p.joints.push_back({static_cast<std::uint16_t>(j), 0, 0, 0});
          p.weights.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);
        }
        // Outward-facing winding for either sign.
        if (sign > 0.0f) {
          p.indices.insert(p.indices.end(), {base, base + 1, base + 3, base, base + 3, base + 2});
        } else {
          p.indices.insert(p.indices.end(), {base, base + 3, base + 1, base, base + 2, base + 3});
        }
      }
    }
  }
  return model;
}

/// A recipe for walker_model(): its shins lengthened by height, patches of procedural colour.
inline constexpr const char* walker_recipe_json = R"({
  "version": 1,
  "name": "walker",
  "shape": {"height": {"normal": [0, 0.05]}},
  "skeleton_modifiers": [
    {"name": "legs", "input": "height",
     "operations": [{"op": "scale", "bones": ["shin_a", "shin_b", "shin_c", "shin_d"], "gain": [1, 1, 1]}]}
  ],
  "subsystems": [
    {"name": "patched",
     "texture_modifiers": [
       {"name": "patches", "lightness": {"uniform": [-0.6, 0.6]}, "saturation": -0.5,
        "procedural": [{"frequency": [0.04, 0.04, 0.04], "displacement": {"uniform": [0, 100]},
                        "threshold": 0.3, "sharpness": 4}]}
     ]}
  ]
})";

}  // namespace herd::testing
