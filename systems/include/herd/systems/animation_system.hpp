#pragma once
// The walk (issue 5 §4; seed ch. 8): every horse plays the shared clip, pre-sampled once into a
// BakedClip, on its own modified rest pose with its own locomotion, and its skinning palette
// lands in its slot of one contiguous buffer the renderer uploads whole.
//
// Palettes are in world space: palette = W · model · inverse bind, with
//   W = translate(position) · rotateY(heading) · translate(−drift),
// where drift = the clip's mean root velocity × stride scale × the frame's time. The clip moves
// its root forward one stride a cycle; the MovementSystem already moves the Transform at that
// speed, so the drift is taken out here (what is left of the root motion is its bob and sway).
// At the loop the drifted root is exactly one stride on, so the cancelled pose wraps seamlessly.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/baked_clip.hpp"
#include "herd/anim/levels.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/ecs/concept.hpp"
#include "herd/systems/components.hpp"

namespace herd::systems {

/// Joints in one palette slot of the horse contract.
inline constexpr std::size_t palette_joints = 48;

/// Advances phases: phase ← fract(phase + dt · rate / duration). Owns nothing; allocates nothing.
struct PhaseJob {
  float dt = 0.0f;        ///< seconds
  float duration = 0.0f;  ///< the clip's, > 0
  std::span<const float> rates;
  std::span<float> phases;  ///< in and out, one per horse

  /// True when the spans match, duration > 0 and dt finite.
  [[nodiscard]] bool validate() const;
  /// Advances; returns false (writing nothing) when validate() fails.
  bool run() const;
};

/// The baked frame nearest to `phase` (in [0, 1)) for a clip of `num_frames` frames.
[[nodiscard]] int frame_of_phase(float phase, int num_frames);

/// The world matrix W above (the horse's placement with the clip's forward drift taken out),
/// turned by `model_yaw` more about +Y for a model whose forward axis is not +Z.
[[nodiscard]] glm::mat4 palette_world(const Transform& transform, glm::vec3 root_velocity, float stride_scale,
                                      float frame_time, float model_yaw = 0.0f);

/// One horse as HerdPaletteJob reads it.
struct PaletteInstance {
  int frame = 0;                                 ///< baked frame
  std::span<const glm::vec3> rest_translations;  ///< the horse's rest pose
  std::span<const glm::vec3> rest_scales;
  const anim::Locomotion* locomotion = nullptr;
  Transform transform;     ///< where the horse is
  std::uint32_t slot = 0;  ///< its palette slot
};

/// Palettes for many horses: CrowdPaletteJob per horse, then the world matrix W. Owns nothing;
/// allocates nothing.
struct HerdPaletteJob {
  const anim::BakedClip* clip = nullptr;
  std::span<const int> parents;
  std::span<const glm::mat4> inverse_binds;
  glm::vec3 root_velocity{0.0f};  ///< the clip's mean root velocity (m/s, stride scale 1)
  std::span<const PaletteInstance> instances;
  std::span<glm::mat4> model;     ///< scratch, one per joint
  std::span<glm::mat4> palettes;  ///< out: num_joints matrices per slot
  float model_yaw = 0.0f;         ///< radians about +Y that turn the model's forward axis onto +Z
  /// Only joints [0, first_joints) of each palette (CrowdPaletteJob::first_joints); 0: all.
  std::size_t first_joints = 0;

  /// True when the clip is set, the joint spans match it and every instance's frame, rest pose,
  /// locomotion and slot are in range.
  [[nodiscard]] bool validate() const;
  /// Computes; returns false (writing nothing) when validate() fails.
  bool run() const;
};

/// What AnimationSystem needs to pose only the horses a camera sees (issue 17 §2).
struct PoseCulling {
  glm::mat4 view_projection{1.0f};  ///< the frame's camera, world → clip
  anim::RootBound bound;            ///< the model's bound over the walk (anim::clip_bound)
};

/// Advances every horse's walk and writes its palette (AnimationComponent, SkinComponent,
/// Transform). With pose culling, a horse whose bound over the walk (placed by its root palette,
/// which is computed first and alone) is outside the view keeps its old palette but for the
/// root, and is marked unposed for the frame: no palette work for the horses no one sees, and a
/// horse coming into view has this frame's pose. Phases advance for all.
class AnimationSystem {
 public:
  /// A system playing `clip` (baked from a clip whose mean root velocity is `root_velocity`, zero
  /// for one that walks in place) on `skeleton`, both of which must outlive it, the model turned
  /// by `model_yaw` about +Y (its forward axis onto +Z).
  AnimationSystem(const anim::Skeleton& skeleton, const anim::BakedClip& clip, glm::vec3 root_velocity,
                  float model_yaw = 0.0f)
      : skeleton_(&skeleton), clip_(&clip), root_velocity_(root_velocity), model_yaw_(model_yaw) {}

