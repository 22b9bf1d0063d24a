#include "herd/anim/locomotion.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"

namespace herd::anim {

namespace {

struct Leg {
  const char* top;
  const char* hoof;
  bool front;
};

constexpr std::array<Leg, 4> legs = {{
    {"humerus_fl", "hoof_fl", true},
    {"humerus_fr", "hoof_fr", true},
    {"femur_hl", "hoof_hl", false},
    {"femur_hr", "hoof_hr", false},
}};

std::vector<glm::mat4> model_matrices(const Skeleton& skeleton, std::span<const Transform> pose) {
  std::vector<glm::mat4> model(pose.size());
  LocalToModelJob job;
  job.parents = skeleton.parents();
  job.local = pose;
  job.output = model;
  const bool ok = job.run();
  assert(ok && "locomotion: pose size checked before");
  (void)ok;
  return model;
}

// The body speed at which the feet of `clip`, played on `rest` (retargeted from the skeleton's own
// rest pose, as the herd plays it), stand still over the gait's contacts: the least-squares fit
// of displacement + speed · duration = 0 along the forward axis. Zero without contacts.
float contact_speed(const Skeleton& skeleton, const Clip& clip, std::span<const Transform> rest,
                    const Gait& gait) {
  const int count = std::clamp(static_cast<int>(std::lround(clip.duration() * 120.0f)), 64, 2048);
  std::vector<std::vector<glm::vec3>> feet(gait.feet.size(),
                                           std::vector<glm::vec3>(static_cast<std::size_t>(count)));
  std::vector<Transform> pose(rest.size());
  std::vector<glm::mat4> model(rest.size());
  SamplingJob job;
  job.clip = &clip;
  job.rest = rest;
  job.reference = skeleton.rest_pose();
  job.output = pose;
  for (int i = 0; i < count; ++i) {
    job.time = static_cast<float>(static_cast<double>(i) * clip.duration() / count);
    job.run();
    LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run();
    for (std::size_t f = 0; f < gait.feet.size(); ++f)
      feet[f][static_cast<std::size_t>(i)] =
          glm::vec3(model[static_cast<std::size_t>(gait.feet[f].joint)][3]);
  }
  const float dt = clip.duration() / static_cast<float>(count);
  float moved = 0.0f;
  float squares = 0.0f;
  for (std::size_t f = 0; f < gait.feet.size(); ++f) {
    for (const Contact& contact : gait.feet[f].contacts) {
      const auto [first, end] = contact_samples(contact, count);
      if (end <= first) continue;
      // From the contact's first pose to the one after its last.
      const float seconds = static_cast<float>(end - first) * dt;
      const glm::vec3 d =
          feet[f][static_cast<std::size_t>(end % count)] - feet[f][static_cast<std::size_t>(first)];
      moved += glm::dot(d, gait.forward) * seconds;
      squares += seconds * seconds;
    }
  }
  return squares > 0.0f ? -moved / squares : 0.0f;
}

}  // namespace

Result<Locomotion> compute_locomotion(const Skeleton& skeleton, std::span<const Transform> modified_rest) {
  const std::string where = "skeleton '" + skeleton.name() + "': locomotion";
  if (modified_rest.size() != static_cast<std::size_t>(skeleton.num_joints())) {
    return Error{where + ": pose: " + std::to_string(modified_rest.size()) + " transforms for " +
                 std::to_string(skeleton.num_joints()) + " joints"};
  }
  const int root = skeleton.find_joint("root");
  if (root < 0) return Error{where + ": no joint 'root' (the horse contract's root motion joint)"};
  std::array<int, 4> top{};
  std::array<int, 4> hoof{};
  for (std::size_t l = 0; l < legs.size(); ++l) {
    top[l] = skeleton.find_joint(legs[l].top);
    hoof[l] = skeleton.find_joint(legs[l].hoof);
    for (const auto& [index, name] : {std::pair{top[l], legs[l].top}, std::pair{hoof[l], legs[l].hoof}}) {
      if (index < 0)
        return Error{where + ": no joint '" + std::string(name) + "' (a horse contract leg joint)"};
    }
  }
  const std::vector<glm::mat4> original = model_matrices(skeleton, skeleton.rest_pose());
  const std::vector<glm::mat4> modified = model_matrices(skeleton, modified_rest);

  Locomotion result;
  result.root_joint = root;
  result.root_rest = modified_rest[static_cast<std::size_t>(root)].translation;
  // Per leg: the sole (the ground point below the hoof joint at rest, riding with the hoof) and
  // the leg length from the top joint to it, before and after the modification.
  glm::vec2 front_top(0.0f);  // (y, z) relative to the root, mean of left and right
  glm::vec2 hind_top(0.0f);
  float front_raise = 0.0f;  // how far the soles are below the ground
  float hind_raise = 0.0f;
  float front_ratio = 0.0f;
  float hind_ratio = 0.0f;
  const glm::vec3 root_position = glm::vec3(modified[static_cast<std::size_t>(root)][3]);
  for (std::size_t l = 0; l < legs.size(); ++l) {
    result.leg_tops[l] = top[l];
    const auto h = static_cast<std::size_t>(hoof[l]);
    const auto t = static_cast<std::size_t>(top[l]);
    const glm::vec3 hoof_at_rest = glm::vec3(original[h][3]);
    const glm::vec4 sole_local =
        glm::inverse(original[h]) * glm::vec4(hoof_at_rest.x, 0.0f, hoof_at_rest.z, 1.0f);
    const glm::vec3 sole_original = glm::vec3(original[h] * sole_local);
    const glm::vec3 sole_modified = glm::vec3(modified[h] * sole_local);
    const glm::vec3 top_modified = glm::vec3(modified[t][3]);
    const float length_original = glm::distance(glm::vec3(original[t][3]), sole_original);
    const float length_modified = glm::distance(top_modified, sole_modified);
    if (!(length_original > 1e-6f)) {
      return Error{where + ": leg '" + std::string(legs[l].top) + "' has zero length in the rest pose"};
    }
    const float ratio = length_modified / length_original;
    const glm::vec2 top_yz(top_modified.y - root_position.y, top_modified.z - root_position.z);
    if (legs[l].front) {
      front_ratio += 0.5f * ratio;
      front_top += 0.5f * top_yz;
      front_raise -= 0.5f * sole_modified.y;
    } else {
      hind_ratio += 0.5f * ratio;
      hind_top += 0.5f * top_yz;
      hind_raise -= 0.5f * sole_modified.y;
    }
  }
  result.front_ratio = front_ratio;
  result.hind_ratio = hind_ratio;
  result.stride_scale = 0.5f * (front_ratio + hind_ratio);
  // The body turns by `pitch` about the root and rises by `ground_offset`; the legs hang upright
  // from their top joints, so each pair's soles rise as much as its top joints:
  //   rise(top) = y cos p - z sin p - y + offset, equal to the pair's raise.
  // Subtracting the pairs gives A cos p - B sin p = C, solved by Newton's method from p = 0.
  const float a = front_top.x - hind_top.x;
  const float b = front_top.y - hind_top.y;
  const float c = front_raise - hind_raise + a;
  float pitch = 0.0f;
  for (int i = 0; i < 8; ++i) {
    const float f = a * std::cos(pitch) - b * std::sin(pitch) - c;
    const float df = -a * std::sin(pitch) - b * std::cos(pitch);
    if (std::abs(df) < 1e-9f) break;
    pitch -= f / df;
  }
  if (!std::isfinite(pitch) || std::abs(pitch) > 0.5f) {
    return Error{where + ": front and hind legs differ too much to level the body"};
  }
  result.pitch = pitch;
  result.ground_offset =
      hind_raise - (hind_top.x * std::cos(pitch) - hind_top.y * std::sin(pitch) - hind_top.x);
  return result;
}

bool has_horse_legs(const Skeleton& skeleton) {
  if (skeleton.find_joint("root") < 0) return false;
  return std::ranges::all_of(legs, [&](const Leg& leg) {
    return skeleton.find_joint(leg.top) >= 0 && skeleton.find_joint(leg.hoof) >= 0;
  });
}

Result<Locomotion> compute_locomotion(const Skeleton& skeleton, std::span<const Transform> modified_rest,
                                      const Gait& gait, const Clip* clip) {
  if (has_horse_legs(skeleton)) return compute_locomotion(skeleton, modified_rest);
  const std::string where = "skeleton '" + skeleton.name() + "': locomotion";
  const auto joints = static_cast<std::size_t>(skeleton.num_joints());
  if (modified_rest.size() != joints) {
    return Error{where + ": pose: " + std::to_string(modified_rest.size()) + " transforms for " +
                 std::to_string(joints) + " joints"};
  }
  if (gait.root < 0 || static_cast<std::size_t>(gait.root) >= joints || gait.feet.empty()) {
    return Error{where + ": the gait names no root or no feet of this skeleton"};
  }
  const std::vector<glm::mat4> original = model_matrices(skeleton, skeleton.rest_pose());
  const std::vector<glm::mat4> modified = model_matrices(skeleton, modified_rest);
  Locomotion result;
  result.root_joint = gait.root;
  result.root_rest = modified_rest[static_cast<std::size_t>(gait.root)].translation;
  float ratio_sum = 0.0f;
  float raise_sum = 0.0f;
  float front_sum = 0.0f;
  float hind_sum = 0.0f;
  int fronts = 0;
  for (const Foot& foot : gait.feet) {
    if (foot.joint < 0 || static_cast<std::size_t>(foot.joint) >= joints || foot.limb_top < 0 ||
        static_cast<std::size_t>(foot.limb_top) >= joints) {
      return Error{where + ": the gait's feet are not joints of this skeleton"};
    }
    const auto h = static_cast<std::size_t>(foot.joint);
    const auto t = static_cast<std::size_t>(foot.limb_top);
    const glm::vec3 end_at_rest = glm::vec3(original[h][3]);
    const glm::vec4 sole_local =
        glm::inverse(original[h]) * glm::vec4(end_at_rest.x, gait.ground, end_at_rest.z, 1.0f);
    const glm::vec3 sole_original = glm::vec3(original[h] * sole_local);
    const glm::vec3 sole_modified = glm::vec3(modified[h] * sole_local);
    const float length_original = glm::distance(glm::vec3(original[t][3]), sole_original);
    if (!(length_original > 1e-6f)) {
      return Error{where + ": limb '" + skeleton.joint_names()[t] + "' has zero length in the rest pose"};
    }
    const float ratio = glm::distance(glm::vec3(modified[t][3]), sole_modified) / length_original;
    ratio_sum += ratio;
    // The sole sits at the clip's ground height at rest; the body rises by what it sank and
    // by the ground height, so the clip's lowest foot point lands on y = 0.
    raise_sum -= sole_modified.y;
    (foot.front ? front_sum : hind_sum) += ratio;
    fronts += foot.front ? 1 : 0;
  }
  const auto feet = static_cast<float>(gait.feet.size());
  const int hinds = static_cast<int>(gait.feet.size()) - fronts;
  result.stride_scale = ratio_sum / feet;
  result.front_ratio = fronts > 0 ? front_sum / static_cast<float>(fronts) : result.stride_scale;
  result.hind_ratio = hinds > 0 ? hind_sum / static_cast<float>(hinds) : result.stride_scale;
  result.ground_offset = raise_sum / feet;
  if (gait.root_motion && !gait.root_translates) result.stride_scale = 1.0f;
  if (clip != nullptr && !gait.root_motion && gait.moves && clip->num_joints() == skeleton.num_joints()) {
    // A limb's length is not all of its stride: a bone lengthened along one axis swings its foot
    // through another arc. Measured, the shape's feet give the stride scale that holds them still.
    const float own = contact_speed(skeleton, *clip, skeleton.rest_pose(), gait);
    const float shaped = contact_speed(skeleton, *clip, modified_rest, gait);
    if (own > 0.0f && shaped > 0.0f) result.stride_scale = shaped / own;
  }
  return result;
}

void apply_locomotion(const Locomotion& locomotion, std::span<Transform> pose) {
  assert(locomotion.root_joint >= 0 && static_cast<std::size_t>(locomotion.root_joint) < pose.size() &&
         "apply_locomotion: root joint outside the pose");
  Transform& root = pose[static_cast<std::size_t>(locomotion.root_joint)];
  root.translation = locomotion.root_rest +
                     locomotion.stride_scale * (root.translation - locomotion.root_rest) +
                     glm::vec3(0.0f, locomotion.ground_offset, 0.0f);
  if (locomotion.pitch != 0.0f) {
    const glm::vec3 x(1.0f, 0.0f, 0.0f);
    root.rotation = glm::angleAxis(locomotion.pitch, x) * root.rotation;
    // The body's joints between the root and the legs turn about +X only, so undoing the pitch
    // at each leg top restores the legs' world orientation.
    const glm::quat undo = glm::angleAxis(-locomotion.pitch, x);
    for (const int top : locomotion.leg_tops) {
      if (top >= 0 && static_cast<std::size_t>(top) < pose.size()) {
        pose[static_cast<std::size_t>(top)].rotation = undo * pose[static_cast<std::size_t>(top)].rotation;
      }
    }
  }
}

glm::vec3 root_velocity(const Clip& clip, int joint) {
  if (joint < 0 || joint >= clip.num_joints() || clip.find_track(joint, ChannelTarget::translation) < 0) {
    return glm::vec3(0.0f);
  }
  std::vector<Transform> rest(static_cast<std::size_t>(clip.num_joints()));
  std::vector<Transform> start(rest.size());
  std::vector<Transform> end(rest.size());
  SamplingJob job;
  job.clip = &clip;
  job.looping = false;
  job.rest = rest;
  job.time = 0.0f;
  job.output = start;
  job.run();
  job.time = clip.duration();
  job.output = end;
  job.run();
  const auto j = static_cast<std::size_t>(joint);
  return (end[j].translation - start[j].translation) / clip.duration();
}

}  // namespace herd::anim
