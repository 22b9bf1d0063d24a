#include "herd/systems/recycle_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace herd::systems {

void assign_roll(HorseRoll&& roll, std::uint64_t serial, VariationComponent& variation, SkinComponent& skin) {
  variation.serial = serial;
  variation.seed = roll.seed;
  variation.subsystem_index = roll.subsystem_index;
  variation.subsystem = std::move(roll.subsystem);
  variation.values = std::move(roll.values);
  variation.variation = std::move(roll.texture);
  variation.state = ComponentState::pending;
  variation.coat_size = 0;
  skin.shape = roll.shape;
  skin.modifier = std::move(roll.skeleton);
  skin.state = ComponentState::pending;
}

bool RecycleJob::validate() const {
  const std::size_t n = lanes.size();
  if (z.size() != n || serials.size() != n || out.size() != n) return false;
  if (!std::isfinite(start_z) || !std::isfinite(end_z) || !(start_z < end_z)) return false;
  if (!std::isfinite(spacing) || spacing < 0.0f) return false;
  return std::all_of(lanes.begin(), lanes.end(),
                     [this](std::uint32_t lane) { return lane < lane_last.size(); });
}

std::size_t RecycleJob::run() const {
  if (!validate()) return 0;
  // The last horse of each lane among those staying: the one nearest the start.
  std::fill(lane_last.begin(), lane_last.end(), std::numeric_limits<float>::infinity());
  std::size_t count = 0;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    if (z[i] >= end_z) {
      out[count++] = Recycled{static_cast<std::uint32_t>(i), 0.0f, 0};
    } else {
      lane_last[lanes[i]] = std::min(lane_last[lanes[i]], z[i]);
    }
  }
  // Hand-out order: independent of the input order (lane and z together are unique while the
  // lane spacing holds; the old number settles anything else).
  std::sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(count),
            [this](const Recycled& a, const Recycled& b) {
              if (z[a.index] != z[b.index]) return z[a.index] > z[b.index];
              if (lanes[a.index] != lanes[b.index]) return lanes[a.index] < lanes[b.index];
              return serials[a.index] < serials[b.index];
            });
  std::uint64_t serial = next_serial;
  for (std::size_t k = 0; k < count; ++k) {
    Recycled& r = out[k];
    float& last = lane_last[lanes[r.index]];
    r.z = std::min(start_z, last - spacing);
    r.serial = serial++;
    last = r.z;
  }
  return count;
}

}  // namespace herd::systems
