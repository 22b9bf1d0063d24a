#pragma once
// The pieces of `herd vary` that make one horse's files: its shape (the rolled skeleton modifier
// on the model's rest pose, and the locomotion of that pose), the walk clip as that horse plays
// it, and the model written as its GLB (modified rest pose, that clip, its own coat texture).
// Its report is vary_report.hpp; the loop over the horses is vary_runner.hpp.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "herd/anim/clip.hpp"
#include "herd/anim/foot_lock.hpp"
#include "herd/anim/gait.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/anim/skeleton_modifier.hpp"
#include "herd/systems/recipe.hpp"

namespace herd::scenes {

/// A model checked for variation, with the runtime skeleton and walk clip built from it.
struct VaryModel {
  anim::Model model;           ///< as loaded (or built)
  std::string name;            ///< file name (or "built-in horse") for messages
  anim::Skeleton skeleton;     ///< built from model.skeleton
  anim::Clip walk;             ///< built from model.clips[walk_clip]
  std::size_t walk_clip = 0;   ///< index of the walk in model.clips
  std::size_t base_image = 0;  ///< index in model.images of the coat (anim::base_coat_index)
  anim::Gait gait;             ///< the walk's gait (anim::analyse_gait on the model)
  anim::WalkLock foot_lock;    ///< what foot locking did to the walk (anim::lock_walk)
};

/// Checks `model` for `herd vary` and builds its runtime parts: a skeleton that builds and has the
/// gait herd finds in its walk (anim::analyse_gait; anim::compute_locomotion works on its rest
/// pose), a walk (anim::walk_clip: `clip_name`, else the recipe's "clip", else the rule; with
/// `foot_lock`, an in-place walk's feet held on the ground, anim::lock_walk, at the recipe's
/// speed or its own), a base coat (anim::base_coat_index), and the bones and masks `recipe` uses.
/// Errors are one line "NAME: field: reason" (the recipe's own file name for what the recipe
/// asks of the model).
[[nodiscard]] Result<VaryModel> prepare_vary_model(anim::Model model, std::string name,
                                                   const systems::Recipe& recipe,
                                                   std::string_view clip_name = {}, bool foot_lock = true);

/// The built-in horse's name in messages.
inline constexpr const char* builtin_model_name = "built-in horse";

/// The model of `model_file` (glTF or GLB; empty: the built-in horse) readied for `recipe` as every
/// scene does (systems::prepare_model_for_recipe, a flat coat of `flat_size`² for a model without
/// one) and checked and built by prepare_vary_model. The model's load and packing warnings are
/// appended to `warnings`.
[[nodiscard]] Result<VaryModel> load_vary_model(const std::string& model_file, const systems::Recipe& recipe,
                                                int flat_size, std::string_view clip_name, bool foot_lock,
                                                std::vector<std::string>* warnings = nullptr);

/// `message` about a model (render/ calls it "model: ...") as "NAME: ...".
[[nodiscard]] std::string name_model(const std::string& message, const std::string& name);

/// One horse's shape: its modified rest pose and the locomotion of that pose.
struct HorseShape {
  std::vector<anim::Transform> rest;  ///< one per joint: the skeleton's rest pose, modified
  anim::Locomotion locomotion;        ///< ground offset, pitch and stride scale of that pose
};

/// Applies `modifier` to the skeleton's rest pose (anim::SkeletonModifier::apply) and computes
/// its locomotion (anim::compute_locomotion with `gait` and its `clip`, which a skeleton with
/// the horse contract's legs does without), as the parade's SkinSystem does. An Error instead of
/// the parade's fallback to the unmodified horse: a file should not claim a shape it lacks.
[[nodiscard]] Result<HorseShape> shape_horse(const anim::Skeleton& skeleton,
                                             const anim::SkeletonModifier& modifier,
                                             const anim::Gait& gait = {}, const anim::Clip* clip = nullptr);

/// The walk as the horse of `shape` plays it, as an absolute glTF clip: sampled at each of its
/// frames (round(duration · 30) frames, plus the closing key at the duration) on the horse's own
/// rest pose with `walk`'s authored rest pose as the reference (anim::SamplingJob), then
/// anim::apply_locomotion (hooves on the ground on its own leg lengths, stride scaled). Linear
/// channels for every track of `walk` and for every joint property locomotion moves off the
/// rest pose; rotation keys sign-aligned so linear interpolation takes the short way.
[[nodiscard]] Result<anim::RawClip> horse_walk_clip(const anim::Skeleton& skeleton, const anim::Clip& walk,
                                                    const HorseShape& shape);

/// Frames of the clip horse_walk_clip() makes from `walk`.
[[nodiscard]] int walk_clip_frames(const anim::Clip& walk);

/// The horse as a model to save: the source's meshes and materials, its skeleton with `shape`'s
/// rest pose (inverse binds unchanged: the mesh stays bound as modelled, so the modified bones
/// deform it), `walk` as the only clip, `texture` in place of the base-colour image, no masks.
[[nodiscard]] anim::Model horse_model(const VaryModel& source, const HorseShape& shape, anim::RawClip walk,
                                      anim::Image texture);

/// A coat (an RGBA8 GL texture the variator made) read back in the channels of the model's base
/// image (RGB for an RGB base: a PNG without an alpha the model never had).
[[nodiscard]] Result<anim::Image> read_horse_coat(const VaryModel& source, std::uint32_t texture);

/// One horse's files as `herd vary` writes them into `folder`: STEM.png (`coat`, in the channels
/// the model's base image has) and STEM.glb (horse_model with horse_walk_clip and that coat). An
/// Error names the stem or the file.
[[nodiscard]] Status write_horse_files(const VaryModel& source, const HorseShape& shape, anim::Image coat,
                                       const std::filesystem::path& folder, const std::string& stem);

}  // namespace herd::scenes