  /// Matrices per palette slot.
  [[nodiscard]] std::size_t joints() const { return static_cast<std::size_t>(clip_->num_joints()); }

  /// From the next update on, poses only what `culling` sees; nullopt: every horse.
  void set_pose_culling(std::optional<PoseCulling> culling) { culling_ = culling; }
  /// Per palette slot: 1 when the last update left the horse unposed, outside the view.
  [[nodiscard]] std::span<const std::uint8_t> unposed() const { return unposed_; }

  /// Advances phases by `dt` seconds and writes each horse's palette into `palettes` at
  /// slot · joints(); horses whose shape is still pending keep their phase and palette.
  template <class R>
  requires ecs::RegistryFor<R, AnimationComponent, SkinComponent, Transform>
  void update(R& registry, float dt, std::span<glm::mat4> palettes) {
    animations_.clear();
    rates_.clear();
    phases_.clear();
    instances_.clear();
    registry.template view<AnimationComponent, SkinComponent, Transform>().each([this](auto,
                                                                                       AnimationComponent& a,
                                                                                       SkinComponent& s,
                                                                                       Transform& t) {
      if (s.state != ComponentState::ready) return;
      animations_.push_back(&a);
      rates_.push_back(a.rate);
      phases_.push_back(a.phase);
      instances_.push_back(PaletteInstance{0, s.rest_translations, s.rest_scales, &s.locomotion, t, a.slot});
    });
    const PhaseJob phase_job{dt, clip_->duration(), rates_, phases_};
    const bool phased = phase_job.run();
    HERD_ECS_ASSERT(phased, "AnimationSystem: dt must be finite");
    if (!phased) return;
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      animations_[i]->phase = phases_[i];
      instances_[i].frame = frame_of_phase(phases_[i], clip_->num_frames());
    }
    model_.resize(joints());
    unposed_.assign(joints() == 0 ? 0 : palettes.size() / joints(), 0);
    HerdPaletteJob job{clip_,
                       skeleton_->parents(),
                       skeleton_->inverse_binds(),
                       root_velocity_,
                       instances_,
                       model_,
                       palettes,
                       model_yaw_};
    if (culling_) {
      // The roots first: they place each horse's bound.
      job.first_joints = 1;
      const bool placed = job.run();
      HERD_ECS_ASSERT(placed,
                      "AnimationSystem: a palette slot beyond the buffer, or a shape of the wrong size");
      if (!placed) return;
      seen_.clear();
      for (const PaletteInstance& instance : instances_) {
        if (in_view(palettes[std::size_t{instance.slot} * joints()])) {
          seen_.push_back(instance);
        } else {
          unposed_[instance.slot] = 1;
        }
      }
      job.first_joints = 0;
      job.instances = seen_;
    }
    const bool ok = job.run();
    HERD_ECS_ASSERT(ok, "AnimationSystem: a palette slot beyond the buffer, or a shape of the wrong size");
    static_cast<void>(ok);
  }

 private:
  const anim::Skeleton* skeleton_;
  const anim::BakedClip* clip_;
  glm::vec3 root_velocity_;
  float model_yaw_;
  std::vector<AnimationComponent*> animations_;
  std::vector<float> rates_;
  std::vector<float> phases_;
  std::vector<PaletteInstance> instances_;
  std::vector<PaletteInstance> seen_;  // the instances in view, with pose culling
  std::vector<glm::mat4> model_;
  std::optional<PoseCulling> culling_;
  std::vector<std::uint8_t> unposed_;

  // Whether the bound placed by root palette `root` is in the culling camera's view.
  [[nodiscard]] bool in_view(const glm::mat4& root) const;
};

}  // namespace herd::systems
