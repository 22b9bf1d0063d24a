#include "vary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <glm/gtc/quaternion.hpp>

#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/anim/model_queries.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/render/image_io.hpp"
#include "output_file.hpp"

namespace herd::scenes {
namespace {

// Below this a sampled value counts as the rest value (float noise of the sampling maths).
constexpr float same_tolerance = 1e-6f;

bool same(const glm::vec3& a, const glm::vec3& b) {
  return glm::all(glm::lessThanEqual(glm::abs(a - b), glm::vec3(same_tolerance)));
}

bool same(const glm::quat& a, const glm::quat& b) {
  // q and −q are the same rotation. Compared by components, not by the dot product, which is
  // quadratic in the angle and would hide the small body pitch of a horse with uneven legs.
  const glm::vec4 d(a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w);
  const glm::vec4 s(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w);
  const glm::vec4 tolerance(same_tolerance);
  return glm::all(glm::lessThanEqual(glm::abs(d), tolerance)) ||
         glm::all(glm::lessThanEqual(glm::abs(s), tolerance));
}

}  // namespace

std::string name_model(const std::string& message, const std::string& name) {
  constexpr std::string_view prefix = "model: ";
  if (message.starts_with(prefix)) return name + ": " + message.substr(prefix.size());
  return name + ": " + message;
}

Result<VaryModel> load_vary_model(const std::string& model_file, const systems::Recipe& recipe, int flat_size,
                                  std::string_view clip_name, bool foot_lock, std::vector<std::string>* warnings) {
  const std::string name = model_file.empty() ? std::string(builtin_model_name) : model_file;
  std::vector<std::string> loading;
  Result<anim::Model> loaded = model_file.empty() ? anim::build_horse() : anim::load_gltf(model_file, &loading);
  if (!loaded) return loaded.error();
  std::vector<std::string> packing;
  const Status ready = systems::prepare_model_for_recipe(recipe, *loaded, flat_size, &packing);
  if (warnings != nullptr) {
    warnings->insert(warnings->end(), loading.begin(), loading.end());
    for (const std::string& warning : packing) warnings->push_back(name + ": " + warning);
  }
  if (!ready) {
    // The recipe's mask files are named by the recipe; the model's own faults by the model.
    const std::string& message = ready.error().message;
    if (!message.starts_with("model: ")) return ready.error();
    return Error{name_model(message, name)};
  }
  return prepare_vary_model(std::move(*loaded), name, recipe, clip_name, foot_lock);
}

Result<VaryModel> prepare_vary_model(anim::Model model, std::string name, const systems::Recipe& recipe,
                                     std::string_view clip_name, bool foot_lock) {
  VaryModel out;
  out.name = std::move(name);
  Result<anim::Skeleton> skeleton = anim::build_skeleton(model.skeleton);
  if (!skeleton) return Error{out.name + ": " + skeleton.error().message};
  out.skeleton = std::move(*skeleton);

  Result<std::size_t> walk = anim::walk_clip(model, !clip_name.empty() ? clip_name : recipe.clip);
  if (!walk) return Error{name_model(walk.error().message, out.name)};
  out.walk_clip = *walk;
  Result<anim::WalkLock> locked = systems::lock_walk_for_recipe(recipe, model, out.walk_clip, foot_lock);
  if (!locked) return Error{out.name + ": " + locked.error().message};
  out.foot_lock = *locked;
  Result<anim::Clip> clip = anim::build_clip(model.clips[out.walk_clip], out.skeleton);
  if (!clip) return Error{out.name + ": " + clip.error().message};
  out.walk = std::move(*clip);

  Result<std::size_t> base = anim::base_coat_index(model);
  if (!base) return Error{name_model(base.error().message, out.name)};
  out.base_image = *base;

  Result<anim::Gait> gait = anim::analyse_gait(model, out.skeleton, out.walk, {.forward = recipe.forward});
  if (!gait) return Error{out.name + ": " + gait.error().message};
  out.gait = std::move(*gait);
  if (Result<anim::Locomotion> plain =
          anim::compute_locomotion(out.skeleton, out.skeleton.rest_pose(), out.gait);
      !plain) {
    return Error{out.name + ": " + plain.error().message};
  }
  std::vector<std::string> masks;
  for (const anim::Image& mask : model.masks) masks.push_back(mask.name);
  if (Status checked = systems::validate_recipe(recipe, out.skeleton, masks); !checked) {
    return Error{checked.error().message + " (model " + out.name + ")"};
  }
  out.model = std::move(model);
  return out;
}

Result<HorseShape> shape_horse(const anim::Skeleton& skeleton, const anim::SkeletonModifier& modifier,
                               const anim::Gait& gait, const anim::Clip* clip) {
  Result<std::vector<anim::Transform>> rest = modifier.apply(skeleton);
  if (!rest) return Error{rest.error().message};
  Result<anim::Locomotion> locomotion = anim::compute_locomotion(skeleton, *rest, gait, clip);
  if (!locomotion) return Error{locomotion.error().message};
  return HorseShape{std::move(*rest), *locomotion};
}

int walk_clip_frames(const anim::Clip& walk) {
  return std::max(1, static_cast<int>(std::lround(static_cast<double>(walk.duration()) * anim::walk_fps)));
}

Result<anim::RawClip> horse_walk_clip(const anim::Skeleton& skeleton, const anim::Clip& walk,
                                      const HorseShape& shape) {
  const auto joints = static_cast<std::size_t>(skeleton.num_joints());
  if (walk.num_joints() != skeleton.num_joints() || shape.rest.size() != joints) {
    return Error{"clip '" + walk.name() + "': built for another skeleton than the horse's"};
  }
  const int frames = walk_clip_frames(walk);
  const auto keys = static_cast<std::size_t>(frames) + 1;
  std::vector<float> times(keys);
  std::vector<std::vector<anim::Transform>> poses(keys, std::vector<anim::Transform>(joints));
  anim::SamplingJob job;
  job.clip = &walk;
  // Not looping: the closing key at the duration is the first pose one stride on, as authored.
  job.looping = false;
  job.rest = shape.rest;
  job.reference = skeleton.rest_pose();
  for (std::size_t k = 0; k < keys; ++k) {
    times[k] = k + 1 == keys ? walk.duration()
                             : static_cast<float>(static_cast<double>(k) * walk.duration() / frames);
    job.time = times[k];
    job.output = poses[k];
    if (!job.run())
      return Error{"clip '" + walk.name() + "': cannot sample at " + std::to_string(times[k]) + " s"};
    anim::apply_locomotion(shape.locomotion, poses[k]);
  }

  anim::RawClip clip;
  clip.name = walk.name();
  clip.duration = walk.duration();
  constexpr std::array targets = {anim::ChannelTarget::translation, anim::ChannelTarget::rotation,
                                  anim::ChannelTarget::scale};
  for (std::size_t j = 0; j < joints; ++j) {
    const anim::Transform& rest = shape.rest[j];
    for (const anim::ChannelTarget target : targets) {
      bool moves = walk.find_track(static_cast<int>(j), target) >= 0;
      for (std::size_t k = 0; k < keys && !moves; ++k) {
        const anim::Transform& t = poses[k][j];
        moves = target == anim::ChannelTarget::translation ? !same(t.translation, rest.translation)
                : target == anim::ChannelTarget::rotation  ? !same(t.rotation, rest.rotation)
                                                           : !same(t.scale, rest.scale);
      }
      if (!moves) continue;
      anim::RawChannel channel{static_cast<int>(j), target, anim::Interpolation::linear, times, {}};
      channel.values.reserve(keys * (target == anim::ChannelTarget::rotation ? 4 : 3));
      glm::quat previous(1.0f, 0.0f, 0.0f, 0.0f);
      for (std::size_t k = 0; k < keys; ++k) {
        const anim::Transform& t = poses[k][j];
        if (target == anim::ChannelTarget::rotation) {
          glm::quat q = glm::normalize(t.rotation);
          // Keys on one hemisphere, so glTF's slerp between neighbours takes the short arc.
          if (k > 0 && glm::dot(q, previous) < 0.0f) q = -q;
          previous = q;
          channel.values.insert(channel.values.end(), {q.x, q.y, q.z, q.w});
        } else {
          const glm::vec3& v = target == anim::ChannelTarget::translation ? t.translation : t.scale;
          channel.values.insert(channel.values.end(), {v.x, v.y, v.z});
        }
      }
      clip.channels.push_back(std::move(channel));
    }
  }
  return clip;
}

anim::Model horse_model(const VaryModel& source, const HorseShape& shape, anim::RawClip walk,
                        anim::Image texture) {
  anim::Model model;
  model.skeleton = source.model.skeleton;
  for (std::size_t j = 0; j < model.skeleton.joints.size() && j < shape.rest.size(); ++j) {
    model.skeleton.joints[j].rest = shape.rest[j];
  }
  model.meshes = source.model.meshes;
  model.materials = source.model.materials;
  model.images.reserve(source.model.images.size());
  for (std::size_t i = 0; i < source.model.images.size(); ++i) {
    if (i == source.base_image) {
      model.images.push_back(std::move(texture));
    } else {
      model.images.push_back(source.model.images[i]);
    }
  }
  model.clips.push_back(std::move(walk));
  return model;
}

Result<anim::Image> read_horse_coat(const VaryModel& source, std::uint32_t texture) {
  return render::read_texture(texture, source.model.images[source.base_image].channels == 4 ? 4 : 3);
}

Status write_horse_files(const VaryModel& source, const HorseShape& shape, anim::Image coat,
                         const std::filesystem::path& folder, const std::string& stem) {
  coat.name = stem;
  Result<std::vector<std::uint8_t>> png = anim::encode_png(coat);
  if (!png) return Error{stem + ": " + png.error().message};
  if (Status saved = write_file(folder / (stem + ".png"), *png); !saved) return saved.error();
  Result<anim::RawClip> walk = horse_walk_clip(source.skeleton, source.walk, shape);
  if (!walk) return Error{stem + ": " + walk.error().message};
  const anim::Model horse = horse_model(source, shape, std::move(*walk), std::move(coat));
  // The coat goes in as the PNG written above, not encoded a second time (encoding is most of a
  // horse's time here); the model's other images, if any, are encoded as usual.
  std::vector<std::vector<std::uint8_t>> encoded(horse.images.size());
  encoded[source.base_image] = std::move(*png);
  return anim::save_glb(horse, folder / (stem + ".glb"), encoded);
}

}  // namespace herd::scenes
