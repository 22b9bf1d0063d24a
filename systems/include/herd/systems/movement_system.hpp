#pragma once
// Moving the herd (issue 5 §4): each horse walks along its heading at its own speed (the walk's
// root speed × its stride scale, set by the SkinSystem), and never closer than the scene's
// spacing to the horse ahead in its lane: a faster horse that catches up falls in behind and
// walks at the pace the gap allows.
//
// Root motion: the walk clip moves its root joint forward one stride per cycle. The Transform
// carries that motion instead (continuous, at the horse's speed), and the AnimationSystem cancels
// the clip's mean forward drift in the palettes, so the horse moves once. The cadence follows the
// distance really walked: this system sets AnimationComponent::rate = distance / (speed · dt),
// so a horse held back by the one ahead slows its legs too and its hooves do not slide.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "herd/ecs/concept.hpp"
#include "herd/systems/components.hpp"
#include "herd/systems/scene_config.hpp"

namespace herd::systems {

/// One frame of walking for a set of horses, in any order. Owns nothing; allocates nothing.
///
/// Per lane, horses are taken front to back (z descending; ties by speed, then input order); each
/// advances speed · dt, but stops spacing short of where the horse ahead ends up, and never moves
/// backwards.
struct MovementJob {
  float dt = 0.0f;                       ///< seconds, >= 0
  float spacing = 0.0f;                  ///< least z distance between horses of a lane
  std::span<const std::uint32_t> lanes;  ///< per horse
  std::span<const float> z;              ///< per horse: position along the lane
  std::span<const float> speeds;         ///< per horse: m/s at rate 1, >= 0
  std::span<std::uint32_t> order;        ///< scratch, one per horse
  std::span<float> distance;             ///< out: metres walked this frame
  std::span<float> rate;                 ///< out: distance / (speed · dt); 1 when that is 0 / 0

  /// True when every span has the same length, dt is finite and >= 0 and spacing finite >= 0.
  [[nodiscard]] bool validate() const;
  /// Computes; returns false (writing nothing) when validate() fails.
  bool run() const;
};

/// Moves horses (Transform, Movement, AnimationComponent) through MovementJob.
class MovementSystem {
 public:
  /// A system for `scene` (its spacing).
  explicit MovementSystem(const SceneConfig& scene) : spacing_(scene.spacing) {}

  /// Advances every horse by `dt` seconds.
  template <class R>
  requires ecs::RegistryFor<R, Transform, Movement, AnimationComponent>
  void update(R& registry, float dt) {
    transforms_.clear();
    animations_.clear();
    lanes_.clear();
    z_.clear();
    speeds_.clear();
    registry.template view<Transform, Movement, AnimationComponent>().each(
        [this](auto, Transform& t, Movement& m, AnimationComponent& a) {
          transforms_.push_back(&t);
          animations_.push_back(&a);
          lanes_.push_back(m.lane);
          z_.push_back(t.position.z);
          speeds_.push_back(m.speed);
        });
    const std::size_t n = transforms_.size();
    order_.resize(n);
    distance_.resize(n);
    rate_.resize(n);
    const MovementJob job{dt, spacing_, lanes_, z_, speeds_, order_, distance_, rate_};
    const bool ok = job.run();
    HERD_ECS_ASSERT(ok, "MovementSystem: dt must be finite and >= 0");
    if (!ok) return;
    for (std::size_t i = 0; i < n; ++i) {
      Transform& t = *transforms_[i];
      t.position.x += std::sin(t.heading) * distance_[i];
      t.position.z += std::cos(t.heading) * distance_[i];
      animations_[i]->rate = rate_[i];
    }
  }

 private:
  float spacing_;
  // Per-frame scratch, kept to avoid reallocating.
  std::vector<Transform*> transforms_;
  std::vector<AnimationComponent*> animations_;
  std::vector<std::uint32_t> lanes_;
  std::vector<float> z_;
  std::vector<float> speeds_;
  std::vector<std::uint32_t> order_;
  std::vector<float> distance_;
  std::vector<float> rate_;
};

}  // namespace herd::systems
