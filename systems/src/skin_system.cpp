#include "herd/systems/skin_system.hpp"

#include <algorithm>

namespace herd::systems {

bool ShapeJob::validate() const {
  if (skeleton == nullptr || modifier == nullptr || locomotion == nullptr) return false;
  const auto n = static_cast<std::size_t>(skeleton->num_joints());
  return scratch.size() == n && rest_translations.size() == n && rest_scales.size() == n;
}

Status ShapeJob::run() const {
  if (!validate()) return Error{"ShapeJob: spans do not match the skeleton's joints"};
  const std::span<const anim::Transform> rest = skeleton->rest_pose();
  std::copy(rest.begin(), rest.end(), scratch.begin());
  Status status = modifier->apply(*skeleton, scratch);
  const auto locomotion_of = [&] {
    return gait != nullptr ? anim::compute_locomotion(*skeleton, scratch, *gait, clip)
                           : anim::compute_locomotion(*skeleton, scratch);
  };
  Result<anim::Locomotion> computed =
      status ? locomotion_of() : Result<anim::Locomotion>(Error{status.error().message});
  if (!computed) {
    // Keep the horse drawable: its modelled shape and plain locomotion.
    std::copy(rest.begin(), rest.end(), scratch.begin());
    *locomotion = anim::Locomotion{};
    Result<anim::Locomotion> plain = locomotion_of();
    if (plain) *locomotion = *plain;
  } else {
    *locomotion = *computed;
  }
  for (std::size_t j = 0; j < scratch.size(); ++j) {
    rest_translations[j] = scratch[j].translation;
    rest_scales[j] = scratch[j].scale;
  }
  if (!computed) return Error{computed.error().message};
  return Ok{};
}

}  // namespace herd::systems
