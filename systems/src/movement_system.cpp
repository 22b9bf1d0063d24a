#include "herd/systems/movement_system.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace herd::systems {

bool MovementJob::validate() const {
  const std::size_t n = lanes.size();
  if (z.size() != n || speeds.size() != n || order.size() != n || distance.size() != n || rate.size() != n) {
    return false;
  }
  return std::isfinite(dt) && dt >= 0.0f && std::isfinite(spacing) && spacing >= 0.0f;
}

bool MovementJob::run() const {
  if (!validate()) return false;
  const std::size_t n = lanes.size();
  std::iota(order.begin(), order.end(), std::uint32_t{0});
  // Front to back within each lane; the tie-breaks make the result independent of input order
  // unless two horses share lane, z and speed.
  std::sort(order.begin(), order.end(), [this](std::uint32_t a, std::uint32_t b) {
    if (lanes[a] != lanes[b]) return lanes[a] < lanes[b];
    if (z[a] != z[b]) return z[a] > z[b];
    if (speeds[a] != speeds[b]) return speeds[a] > speeds[b];
    return a < b;
  });
  float ahead = 0.0f;  // where the horse ahead in this lane ends up
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    const float wanted = speeds[i] * dt;
    float d = wanted;
    if (k > 0 && lanes[order[k - 1]] == lanes[i]) {
      const float room = ahead - spacing - z[i];
      if (room < d) d = std::max(room, 0.0f);
    }
    ahead = z[i] + d;
    distance[i] = d;
    // A free horse keeps rate exactly 1; a held-back one slows its legs with its pace.
    rate[i] = d < wanted ? d / wanted : 1.0f;
  }
  return true;
}

}  // namespace herd::systems
