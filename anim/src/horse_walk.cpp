#include "herd/anim/horse_walk.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

namespace herd::anim {

namespace {

// The walk lives in the sagittal plane: every leg and body rotation is about +X, so positions
// are worked out as (y, z) pairs and a rotation by a maps (y, z) to
// (y cos a - z sin a, y sin a + z cos a), i.e. positive angles swing a downward bone backwards.
using Yz = glm::vec2;

constexpr float pi = std::numbers::pi_v<float>;

Yz yz(glm::vec3 v) { return {v.y, v.z}; }

Yz rotate(float a, Yz v) {
  const float c = std::cos(a);
  const float s = std::sin(a);
  return {v.x * c - v.y * s, v.x * s + v.y * c};
}

float angle_of(Yz v) { return std::atan2(v.y, v.x); }

float cross(Yz a, Yz b) { return a.x * b.y - a.y * b.x; }

float wrap01(float x) { return x - std::floor(x); }

float smoothstep(float u) { return u * u * (3.0f - 2.0f * u); }

// Shape of the gait. Fractions are of one cycle; lengths scale with the horse's leg heights.
constexpr float duty_factor = 0.65f;         // each hoof is on the ground 65 % of the cycle
constexpr float stride_per_height = 0.75f;   // stride (body advance per cycle) / shoulder height
constexpr float reach_margin = 0.97f;        // legs in stance stay below 97 % of full extension
constexpr float bob_per_height = 0.010f;     // vertical body bob, twice per cycle
constexpr float front_lift_per_height = 0.10f;
constexpr float hind_lift_per_height = 0.08f;
constexpr float front_knee_flex = 1.20f;     // radians at mid-swing (carpus folds the cannon back)
constexpr float hind_hock_flex = -0.60f;     // radians at mid-swing (hock folds the cannon forward)
constexpr float front_hoof_pitch = 1.00f;    // radians of hoof flip at mid-swing
constexpr float hind_hoof_pitch = 0.80f;
constexpr float pelvis_pitch = 0.015f;       // radians
constexpr float chest_pitch = 0.012f;
constexpr std::array<float, 3> neck_nod = {0.035f, 0.030f, 0.060f};  // neck_1, neck_2, head
constexpr std::array<float, 3> tail_sway = {0.10f, 0.14f, 0.18f};    // tail_1..3 about +Y
constexpr float tail_lift = 0.04f;

struct Leg {
  // Joints from the top of the leg down: humerus/femur, forearm/tibia, cannon, pastern, hoof.
  std::array<int, 5> joint{};
  int parent = -1;  // the joint above the leg (scapula or pelvis)
  float touchdown = 0.0f;
  bool front = true;
  std::array<Yz, 5> bone{};  // rest vectors: top→2nd, 2nd→3rd, 3rd→fetlock, fetlock→coronet, coronet→sole
  float upper = 0.0f;        // |bone 0|
  float bend_side = 1.0f;    // which side of the top→fetlock line the second joint lies on at rest
  Yz rest_top{0.0f};
  Yz rest_sole{0.0f};
  float centre = 0.0f;  // forward shift of the stance centre from the rest sole
  float lift = 0.0f;
  float flex = 0.0f;
  float pitch = 0.0f;
};

struct Frame {
  std::vector<float> angle;  // local rotation about +X per joint
};

// Two-bone solve in the sagittal plane: places the leg so that its sole reaches `sole` with the
// hoof turned by `hoof_angle` (world) and the lower joint flexed by `flex`; writes the local
// angles of the four animated leg bones given the cumulative angle of the joint above.
void solve_leg(const Leg& leg, Yz top, float parent_angle, Yz sole, float hoof_angle, float flex,
               std::vector<float>& local) {
  const Yz coronet = sole - rotate(hoof_angle, leg.bone[4]);
  const Yz fetlock = coronet - rotate(hoof_angle, leg.bone[3]);
  const Yz lower = leg.bone[1] + rotate(flex, leg.bone[2]);  // 2nd joint → fetlock, in its frame
  const float a = leg.upper;
  const float b = glm::length(lower);
  const Yz to_fetlock = fetlock - top;
  const float reach = glm::length(to_fetlock);
  const float d = std::clamp(reach, std::abs(a - b) + 1e-5f, a + b - 1e-5f);
  const float cos_top = std::clamp((a * a + d * d - b * b) / (2.0f * a * d), -1.0f, 1.0f);
  const Yz dir = reach > 1e-6f ? to_fetlock / reach : Yz(-1.0f, 0.0f);
  const Yz upper = rotate(leg.bend_side * std::acos(cos_top), dir) * a;
  const Yz middle = top + upper;
  const float upper_angle = angle_of(upper) - angle_of(leg.bone[0]);
  const float lower_angle = angle_of(fetlock - middle) - angle_of(lower);
  local[static_cast<std::size_t>(leg.joint[0])] = upper_angle - parent_angle;
  local[static_cast<std::size_t>(leg.joint[1])] = lower_angle - upper_angle;
  local[static_cast<std::size_t>(leg.joint[2])] = flex;
  local[static_cast<std::size_t>(leg.joint[3])] = hoof_angle - (lower_angle + flex);
}

}  // namespace

Result<RawClip> build_walk_clip(const RawSkeleton& horse) {
  const std::string where = "skeleton '" + horse.name + "': walk";
  const std::size_t n = horse.joints.size();
  auto find = [&](std::string_view name) -> int {
    for (std::size_t i = 0; i < n; ++i) {
      if (horse.joints[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  // Model-space rest positions; the walk needs the contract's bind pose (identity rotations,
  // unit scales) so local translations are model-space offsets.
  std::vector<glm::vec3> rest(n);
  for (std::size_t i = 0; i < n; ++i) {
    const RawJoint& joint = horse.joints[i];
    const glm::quat q = joint.rest.rotation;
    if (std::abs(std::abs(q.w) - 1.0f) > 1e-4f || glm::any(glm::greaterThan(glm::abs(joint.rest.scale - 1.0f), glm::vec3(1e-4f)))) {
      return Error{where + ": joint '" + joint.name + "': rest rotation or scale is not identity"};
    }
    if (joint.parent >= static_cast<int>(i) || joint.parent < -1) {
      return Error{where + ": joint '" + joint.name + "': parent does not come first"};
    }
    rest[i] = joint.rest.translation + (joint.parent < 0 ? glm::vec3(0.0f) : rest[static_cast<std::size_t>(joint.parent)]);
  }
  std::array<int, walk_joints.size()> animated{};
  for (std::size_t j = 0; j < walk_joints.size(); ++j) {
    animated[j] = find(walk_joints[j]);
    if (animated[j] < 0) return Error{where + ": no joint '" + std::string(walk_joints[j]) + "'"};
  }
  const int root = animated[0];
  const int pelvis = animated[1];
  const int chest = animated[2];
  const std::array<int, 3> nod = {animated[3], animated[4], animated[5]};
  const std::array<int, 3> tail = {animated[6], animated[7], animated[8]};
  if (horse.joints[static_cast<std::size_t>(root)].parent != -1) return Error{where + ": joint 'root' has a parent"};

  WalkPhases phases;
  std::array<Leg, 4> legs;
  const std::array<std::array<const char*, 5>, 4> leg_names = {{
      {"humerus_fl", "forearm_fl", "cannon_fl", "pastern_fl", "hoof_fl"},
      {"humerus_fr", "forearm_fr", "cannon_fr", "pastern_fr", "hoof_fr"},
      {"femur_hl", "tibia_hl", "cannon_hl", "pastern_hl", "hoof_hl"},
      {"femur_hr", "tibia_hr", "cannon_hr", "pastern_hr", "hoof_hr"},
  }};
  const std::array<float, 4> touchdowns = {phases.fore_left, phases.fore_right, phases.hind_left, phases.hind_right};
  for (std::size_t l = 0; l < legs.size(); ++l) {
    Leg& leg = legs[l];
    for (std::size_t k = 0; k < 5; ++k) {
      leg.joint[k] = find(leg_names[l][k]);
      if (leg.joint[k] < 0) return Error{where + ": no joint '" + std::string(leg_names[l][k]) + "'"};
      if (k > 0 && horse.joints[static_cast<std::size_t>(leg.joint[k])].parent != leg.joint[k - 1]) {
        return Error{where + ": joint '" + std::string(leg_names[l][k]) + "' is not a child of '" +
                     leg_names[l][k - 1] + "'"};
      }
    }
    leg.front = l < 2;
    leg.touchdown = touchdowns[l];
    leg.parent = horse.joints[static_cast<std::size_t>(leg.joint[0])].parent;
    const auto p = [&](std::size_t k) { return yz(rest[static_cast<std::size_t>(leg.joint[k])]); };
    leg.rest_top = p(0);
    leg.rest_sole = Yz(0.0f, p(4).y);
    if (!(p(4).x > 0.0f)) return Error{where + ": joint '" + std::string(leg_names[l][4]) + "' is not above the ground"};
    for (std::size_t k = 0; k < 4; ++k) leg.bone[k] = p(k + 1) - p(k);
    leg.bone[4] = leg.rest_sole - p(4);
    leg.upper = glm::length(leg.bone[0]);
    const Yz to_fetlock = p(3) - p(0);
    leg.bend_side = cross(to_fetlock, leg.bone[0]) >= 0.0f ? 1.0f : -1.0f;
    const float height = leg.rest_top.x;
    leg.lift = (leg.front ? front_lift_per_height : hind_lift_per_height) * height;
    leg.flex = leg.front ? front_knee_flex : hind_hock_flex;
    leg.pitch = leg.front ? front_hoof_pitch : hind_hoof_pitch;
    // Centre the stance half-way between the rest sole and the point under the top joint.
    leg.centre = 0.5f * (p(0).y - p(3).y);
  }

  // Stride and crouch: the stance legs must reach from their top joint to the fetlock over the
  // whole stance. Take the stride from the shoulder height, then lower the body as much as the
  // legs need (the bend shows at elbow and stifle).
  const float shoulder_height = 0.5f * (legs[0].rest_top.x + legs[1].rest_top.x);
  const float stride = stride_per_height * shoulder_height;
  const float bob = bob_per_height * shoulder_height;
  float crouch = 0.0f;
  for (const Leg& leg : legs) {
    const float reach = reach_margin * (leg.upper + glm::length(leg.bone[1] + leg.bone[2]));
    const Yz fetlock = leg.rest_sole - leg.bone[4] - leg.bone[3];
    const float forward = std::abs(fetlock.y + leg.centre - leg.rest_top.y) + 0.5f * duty_factor * stride;
    const float height = leg.rest_top.x + bob - fetlock.x;
    if (forward >= reach) return Error{where + ": legs too short for the stride"};
    crouch = std::max(crouch, height - std::sqrt(reach * reach - forward * forward));
  }
  if (crouch > 0.25f * shoulder_height) return Error{where + ": legs cannot reach the ground"};

  RawClip clip;
  clip.name = "walk";
  clip.duration = walk_duration;
  const int keys = walk_frames + 1;  // frame 130 closes the loop one stride further on
  std::vector<float> times(static_cast<std::size_t>(keys));
  for (int k = 0; k < keys; ++k) times[static_cast<std::size_t>(k)] = static_cast<float>(k) / walk_fps;
  times.back() = walk_duration;
  std::vector<std::vector<float>> rotations(walk_joints.size());
  std::vector<float> root_values;

  std::vector<float> local(n, 0.0f);
  std::vector<float> cumulative(n, 0.0f);
  std::vector<Yz> position(n);
  std::vector<float> yaw(n, 0.0f);
  const glm::vec3 root_rest = horse.joints[static_cast<std::size_t>(root)].rest.translation;
  for (int k = 0; k < keys; ++k) {
    const float s = static_cast<float>(k % walk_frames) / static_cast<float>(walk_frames);
    const float cycle = 2.0f * pi * s;
    std::fill(local.begin(), local.end(), 0.0f);
    std::fill(yaw.begin(), yaw.end(), 0.0f);
    // Body: lowest just after each hind touchdown, pitching gently with the front/hind beats.
    const float body_y = -crouch + bob * std::cos(2.0f * cycle - 2.0f * pi * 0.15f);
    local[static_cast<std::size_t>(pelvis)] = pelvis_pitch * std::sin(2.0f * cycle);
    local[static_cast<std::size_t>(chest)] = chest_pitch * std::sin(2.0f * cycle + 0.8f);
    // Head nod twice per cycle, each joint a little after the one before.
    for (std::size_t i = 0; i < nod.size(); ++i) {
      local[static_cast<std::size_t>(nod[i])] =
          neck_nod[i] * std::sin(2.0f * (cycle - 2.0f * pi * phases.fore_left) - 0.5f * static_cast<float>(i));
    }
    // Tail sways once per cycle, the wave travelling down the dock.
    for (std::size_t i = 0; i < tail.size(); ++i) {
      yaw[static_cast<std::size_t>(tail[i])] = tail_sway[i] * std::sin(cycle - 0.6f * static_cast<float>(i));
      local[static_cast<std::size_t>(tail[i])] = tail_lift * std::sin(2.0f * cycle - 0.6f * static_cast<float>(i));
    }
    const glm::vec3 root_translation = root_rest + glm::vec3(0.0f, body_y, stride * static_cast<float>(k) /
                                                                                 static_cast<float>(walk_frames));
    // Forward kinematics of everything but the legs, in the sagittal plane (the tail's sway is
    // about +Y and nothing below the tail matters for the legs).
    for (std::size_t i = 0; i < n; ++i) {
      const int parent = horse.joints[i].parent;
      if (parent < 0) {
        position[i] = yz(static_cast<int>(i) == root ? root_translation : horse.joints[i].rest.translation);
        cumulative[i] = local[i];
      } else {
        const auto p = static_cast<std::size_t>(parent);
        position[i] = position[p] + rotate(cumulative[p], yz(horse.joints[i].rest.translation));
        cumulative[i] = cumulative[p] + local[i];
      }
    }
    const float advance = stride * static_cast<float>(k) / static_cast<float>(walk_frames);
    for (const Leg& leg : legs) {
      const float phase = wrap01(s - leg.touchdown);
      // Sole relative to where the rest sole would be, carried forward with the root.
      float offset = 0.0f;
      float height = 0.0f;
      float hoof = 0.0f;
      float flex = 0.0f;
      if (phase < duty_factor) {
        offset = leg.centre + 0.5f * duty_factor * stride - stride * phase;
      } else {
        const float u = (phase - duty_factor) / (1.0f - duty_factor);
        offset = leg.centre - 0.5f * duty_factor * stride + stride * smoothstep(u) - stride * (1.0f - duty_factor) * u;
        const float arc = std::sin(pi * u);
        height = leg.lift * arc;
        hoof = leg.pitch * arc * arc;
        flex = leg.flex * arc;
      }
      const Yz sole(height, leg.rest_sole.y + advance + offset);
      const auto top = static_cast<std::size_t>(leg.joint[0]);
      solve_leg(leg, position[top], cumulative[static_cast<std::size_t>(leg.parent)], sole, hoof, flex, local);
    }
    for (std::size_t j = 1; j < walk_joints.size(); ++j) {
      const auto joint = static_cast<std::size_t>(animated[j]);
      const glm::quat q = glm::angleAxis(yaw[joint], glm::vec3(0.0f, 1.0f, 0.0f)) *
                          glm::angleAxis(local[joint], glm::vec3(1.0f, 0.0f, 0.0f));
      rotations[j].insert(rotations[j].end(), {q.x, q.y, q.z, q.w});
    }
    root_values.insert(root_values.end(), {root_translation.x, root_translation.y, root_translation.z});
  }
  clip.channels.push_back({root, ChannelTarget::translation, Interpolation::linear, times, std::move(root_values)});
  for (std::size_t j = 1; j < walk_joints.size(); ++j) {
    clip.channels.push_back({animated[j], ChannelTarget::rotation, Interpolation::linear, times, std::move(rotations[j])});
  }
  return clip;
}

}  // namespace herd::anim
