#pragma once
// Recycling (issue 5 §4): a horse that reaches the scene's edge becomes a new horse: it gets the
// next horse number of the run, a fresh roll of its coat and shape from that number's seed, and
// goes back to the start, spacing behind the last horse of its lane.
//
// Determinism: horse numbers are handed out in a fixed order (the crossing horses sorted by z
// descending, then lane, then old number), and the roll is the run's HorseRoller's for that
// number (horse_seed(run seed, number)), so the
// same scene seed gives the same sequence of horses on any registry, whatever order it visits
// entities in. Nothing depends on time. The numbers also tell a VariationSystem which horses
// come next (number N, N + 1, ...), so their textures can be made before they are needed.

#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "herd/ecs/concept.hpp"
#include "herd/systems/components.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/horse_roller.hpp"
#include "herd/systems/scene_config.hpp"

namespace herd::systems {

/// Writes a roll into a horse's coat and shape components, both left pending for the
/// VariationSystem and SkinSystem. The coat's texture handle is kept (the VariationSystem gives
/// it back when it swaps the new texture in).
void assign_roll(HorseRoll&& roll, std::uint64_t serial, VariationComponent& variation, SkinComponent& skin);

/// One recycled horse, as RecycleJob reports it.
struct Recycled {
  std::uint32_t index = 0;   ///< the horse's position in the job's input
  float z = 0.0f;            ///< where it re-enters
  std::uint64_t serial = 0;  ///< its new horse number
};

/// Finds the horses past the edge and where they re-enter. Owns nothing; allocates nothing.
struct RecycleJob {
  float start_z = 0.0f;
  float end_z = 0.0f;
  float spacing = 0.0f;
  std::uint64_t next_serial = 0;           ///< the first number to hand out
  std::span<const std::uint32_t> lanes;    ///< per horse, < lane_last.size()
  std::span<const float> z;                ///< per horse
  std::span<const std::uint64_t> serials;  ///< per horse: its current number (tie-break)
  std::span<float> lane_last;              ///< scratch, one per lane
  std::span<Recycled> out;                 ///< out: one per horse at most, in hand-out order

  /// True when the per-horse spans (and out) have the same length, every lane is in range and
  /// start_z < end_z, spacing >= 0, all finite.
  [[nodiscard]] bool validate() const;
  /// Fills out's first entries; returns how many horses were recycled, 0 when validate() fails.
  std::size_t run() const;
};

/// Recycles horses (Transform, Movement, VariationComponent, SkinComponent) through RecycleJob
/// and the run's HorseRoller. Holds the run's horse counter.
class RecycleSystem {
 public:
  /// A system for `scene` rolling the horses of `roller`; the first recycled horse gets number
  /// `next_serial` (the number of horses spawned before).
  RecycleSystem(const SceneConfig& scene, HorseRoller roller, std::uint64_t next_serial)
      : scene_(scene), roller_(std::move(roller)), next_serial_(next_serial) {}

  /// Recycles every horse past the edge; returns how many.
  template <class R>
  requires ecs::RegistryFor<R, Transform, Movement, VariationComponent, SkinComponent> std::size_t update(
      R& registry) {
    horses_.clear();
    lanes_.clear();
    z_.clear();
    serials_.clear();
    registry.template view<Transform, Movement, VariationComponent, SkinComponent>().each(
        [this](auto, Transform& t, Movement& m, VariationComponent& v, SkinComponent& s) {
          horses_.push_back({&t, &v, &s});
          lanes_.push_back(m.lane);
          z_.push_back(t.position.z);
          serials_.push_back(v.serial);
        });
    lane_last_.resize(scene_.lanes);
    out_.resize(horses_.size());
    const RecycleJob job{scene_.start_z, scene_.end_z, scene_.spacing, next_serial_, lanes_, z_, serials_,
                         lane_last_,     out_};
    HERD_ECS_ASSERT(job.validate(), "RecycleSystem: a lane out of range or a bad scene config");
    const std::size_t count = job.run();
    for (std::size_t k = 0; k < count; ++k) {
      const Recycled& r = out_[k];
      const Horse& h = horses_[r.index];
      assign_roll(roller_.roll(r.serial), r.serial, *h.variation, *h.skin);
      h.transform->position.z = r.z;
    }
    next_serial_ += count;
    recycled_ += count;
    return count;
  }

  /// The number the next recycled horse gets.
  [[nodiscard]] std::uint64_t next_serial() const { return next_serial_; }
  /// Horses recycled so far.
  [[nodiscard]] std::uint64_t recycled() const { return recycled_; }
  /// Takes next_serial() for a horse made outside recycling (a spawn).
  void skip_serial() { ++next_serial_; }

 private:
  struct Horse {
    Transform* transform;
    VariationComponent* variation;
    SkinComponent* skin;
  };
  SceneConfig scene_;
  HorseRoller roller_;
  std::uint64_t next_serial_ = 0;
  std::uint64_t recycled_ = 0;
  std::vector<Horse> horses_;
  std::vector<std::uint32_t> lanes_;
  std::vector<float> z_;
  std::vector<std::uint64_t> serials_;
  std::vector<float> lane_last_;
  std::vector<Recycled> out_;
};

}  // namespace herd::systems
