// The built-in horse's skeleton: the fixed 48-joint contract (names, order, parents), placed on
// the proportions of a 1.6 m riding horse. Rest rotations are identity, so every local
// translation is the offset from the parent joint in model axes.
#include <array>
#include <cassert>
#include <string_view>

#include <glm/gtc/matrix_transform.hpp>

#include "herd/anim/horse.hpp"
#include "horse_internal.hpp"

namespace herd::anim {

namespace {

struct JointSpec {
  std::string_view name;
  int parent;
  glm::vec3 position;  // model space, bind pose
};

std::array<JointSpec, horse_joint_count> joint_table() {
  // Heights and lengths follow a 1.6 m horse: elbow near 1.0 m, knee 0.5 m, fetlock 0.22 m,
  // hock 0.56 m, point of hip 1.3 m, poll 1.8 m, nose to buttock 2.4 m. Seen from the side, the
  // fore cannon stands plumb under the forearm and the hind cannon plumb under the hock, and the
  // pasterns slope at 55 degrees to the ground, fore and hind: conformation guides give the
  // forearm and cannon on one vertical, the hind cannon vertical from the point of the hock,
  // and a hoof-pastern axis of about 50-55 degrees in front and 53-58 behind (Stashak, Adams'
  // Lameness in Horses, ch. 1).
  std::array<JointSpec, horse_joint_count> t = {{
      {"root", -1, {0.0f, 0.0f, -0.45f}},
      {"pelvis", 0, {0.0f, 1.42f, -0.45f}},
      {"spine_1", 1, {0.0f, 1.40f, -0.20f}},
      {"spine_2", 2, {0.0f, 1.40f, 0.05f}},
      {"spine_3", 3, {0.0f, 1.42f, 0.28f}},
      {"chest", 4, {0.0f, 1.40f, 0.50f}},
      {"belly", 3, {0.0f, 1.16f, -0.05f}},
      {"neck_1", 5, {0.0f, 1.42f, 0.72f}},
      {"neck_2", 7, {0.0f, 1.56f, 0.92f}},
      {"neck_3", 8, {0.0f, 1.70f, 1.10f}},
      {"head", 9, {0.0f, 1.79f, 1.21f}},
      {"jaw", 10, {0.0f, 1.58f, 1.24f}},
      {"muzzle", 10, {0.0f, 1.40f, 1.44f}},
      {"ear_l", 10, {0.055f, 1.87f, 1.20f}},
      {"ear_r", 10, {-0.055f, 1.87f, 1.20f}},
      {"forelock", 10, {0.0f, 1.86f, 1.25f}},
      {"mane_1", 7, {0.0f, 1.58f, 0.74f}},
      {"mane_2", 8, {0.0f, 1.74f, 0.96f}},
  }};
  auto leg = [&](int first, int chest_or_pelvis, float x, bool front) {
    if (front) {
      t[first + 0] = {"", chest_or_pelvis, {x * 0.85f, 1.45f, 0.50f}};  // scapula, top at the withers' side
      t[first + 1] = {"", first + 0, {x, 1.16f, 0.72f}};                // shoulder joint
      t[first + 2] = {"", first + 1, {x, 0.98f, 0.54f}};                // elbow
      t[first + 3] = {"", first + 2, {x, 0.51f, 0.55f}};                // knee, under the elbow
      t[first + 4] = {"", first + 3, {x, 0.22f, 0.545f}};               // fetlock, under the knee
      t[first + 5] = {"", first + 4, {x, 0.085f, 0.64f}};               // coronet
    } else {
      t[first + 0] = {"", chest_or_pelvis, {x, 1.27f, -0.60f}};   // hip joint
      t[first + 1] = {"", first + 0, {x * 1.1f, 0.96f, -0.42f}};  // stifle
      t[first + 2] = {"", first + 1, {x, 0.56f, -0.74f}};         // hock
      t[first + 3] = {"", first + 2, {x, 0.22f, -0.7345f}};       // fetlock, under the hock
      t[first + 4] = {"", first + 3, {x, 0.085f, -0.64f}};        // coronet
    }
  };
  leg(18, 5, horse_front_leg_x, true);
  leg(24, 5, -horse_front_leg_x, true);
  leg(30, 1, horse_hind_leg_x, false);
  leg(35, 1, -horse_hind_leg_x, false);
  static constexpr std::array<std::string_view, 6> front_full_l = {"scapula_fl", "humerus_fl", "forearm_fl",
                                                                   "cannon_fl",  "pastern_fl", "hoof_fl"};
  static constexpr std::array<std::string_view, 6> front_full_r = {"scapula_fr", "humerus_fr", "forearm_fr",
                                                                   "cannon_fr",  "pastern_fr", "hoof_fr"};
  static constexpr std::array<std::string_view, 5> hind_full_l = {"femur_hl", "tibia_hl", "cannon_hl",
                                                                  "pastern_hl", "hoof_hl"};
  static constexpr std::array<std::string_view, 5> hind_full_r = {"femur_hr", "tibia_hr", "cannon_hr",
                                                                  "pastern_hr", "hoof_hr"};
  for (int i = 0; i < 6; ++i) {
    t[18 + i].name = front_full_l[i];
    t[24 + i].name = front_full_r[i];
  }
  for (int i = 0; i < 5; ++i) {
    t[30 + i].name = hind_full_l[i];
    t[35 + i].name = hind_full_r[i];
  }
  // The dock rises from the croup, arches back and hangs down; its 8 joints follow that curve.
  static constexpr std::array<std::string_view, 8> tail_names = {"tail_1", "tail_2", "tail_3", "tail_4",
                                                                 "tail_5", "tail_6", "tail_7", "tail_8"};
  const std::array<glm::vec3, 8> tail_points = {{{0.0f, 1.47f, -0.86f},
                                                 {0.0f, 1.44f, -0.95f},
                                                 {0.0f, 1.36f, -1.01f},
                                                 {0.0f, 1.25f, -1.04f},
                                                 {0.0f, 1.12f, -1.06f},
                                                 {0.0f, 0.98f, -1.07f},
                                                 {0.0f, 0.84f, -1.075f},
                                                 {0.0f, 0.70f, -1.08f}}};
  for (int i = 0; i < 8; ++i) t[40 + i] = {tail_names[i], i == 0 ? 1 : 40 + i - 1, tail_points[i]};
  return t;
}

}  // namespace

glm::vec3 horse_joint_position(int joint) {
  assert(joint >= 0 && joint < horse_joint_count && "horse joint index out of range");
  return joint_table()[joint].position;
}

RawSkeleton build_horse_skeleton() {
  const auto table = joint_table();
  RawSkeleton skeleton;
  skeleton.name = "horse";
  skeleton.joints.reserve(table.size());
  for (const JointSpec& spec : table) {
    RawJoint joint;
    joint.name = std::string(spec.name);
    joint.parent = spec.parent;
    const glm::vec3 parent_position = spec.parent < 0 ? glm::vec3(0.0f) : table[spec.parent].position;
    joint.rest.translation = spec.position - parent_position;
    joint.inverse_bind = glm::translate(glm::mat4(1.0f), -spec.position);
    skeleton.joints.push_back(std::move(joint));
  }
  return skeleton;
}

}  // namespace herd::anim
