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
// Figures for a real horse at the walk (Back & Clayton, Equine Locomotion; Hildebrand, Science
// 1965, for the footfall pattern): a stride of about 1.0-1.2 times the height at the withers,
// 50-60 strides a minute, each hoof on the ground 60-65 % of the stride, the fore limb's carpus
// straight while it carries weight, the heel lifting before the toe ("breakover") in the last
// part of stance, and the head and neck nodding twice a stride.
constexpr float duty_factor = 0.62f;         // each hoof is on the ground 62 % of the cycle
constexpr float stride_per_height = 1.38f;   // stride / shoulder-joint height: 1.6 m for the built-in horse
constexpr float breakover_fraction = 0.10f;  // the heel lifts over the last tenth of the cycle in stance
constexpr float breakover_angle = 0.55f;     // radians the hoof has turned about its toe at lift-off
constexpr float reach_margin = 0.985f;       // a stance leg stays below 98.5 % of full extension
constexpr float front_lift_per_height = 0.10f;
constexpr float hind_lift_per_height = 0.085f;
constexpr float front_knee_flex = 1.20f;    // radians at mid-swing (carpus folds the cannon back)
constexpr float hind_hock_flex = -0.60f;    // radians at mid-swing (hock folds the cannon forward)
constexpr float hind_stance_flex = -0.10f;  // the hock gives a little under weight at mid-stance
constexpr float front_hoof_pitch = 0.55f;   // radians of hoof flip at mid-swing, over breakover's
constexpr float hind_hoof_pitch = 0.55f;
constexpr float chest_pitch = 0.012f;  // radians, twice a cycle; the trunk's pitch comes from the legs
constexpr int girdle_smoothing = 6;    // frames: half-width of the box filter on body height
constexpr std::array<float, 3> neck_nod = {0.035f, 0.030f, 0.060f};  // neck_1, neck_2, head
constexpr std::array<float, 3> tail_sway = {0.10f, 0.14f, 0.18f};    // tail_1..3 about +Y
constexpr float tail_lift = 0.04f;
constexpr float tail_follow = 0.6f;  // how much of the croup's pitch the dock takes, late

struct Leg {
  // Joints from the top of the leg down: humerus/femur, forearm/tibia, cannon, pastern, hoof.
  std::array<int, 5> joint{};
  int parent = -1;  // the joint above the leg (scapula or pelvis)
  float touchdown = 0.0f;
  bool front = true;
  std::array<Yz, 5> bone{};  // rest vectors: top→2nd, 2nd→3rd, 3rd→fetlock, fetlock→coronet, coronet→sole
  float upper = 0.0f;        // |bone 0|
  float bend_side = 1.0f;  // which side of the top→fetlock line the second joint lies on at rest
  Yz rest_top{0.0f};
  Yz rest_sole{0.0f};
  Yz rest_toe{0.0f};
  float centre = 0.0f;  // forward shift of the stance centre from the rest toe
  float lift = 0.0f;
  float flex = 0.0f;
  float pitch = 0.0f;
};

// Where a hoof is at one phase of its own cycle (0 = touchdown), relative to the body: the toe's
// height and its forward offset from the rest toe, the hoof's turn about the toe (positive lifts
// the heel) and the flexion of the leg's lower joint.
struct HoofState {
  float height = 0.0f;
  float offset = 0.0f;
  float hoof = 0.0f;
  float flex = 0.0f;
  bool stance = false;
};

HoofState hoof_state(const Leg& leg, float stride, float phase) {
  HoofState h;
  const float stance = duty_factor * stride;
  if (phase <= duty_factor) {
    h.stance = true;
    h.offset = leg.centre + 0.5f * stance - stride * phase;
    const float heel = (phase - (duty_factor - breakover_fraction)) / breakover_fraction;
    h.hoof = breakover_angle * smoothstep(std::clamp(heel, 0.0f, 1.0f));
    h.flex = leg.front ? 0.0f : hind_stance_flex * std::sin(pi * phase / duty_factor);
  } else {
    const float u = (phase - duty_factor) / (1.0f - duty_factor);
    h.offset = leg.centre - 0.5f * stance + stride * smoothstep(u) - stride * (1.0f - duty_factor) * u;
    const float arc = std::sin(pi * u);
    h.height = leg.lift * arc;
    h.hoof = breakover_angle * (1.0f - smoothstep(u)) + leg.pitch * arc * arc;
    h.flex = leg.flex * arc;
  }
  return h;
}

// The fetlock with the toe at `toe` and the hoof turned by `hoof`: pastern and hoof turn as one about the
// toe.
Yz fetlock_at(const Leg& leg, Yz toe, float hoof) {
  const Yz sole = toe + rotate(hoof, leg.rest_sole - leg.rest_toe);
  return sole - rotate(hoof, leg.bone[4]) - rotate(hoof, leg.bone[3]);
}

// The length of the leg from its top joint to the fetlock at full reach with `flex` at the lower
// joint, less the margin.
float stance_reach(const Leg& leg, float flex) {
  return reach_margin * (leg.upper + glm::length(leg.bone[1] + rotate(flex, leg.bone[2])));
}

// Two-bone solve in the sagittal plane: places the leg so that its toe reaches `toe` with the
// hoof turned by `hoof_angle` (world) and the lower joint flexed by `flex`; writes the local
// angles of the four animated leg bones given the cumulative angle of the joint above.
void solve_leg(const Leg& leg, Yz top, float parent_angle, Yz toe, float hoof_angle, float flex,
               std::vector<float>& local) {
  const Yz fetlock = fetlock_at(leg, toe, hoof_angle);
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

// A cyclic signal's lower envelope made smooth: the minimum over ±2w, then two box filters of
// ±w. Each output sample stays at or below the input there (every window it averages holds the
// minimum of a window around that sample).
std::vector<float> smooth_below(const std::vector<float>& x, int w) {
  const int n = static_cast<int>(x.size());
  auto at = [n](const std::vector<float>& v, int i) {
    return v[static_cast<std::size_t>(((i % n) + n) % n)];
  };
  std::vector<float> low(x.size());
  for (int i = 0; i < n; ++i) {
    float m = at(x, i);
    for (int k = -2 * w; k <= 2 * w; ++k) m = std::min(m, at(x, i + k));
    low[static_cast<std::size_t>(i)] = m;
  }
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<float> box(x.size());
    for (int i = 0; i < n; ++i) {
      float sum = 0.0f;
      for (int k = -w; k <= w; ++k) sum += at(low, i + k);
      box[static_cast<std::size_t>(i)] = sum / static_cast<float>(2 * w + 1);
    }
    low = std::move(box);
  }
  return low;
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
    if (std::abs(std::abs(q.w) - 1.0f) > 1e-4f ||
        glm::any(glm::greaterThan(glm::abs(joint.rest.scale - 1.0f), glm::vec3(1e-4f)))) {
      return Error{where + ": joint '" + joint.name + "': rest rotation or scale is not identity"};
    }
    if (joint.parent >= static_cast<int>(i) || joint.parent < -1) {
      return Error{where + ": joint '" + joint.name + "': parent does not come first"};
    }
    rest[i] = joint.rest.translation +
              (joint.parent < 0 ? glm::vec3(0.0f) : rest[static_cast<std::size_t>(joint.parent)]);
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
  if (horse.joints[static_cast<std::size_t>(root)].parent != -1)
    return Error{where + ": joint 'root' has a parent"};

  WalkPhases phases;
  std::array<Leg, 4> legs;
  const std::array<std::array<const char*, 5>, 4> leg_names = {{
      {"humerus_fl", "forearm_fl", "cannon_fl", "pastern_fl", "hoof_fl"},
      {"humerus_fr", "forearm_fr", "cannon_fr", "pastern_fr", "hoof_fr"},
      {"femur_hl", "tibia_hl", "cannon_hl", "pastern_hl", "hoof_hl"},
      {"femur_hr", "tibia_hr", "cannon_hr", "pastern_hr", "hoof_hr"},
  }};
  const std::array<float, 4> touchdowns = {phases.fore_left, phases.fore_right, phases.hind_left,
                                           phases.hind_right};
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
    if (!(p(4).x > 0.0f))
      return Error{where + ": joint '" + std::string(leg_names[l][4]) + "' is not above the ground"};
    leg.rest_sole = Yz(0.0f, p(4).y);
    leg.rest_toe = Yz(0.0f, p(4).y + walk_toe_per_coronet * p(4).x);
    for (std::size_t k = 0; k < 4; ++k) leg.bone[k] = p(k + 1) - p(k);
    leg.bone[4] = leg.rest_sole - p(4);
    leg.upper = glm::length(leg.bone[0]);
    const Yz to_fetlock = p(3) - p(0);
    leg.bend_side = cross(to_fetlock, leg.bone[0]) >= 0.0f ? 1.0f : -1.0f;
    const float height = leg.rest_top.x;
    leg.lift = (leg.front ? front_lift_per_height : hind_lift_per_height) * height;
    leg.flex = leg.front ? front_knee_flex : hind_hock_flex;
    leg.pitch = leg.front ? front_hoof_pitch : hind_hoof_pitch;
  }
  const float shoulder_height = 0.5f * (legs[0].rest_top.x + legs[1].rest_top.x);
  const float stride = stride_per_height * shoulder_height;

  // How high a stance leg lets its top joint stand, relative to its rest height, with the toe
  // `offset` ahead of the rest toe in the body's frame.
  auto allowed_rise = [&](const Leg& leg, const HoofState& h) {
    const Yz fetlock = fetlock_at(leg, leg.rest_toe + Yz(h.height, h.offset), h.hoof);
    const float reach = stance_reach(leg, h.flex);
    const float along = leg.rest_top.y - fetlock.y;
    if (std::abs(along) >= reach) return -1e3f;
    return fetlock.x + std::sqrt(reach * reach - along * along) - leg.rest_top.x;
  };
  // Each leg's stance is centred where it asks the body to come down least: over the stance the
  // toe goes back by duty × stride, and the heel's lift at breakover carries the fetlock forward.
  constexpr int samples = walk_frames;
  for (Leg& leg : legs) {
    float best_drop = 1e9f;
    float best_centre = 0.0f;
    for (float centre = -0.3f * stride; centre <= 0.3f * stride; centre += 0.0025f * stride) {
      leg.centre = centre;
      float drop = 0.0f;
      for (int i = 0; i <= samples; ++i) {
        const float phase = duty_factor * static_cast<float>(i) / static_cast<float>(samples);
        drop = std::max(drop, -allowed_rise(leg, hoof_state(leg, stride, phase)));
      }
      if (drop < best_drop) {
        best_drop = drop;
        best_centre = centre;
      }
    }
    leg.centre = best_centre;
  }

  // Body height: each girdle (shoulders, hips) stands as high as its stance legs allow, never
  // above the rest pose, smoothed from below; the lowest dip is the crouch the stride costs.
  std::array<std::vector<float>, 2> girdle;  // front, hind: rise of the top joints per frame
  for (std::size_t g = 0; g < 2; ++g) {
    std::vector<float> rise(static_cast<std::size_t>(walk_frames), 0.0f);
    for (int f = 0; f < walk_frames; ++f) {
      const float s = static_cast<float>(f) / static_cast<float>(walk_frames);
      for (std::size_t l = 2 * g; l < 2 * g + 2; ++l) {
        const HoofState h = hoof_state(legs[l], stride, wrap01(s - legs[l].touchdown));
        if (h.stance)
          rise[static_cast<std::size_t>(f)] =
              std::min(rise[static_cast<std::size_t>(f)], allowed_rise(legs[l], h));
      }
    }
    girdle[g] = smooth_below(rise, girdle_smoothing);
    const float lowest = *std::min_element(girdle[g].begin(), girdle[g].end());
    if (-lowest > 0.25f * shoulder_height) return Error{where + ": legs too short for the stride"};
  }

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
  // Forward kinematics of everything in the sagittal plane from the current local angles (the
  // tail's sway is about +Y and nothing below the tail matters for the legs).
  auto pose_body = [&](glm::vec3 root_translation) {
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
  };
  // The girdles' mean top-joint rise above rest for a body lift and pitch (about the pelvis).
  auto girdle_rise = [&](float lift, float pitch) {
    local[static_cast<std::size_t>(pelvis)] = pitch;
    pose_body(root_rest + glm::vec3(0.0f, lift, 0.0f));
    glm::vec2 rise(0.0f);
    for (std::size_t l = 0; l < legs.size(); ++l) {
      rise[l < 2 ? 0 : 1] +=
          0.5f * (position[static_cast<std::size_t>(legs[l].joint[0])].x - legs[l].rest_top.x);
    }
    return rise;
  };
  auto chest_angle = [](float cycle) { return chest_pitch * std::sin(2.0f * cycle + 0.8f); };
  // Body lift and pitch per frame that put both girdles at their heights: Newton's method on two
  // unknowns, from level (a few steps; the map is nearly linear).
  std::vector<float> body_lift(static_cast<std::size_t>(walk_frames));
  std::vector<float> body_pitch(static_cast<std::size_t>(walk_frames));
  for (int f = 0; f < walk_frames; ++f) {
    std::fill(local.begin(), local.end(), 0.0f);
    local[static_cast<std::size_t>(chest)] =
        chest_angle(2.0f * pi * static_cast<float>(f) / static_cast<float>(walk_frames));
    const glm::vec2 target(girdle[0][static_cast<std::size_t>(f)], girdle[1][static_cast<std::size_t>(f)]);
    float lift = target.y;
    float pitch = 0.0f;
    for (int step = 0; step < 4; ++step) {
      const float h = 1e-3f;
      const glm::vec2 r = girdle_rise(lift, pitch) - target;
      const glm::vec2 d_lift = (girdle_rise(lift + h, pitch) - target - r) / h;
      const glm::vec2 d_pitch = (girdle_rise(lift, pitch + h) - target - r) / h;
      const float det = d_lift.x * d_pitch.y - d_pitch.x * d_lift.y;
      if (std::abs(det) < 1e-9f) break;
      lift -= (r.x * d_pitch.y - d_pitch.x * r.y) / det;
      pitch -= (d_lift.x * r.y - r.x * d_lift.y) / det;
    }
    body_lift[static_cast<std::size_t>(f)] = lift;
    body_pitch[static_cast<std::size_t>(f)] = pitch;
  }

  for (int k = 0; k < keys; ++k) {
    const int f = k % walk_frames;
    const float s = static_cast<float>(f) / static_cast<float>(walk_frames);
    const float cycle = 2.0f * pi * s;
    std::fill(local.begin(), local.end(), 0.0f);
    std::fill(yaw.begin(), yaw.end(), 0.0f);
    const float advance = stride * static_cast<float>(k) / static_cast<float>(walk_frames);
    const float lift = body_lift[static_cast<std::size_t>(f)];
    const float pitch = body_pitch[static_cast<std::size_t>(f)];
    local[static_cast<std::size_t>(chest)] = chest_angle(cycle);
    // Head nod twice per cycle, each joint a little after the one before.
    for (std::size_t i = 0; i < nod.size(); ++i) {
      local[static_cast<std::size_t>(nod[i])] =
          neck_nod[i] *
          std::sin(2.0f * (cycle - 2.0f * pi * phases.fore_left) - 0.5f * static_cast<float>(i));
    }
    // The dock follows the croup late: it keeps part of the pitch the croup had a tenth of a
    // cycle before, and sways once a cycle, the wave travelling down the dock.
    const float croup_before =
        body_pitch[static_cast<std::size_t>((f + walk_frames - walk_frames / 10) % walk_frames)];
    for (std::size_t i = 0; i < tail.size(); ++i) {
      yaw[static_cast<std::size_t>(tail[i])] = tail_sway[i] * std::sin(cycle - 0.6f * static_cast<float>(i));
      local[static_cast<std::size_t>(tail[i])] =
          tail_lift * std::sin(2.0f * cycle - 0.6f * static_cast<float>(i)) +
          (i == 0 ? tail_follow * (croup_before - pitch) : 0.0f);
    }
    const glm::vec3 root_translation = root_rest + glm::vec3(0.0f, lift, advance);
    local[static_cast<std::size_t>(pelvis)] = pitch;
    pose_body(root_translation);
    for (const Leg& leg : legs) {
      const HoofState h = hoof_state(leg, stride, wrap01(s - leg.touchdown));
      const Yz toe = leg.rest_toe + Yz(h.height, advance + h.offset);
      const auto top = static_cast<std::size_t>(leg.joint[0]);
      solve_leg(leg, position[top], cumulative[static_cast<std::size_t>(leg.parent)], toe, h.hoof, h.flex,
                local);
    }
    for (std::size_t j = 1; j < walk_joints.size(); ++j) {
      const auto joint = static_cast<std::size_t>(animated[j]);
      const glm::quat q = glm::angleAxis(yaw[joint], glm::vec3(0.0f, 1.0f, 0.0f)) *
                          glm::angleAxis(local[joint], glm::vec3(1.0f, 0.0f, 0.0f));
      rotations[j].insert(rotations[j].end(), {q.x, q.y, q.z, q.w});
    }
    root_values.insert(root_values.end(), {root_translation.x, root_translation.y, root_translation.z});
  }
  clip.channels.push_back(
      {root, ChannelTarget::translation, Interpolation::linear, times, std::move(root_values)});
  for (std::size_t j = 1; j < walk_joints.size(); ++j) {
    clip.channels.push_back(
        {animated[j], ChannelTarget::rotation, Interpolation::linear, times, std::move(rotations[j])});
  }
  return clip;
}

}  // namespace herd::anim
