#include "herd/anim/horse_walk.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "contract_skeleton.hpp"
#include "herd/anim/clip.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skeleton_modifier.hpp"

namespace herd::anim {
namespace {

// Hoof order in the helpers: fl, fr, hl, hr. Lateral sequence: hl, fl, hr, fr.
constexpr std::array<std::size_t, 4> lateral_sequence = {2, 0, 3, 1};

struct Walk {
  RawSkeleton raw;
  Skeleton skeleton;
  RawClip raw_clip;
  Clip clip;
  testing::HoofPoints hooves;

  explicit Walk(RawSkeleton r) : raw(std::move(r)) {
    skeleton = build_skeleton(raw).value();
    Result<RawClip> built = build_walk_clip(raw);
    EXPECT_TRUE(built) << built.error().message;
    raw_clip = std::move(built).value();
    Result<Clip> c = build_clip(raw_clip, skeleton);
    EXPECT_TRUE(c) << c.error().message;
    clip = std::move(c).value();
    hooves = testing::hoof_points(raw);
  }

  // Model matrices at a frame, on `rest` (the skeleton's own when empty), with locomotion.
  std::vector<glm::mat4> model_at(int frame, std::span<const Transform> rest = {},
                                  const Locomotion* locomotion = nullptr) const {
    std::vector<Transform> pose(48);
    SamplingJob sample;
    sample.clip = &clip;
    sample.time = static_cast<float>(frame) / walk_fps;
    sample.rest = rest.empty() ? skeleton.rest_pose() : rest;
    if (!rest.empty()) sample.reference = skeleton.rest_pose();
    sample.output = pose;
    EXPECT_TRUE(sample.run());
    if (locomotion != nullptr) apply_locomotion(*locomotion, pose);
    std::vector<glm::mat4> model(48);
    EXPECT_TRUE((LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run()));
    return model;
  }

  // Sole centre of each hoof per frame, in model space (root motion included).
  std::vector<std::array<glm::vec3, 4>> soles(std::span<const Transform> rest = {},
                                              const Locomotion* locomotion = nullptr,
                                              glm::vec3 offset = glm::vec3(0.0f)) const {
    std::vector<std::array<glm::vec3, 4>> out;
    for (int f = 0; f < walk_frames; ++f) {
      const std::vector<glm::mat4> model = model_at(f, rest, locomotion);
      std::array<glm::vec3, 4> frame{};
      for (std::size_t h = 0; h < 4; ++h) {
        frame[h] = glm::vec3(model[static_cast<std::size_t>(hooves.joint[h])] *
                             (hooves.sole[h] + glm::vec4(offset, 0.0f)));
      }
      out.push_back(frame);
    }
    return out;
  }
};

std::vector<RawSkeleton> horses() { return {testing::contract_horse_skeleton(), build_horse_skeleton()}; }

constexpr float contact = 0.001f;  // a sole this close to y = 0 is on the ground

TEST(HorseWalk, Has130FramesOn25Bones) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    EXPECT_EQ(walk.raw_clip.name, "walk");
    EXPECT_FLOAT_EQ(walk.raw_clip.duration, 130.0f / 120.0f);  // 130 frames at 120 fps
    ASSERT_EQ(walk.raw_clip.channels.size(), 25u);
    std::set<std::string> animated;
    for (const RawChannel& channel : walk.raw_clip.channels) {
      EXPECT_EQ(channel.times.size(), 131u);
      EXPECT_FLOAT_EQ(channel.times.back(), walk.raw_clip.duration);
      const std::string& name = raw.joints[static_cast<std::size_t>(channel.joint)].name;
      animated.insert(name);
      EXPECT_EQ(channel.target, name == "root" ? ChannelTarget::translation : ChannelTarget::rotation)
          << name;
    }
    EXPECT_EQ(animated, std::set<std::string>(walk_joints.begin(), walk_joints.end()));
  }
}

TEST(HorseWalk, EachHoofTouchesDownOncePerCycleInLateralSequence) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    const auto soles = walk.soles();
    std::array<int, 4> touchdown{};
    for (std::size_t h = 0; h < 4; ++h) {
      int runs = 0;
      float lowest = 1.0f;
      for (int f = 0; f < walk_frames; ++f) {
        const bool down = soles[static_cast<std::size_t>(f)][h].y < contact;
        const bool before =
            soles[static_cast<std::size_t>((f + walk_frames - 1) % walk_frames)][h].y < contact;
        lowest = std::min(lowest, soles[static_cast<std::size_t>(f)][h].y);
        if (down && !before) {
          ++runs;
          touchdown[h] = f;
        }
      }
      EXPECT_EQ(runs, 1) << raw.name << " hoof " << h;
      EXPECT_NEAR(lowest, 0.0f, contact) << raw.name << " hoof " << h;  // reaches, never sinks
    }
    // Left hind, left fore, right hind, right fore, a quarter cycle (32.5 frames) apart.
    for (std::size_t i = 0; i < 4; ++i) {
      const int from = touchdown[lateral_sequence[i]];
      const int to = touchdown[lateral_sequence[(i + 1) % 4]];
      EXPECT_NEAR((to - from + walk_frames) % walk_frames, walk_frames / 4.0f, 1.01f)
          << raw.name << " beat " << i;
    }
  }
}

TEST(HorseWalk, StanceHoovesDoNotSlide) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    const auto soles = walk.soles();
    for (std::size_t h = 0; h < 4; ++h) {
      // The stance run starts at touchdown; the root moves on, so positions are compared in
      // model space with the root motion included, within one cycle (no wrap).
      std::vector<glm::vec3> planted;
      for (int f = 0; f < walk_frames; ++f) {
        if (soles[static_cast<std::size_t>(f)][h].y < contact)
          planted.push_back(soles[static_cast<std::size_t>(f)][h]);
      }
      ASSERT_GT(planted.size(), 60u);
      // Split at the wrap: a stance that straddles frame 0 is one stride apart in z.
      float min_z = 1e9f;
      float max_z = -1e9f;
      const glm::vec3 first = planted.front();
      for (glm::vec3 p : planted) {
        const float z = p.z - (p.z - first.z > 0.5f * root_velocity(walk.clip, 0).z * walk_duration
                                   ? root_velocity(walk.clip, 0).z * walk_duration
                                   : 0.0f);
        min_z = std::min(min_z, z);
        max_z = std::max(max_z, z);
        EXPECT_NEAR(p.x, first.x, 1e-3f);
      }
      EXPECT_LT(max_z - min_z, 0.002f) << raw.name << " hoof " << h;
    }
  }
}

TEST(HorseWalk, HoovesStayAboveTheGroundInSwing) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    // Toe and heel, 7 cm in front of and 5 cm behind the sole centre.
    for (const glm::vec3 offset : {glm::vec3(0, 0, 0.07f), glm::vec3(0, 0, -0.05f)}) {
      for (const auto& frame : walk.soles({}, nullptr, offset)) {
        for (const glm::vec3& p : frame) EXPECT_GT(p.y, -0.003f) << raw.name;
      }
    }
  }
}

TEST(HorseWalk, MovesForwardAndLoops) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    const glm::vec3 v = root_velocity(walk.clip, 0);
    EXPECT_GT(v.z, 0.1f);
    EXPECT_NEAR(v.x, 0.0f, 1e-6f);
    EXPECT_NEAR(v.y, 0.0f, 1e-6f);
    // The last key repeats the first pose (a stride further on for the root).
    for (const RawChannel& channel : walk.raw_clip.channels) {
      const std::size_t width = channel.target == ChannelTarget::rotation ? 4 : 3;
      for (std::size_t c = 0; c < width; ++c) {
        const float first = channel.values[c];
        const float last = channel.values[channel.values.size() - width + c];
        if (channel.target == ChannelTarget::translation && c == 2) {
          EXPECT_NEAR(last - first, v.z * walk_duration, 1e-4f);
        } else {
          EXPECT_NEAR(first, last, 1e-5f);
        }
      }
    }
  }
}

TEST(HorseWalk, NodsTheHeadAndSwaysTheTail) {
  const Walk walk(build_horse_skeleton());
  const auto head = static_cast<std::size_t>(walk.skeleton.find_joint("head"));
  const auto tail = static_cast<std::size_t>(walk.skeleton.find_joint("tail_3"));
  float head_min = 1.0f;
  float head_max = -1.0f;
  float tail_min = 1.0f;
  float tail_max = -1.0f;
  for (int f = 0; f < walk_frames; f += 2) {
    const std::vector<glm::mat4> model = walk.model_at(f);
    // Head pitch: where its forward axis points, up or down. Tail: sideways swing of tail_3's
    // down-the-dock offset.
    const glm::vec3 forward = glm::normalize(glm::vec3(model[head][2]));
    head_min = std::min(head_min, forward.y);
    head_max = std::max(head_max, forward.y);
    const glm::vec3 side = glm::normalize(glm::vec3(model[tail][2]));
    tail_min = std::min(tail_min, side.x);
    tail_max = std::max(tail_max, side.x);
  }
  EXPECT_GT(std::asin(head_max) - std::asin(head_min), glm::radians(6.0f));
  EXPECT_GT(std::asin(tail_max) - std::asin(tail_min), glm::radians(30.0f));
}

// What a rider would measure on the walk, from the clip on a skeleton: stride, speed, each hoof's
// footfalls and contact, the joint angles of the legs in stance and the head's and tail's motion.
struct WalkMeasures {
  float cycle_s = 0.0f;
  float speed_mps = 0.0f;
  float stride_m = 0.0f;
  std::array<float, 4> duty{};            // fl, fr, hl, hr
  std::array<int, 4> touchdown{};         // frame of each hoof's touchdown
  std::array<float, 4> sliding_m{};       // how far the contact point moves over one contact
  std::array<float, 4> clearance_m{};     // the hoof's lowest point at its highest in swing
  float lowest_m = 0.0f;                  // the lowest any hoof point goes, all cycle
  float carpus_min_deg = 180.0f;          // the fore limbs' carpus angle in stance, its least
  float hock_give_deg = 0.0f;             // the hind limbs' hock flexion over stance, its most
  std::array<float, 5> head_harmonics{};  // head pitch: amplitude (deg) of harmonics 0..4
  float tail_lag = 0.0f;                  // how far tail_3's sway trails tail_1's, radians of cycle
  float withers_drop_m = 0.0f;            // the shoulder joints' lowest point below their rest height
};

constexpr float on_ground = 0.002f;

float angle_deg(glm::vec3 a, glm::vec3 at, glm::vec3 b) {
  return glm::degrees(
      std::acos(std::clamp(glm::dot(glm::normalize(a - at), glm::normalize(b - at)), -1.0f, 1.0f)));
}

WalkMeasures measure_walk(const Walk& walk) {
  WalkMeasures m;
  const Skeleton& sk = walk.skeleton;
  m.cycle_s = walk_duration;
  m.speed_mps = root_velocity(walk.clip, sk.find_joint("root")).z;
  m.stride_m = m.speed_mps * walk_duration;
  // The toe and heel of each hoof, in the hoof joint's frame, from the sole centre below it.
  std::array<glm::vec4, 4> toe{};
  std::array<glm::vec4, 4> heel{};
  for (std::size_t h = 0; h < 4; ++h) {
    const float coronet = -walk.hooves.sole[h].y;
    toe[h] = walk.hooves.sole[h] + glm::vec4(0.0f, 0.0f, walk_toe_per_coronet * coronet, 0.0f);
    heel[h] = walk.hooves.sole[h] - glm::vec4(0.0f, 0.0f, 0.5f * walk_toe_per_coronet * coronet, 0.0f);
  }
  const auto j = [&](const char* name) { return static_cast<std::size_t>(sk.find_joint(name)); };
  const std::array<std::array<std::size_t, 3>, 2> knees = {
      {{j("forearm_fl"), j("cannon_fl"), j("pastern_fl")},
       {j("forearm_fr"), j("cannon_fr"), j("pastern_fr")}}};
  const std::array<std::array<std::size_t, 3>, 2> hocks = {
      {{j("tibia_hl"), j("cannon_hl"), j("pastern_hl")}, {j("tibia_hr"), j("cannon_hr"), j("pastern_hr")}}};
  std::vector<std::array<glm::vec3, 4>> low_point(walk_frames);
  std::vector<std::array<bool, 4>> down(walk_frames);
  std::vector<std::array<float, 4>> joint_angle(walk_frames);  // carpus fl, fr, hock hl, hr
  std::vector<float> head_pitch(walk_frames);
  std::vector<float> tail_1(walk_frames);
  std::vector<float> tail_3(walk_frames);
  const float shoulder_rest_y = 0.5f * (testing::bind_joint(walk.raw, "humerus_fl").position.y +
                                        testing::bind_joint(walk.raw, "humerus_fr").position.y);
  for (int f = 0; f < walk_frames; ++f) {
    const std::vector<glm::mat4> model = walk.model_at(f);
    const auto at = [&](std::size_t joint) { return glm::vec3(model[joint][3]); };
    for (std::size_t h = 0; h < 4; ++h) {
      const glm::mat4& hoof = model[static_cast<std::size_t>(walk.hooves.joint[h])];
      const glm::vec3 t(hoof * toe[h]);
      const glm::vec3 e(hoof * heel[h]);
      // The contact point is the toe while it is down (the hoof turns about it at breakover).
      low_point[static_cast<std::size_t>(f)][h] = t.y < on_ground || t.y <= e.y ? t : e;
      down[static_cast<std::size_t>(f)][h] = std::min(t.y, e.y) < on_ground;
      m.lowest_m = std::min({m.lowest_m, t.y, e.y});
    }
    for (std::size_t l = 0; l < 2; ++l) {
      joint_angle[static_cast<std::size_t>(f)][l] =
          angle_deg(at(knees[l][0]), at(knees[l][1]), at(knees[l][2]));
      joint_angle[static_cast<std::size_t>(f)][2 + l] =
          angle_deg(at(hocks[l][0]), at(hocks[l][1]), at(hocks[l][2]));
    }
    const glm::vec3 forward = glm::normalize(glm::vec3(model[j("head")][2]));
    head_pitch[static_cast<std::size_t>(f)] = glm::degrees(std::asin(forward.y));
    tail_1[static_cast<std::size_t>(f)] = glm::normalize(glm::vec3(model[j("tail_1")][2])).x;
    tail_3[static_cast<std::size_t>(f)] = glm::normalize(glm::vec3(model[j("tail_3")][2])).x;
    m.withers_drop_m =
        std::max(m.withers_drop_m, shoulder_rest_y - 0.5f * (at(j("humerus_fl")).y + at(j("humerus_fr")).y));
  }
  for (std::size_t h = 0; h < 4; ++h) {
    int contact_frames = 0;
    for (int f = 0; f < walk_frames; ++f) {
      const bool now = down[static_cast<std::size_t>(f)][h];
      const bool before = down[static_cast<std::size_t>((f + walk_frames - 1) % walk_frames)][h];
      contact_frames += now ? 1 : 0;
      if (now && !before) m.touchdown[h] = f;
    }
    m.duty[h] = static_cast<float>(contact_frames) / static_cast<float>(walk_frames);
    // Over one contact from its touchdown: the contact point's travel (one stride is added to
    // frames past the loop, where the root has moved on by a stride), and in swing the height.
    float lo = 1e9f;
    float hi = -1e9f;
    float swing_high = 0.0f;
    for (int i = 0; i < walk_frames; ++i) {
      const int f = (m.touchdown[h] + i) % walk_frames;
      const glm::vec3 p = low_point[static_cast<std::size_t>(f)][h];
      if (i < contact_frames) {
        const float z = p.z + (f < m.touchdown[h] ? m.stride_m : 0.0f);
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      } else {
        swing_high = std::max(swing_high, p.y);
      }
    }
    m.sliding_m[h] = hi - lo;
    m.clearance_m[h] = swing_high;
  }
  for (std::size_t l = 0; l < 4; ++l) {
    float least = 360.0f;
    float most = 0.0f;
    for (int f = 0; f < walk_frames; ++f) {
      if (!down[static_cast<std::size_t>(f)][l]) continue;
      least = std::min(least, joint_angle[static_cast<std::size_t>(f)][l]);
      most = std::max(most, joint_angle[static_cast<std::size_t>(f)][l]);
    }
    if (l < 2) {
      m.carpus_min_deg = std::min(m.carpus_min_deg, least);
    } else {
      m.hock_give_deg = std::max(m.hock_give_deg, most - least);
    }
  }
  // Harmonics of the head's pitch over the cycle, and the phase of each tail joint's sway.
  auto harmonic = [](const std::vector<float>& x, int k) {
    std::complex<float> sum(0.0f);
    for (std::size_t f = 0; f < x.size(); ++f) {
      sum += x[f] * std::polar(1.0f, -2.0f * std::numbers::pi_v<float> * static_cast<float>(k) *
                                         static_cast<float>(f) / static_cast<float>(x.size()));
    }
    return sum / static_cast<float>(x.size());
  };
  for (int k = 0; k < 5; ++k)
    m.head_harmonics[static_cast<std::size_t>(k)] =
        (k == 0 ? 1.0f : 2.0f) * std::abs(harmonic(head_pitch, k));
  const float lag = std::arg(harmonic(tail_1, 1)) - std::arg(harmonic(tail_3, 1));
  m.tail_lag = std::remainder(lag, 2.0f * std::numbers::pi_v<float>);
  return m;
}

// The figures for a real horse at the walk, measured on the built-in horse's clip.
TEST(HorseWalk, WalksLikeARealHorse) {
  const Walk walk(build_horse_skeleton());
  const WalkMeasures m = measure_walk(walk);
  EXPECT_GE(m.cycle_s, 1.0f);
  EXPECT_LE(m.cycle_s, 1.3f);
  EXPECT_GE(m.stride_m, 1.5f);
  EXPECT_GE(m.speed_mps, 1.4f);
  const std::array<const char*, 4> hoof = {"fl", "fr", "hl", "hr"};
  for (std::size_t h = 0; h < 4; ++h) {
    EXPECT_GE(m.duty[h], 0.55f) << hoof[h];
    EXPECT_LE(m.duty[h], 0.70f) << hoof[h];
    EXPECT_LT(m.sliding_m[h], 0.02f) << hoof[h];
    EXPECT_GT(m.clearance_m[h], 0.05f) << hoof[h];  // lifts clear of the ground in swing
  }
  EXPECT_GT(m.lowest_m, -0.003f);  // and never sinks into it
  // Lateral sequence LH → LF → RH → RF, each a quarter stride after the one before.
  for (std::size_t i = 0; i < 4; ++i) {
    const int from = m.touchdown[lateral_sequence[i]];
    const int to = m.touchdown[lateral_sequence[(i + 1) % 4]];
    const float offset = static_cast<float>((to - from + walk_frames) % walk_frames) / walk_frames;
    EXPECT_NEAR(offset, 0.25f, 0.03f) << "beat " << i;
  }
  EXPECT_GE(m.carpus_min_deg, 170.0f);  // the fore limb straight while it carries weight
  EXPECT_GT(m.hock_give_deg, 2.0f);     // the hind limb's small flexion under weight
  EXPECT_LT(m.hock_give_deg, 20.0f);
  // The head nods twice a stride: the second harmonic of its pitch leads, by a clear margin.
  EXPECT_GT(m.head_harmonics[2], 3.0f);
  for (const std::size_t k : {1u, 3u, 4u}) EXPECT_GT(m.head_harmonics[2], 3.0f * m.head_harmonics[k]) << k;
  // The tail follows: the sway travels down the dock, tail_3 after tail_1.
  EXPECT_GT(m.tail_lag, 0.3f);
  std::printf("cycle %.3f s, stride %.3f m, speed %.3f m/s, withers drop %.3f m\n", m.cycle_s, m.stride_m,
              m.speed_mps, m.withers_drop_m);
  for (std::size_t h = 0; h < 4; ++h) {
    std::printf("%s: duty %.3f, touchdown frame %d, sliding %.4f m, swing clearance %.3f m\n", hoof[h],
                m.duty[h], m.touchdown[h], m.sliding_m[h], m.clearance_m[h]);
  }
  std::printf(
      "carpus in stance >= %.1f deg, hock gives %.1f deg, head nod harmonics %.2f %.2f %.2f %.2f deg, "
      "tail lag %.2f rad\n",
      m.carpus_min_deg, m.hock_give_deg, m.head_harmonics[1], m.head_harmonics[2], m.head_harmonics[3],
      m.head_harmonics[4], m.tail_lag);
}

// A vertex of `mesh` skinned by the joints' model matrices (linear blend).
glm::vec3 skinned(const Primitive& mesh, std::size_t v, std::span<const glm::mat4> model,
                  std::span<const glm::mat4> inverse_bind) {
  glm::vec3 p(0.0f);
  for (int i = 0; i < 4; ++i) {
    const auto j = static_cast<std::size_t>(mesh.joints[v][static_cast<std::size_t>(i)]);
    p += mesh.weights[v][i] * glm::vec3(model[j] * inverse_bind[j] * glm::vec4(mesh.positions[v], 1.0f));
  }
  return p;
}

// No candy-wrapping at the legs' joints: near each joint the leg's skin keeps its spread about
// the joint (the mean distance of the vertices there from it) over the whole cycle, within 15 %
// of the bind pose's, the way a flexed joint of real flesh keeps its volume. The barrel's own
// skin by the elbow is not the leg's: the humerus carries it half-way as a sheet over the upper
// arm (it stretches to 1.6 times its spread about the elbow when the fore limb reaches forward,
// and reads smooth; bound to the trunk alone it creased behind the forearm).
TEST(HorseWalk, TheSkinKeepsItsVolumeAtTheLegJointsOverTheCycle) {
  const HorseBody body = build_horse_body();
  const Walk walk(body.skeleton);
  const Primitive& mesh = body.mesh;
  std::vector<glm::mat4> inverse_bind;
  for (const RawJoint& joint : body.skeleton.joints) inverse_bind.push_back(joint.inverse_bind);
  for (const char* name : {"forearm_fl", "cannon_fl", "pastern_fl", "forearm_fr", "cannon_fr", "pastern_fr",
                           "tibia_hl", "cannon_hl", "pastern_hl", "tibia_hr", "cannon_hr", "pastern_hr"}) {
    const int joint = walk.skeleton.find_joint(name);
    const int parent = walk.skeleton.parents()[static_cast<std::size_t>(joint)];
    const glm::vec3 centre(glm::inverse(inverse_bind[static_cast<std::size_t>(joint)])[3]);
    std::vector<std::size_t> near;  // vertices of the two bones about the joint, close to it
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const int strongest = mesh.joints[v][0];
      const HorsePart part = body.vertex_part[v];
      const bool leg =
          part == HorsePart::leg_upper || part == HorsePart::leg_lower || part == HorsePart::hoof;
      if (leg && (strongest == joint || strongest == parent) &&
          glm::length(mesh.positions[v] - centre) < 0.08f) {
        near.push_back(v);
      }
    }
    ASSERT_GT(near.size(), 20u) << name;
    float rest = 0.0f;
    for (const std::size_t v : near) rest += glm::length(mesh.positions[v] - centre);
    rest /= static_cast<float>(near.size());
    float least = 1e9f;
    float most = 0.0f;
    for (int f = 0; f < walk_frames; f += 2) {
      const std::vector<glm::mat4> model = walk.model_at(f);
      const glm::vec3 posed_centre(model[static_cast<std::size_t>(joint)][3]);
      float spread = 0.0f;
      for (const std::size_t v : near) {
        const glm::vec3 p = skinned(mesh, v, model, inverse_bind);
        spread += glm::length(p - posed_centre);
      }
      spread /= static_cast<float>(near.size());
      least = std::min(least, spread / rest);
      most = std::max(most, spread / rest);
    }
    EXPECT_GT(least, 0.85f) << name;
    EXPECT_LT(most, 1.15f) << name;
    std::printf("%s: skin spread %.3f..%.3f of rest over the cycle (%zu vertices)\n", name, least, most,
                near.size());
  }
}

// The skinned mesh stands on the ground through the whole cycle: no hoof digs in as it turns
// about its toe at breakover (the walk's toe and the mesh's agree) or lands.
TEST(HorseWalk, TheSkinnedHorseNeverSinksIntoTheGround) {
  const HorseBody body = build_horse_body();
  const Walk walk(body.skeleton);
  std::vector<glm::mat4> inverse_bind;
  for (const RawJoint& joint : body.skeleton.joints) inverse_bind.push_back(joint.inverse_bind);
  float lowest = 1e9f;
  for (int f = 0; f < walk_frames; ++f) {
    const std::vector<glm::mat4> model = walk.model_at(f);
    for (std::size_t v = 0; v < body.mesh.positions.size(); ++v) {
      lowest = std::min(lowest, skinned(body.mesh, v, model, inverse_bind).y);
    }
  }
  EXPECT_GT(lowest, -0.001f);
}

void expect_grounded(const Walk& walk, const SkeletonModifier& modifier, const std::string& label) {
  const std::vector<Transform> shape = modifier.apply(walk.skeleton).value();
  const Result<Locomotion> locomotion = compute_locomotion(walk.skeleton, shape);
  ASSERT_TRUE(locomotion) << locomotion.error().message;
  const auto original = walk.soles();
  const auto modified = walk.soles(shape, &*locomotion);
  for (int f = 0; f < walk_frames; ++f) {
    for (std::size_t h = 0; h < 4; ++h) {
      const float y = modified[static_cast<std::size_t>(f)][h].y;
      EXPECT_GT(y, -0.01f) << label << " frame " << f << " hoof " << h;
      if (original[static_cast<std::size_t>(f)][h].y < contact) {
        EXPECT_NEAR(y, 0.0f, 0.01f) << label << " frame " << f << " hoof " << h;
      }
    }
  }
}

TEST(HorseWalk, ModifiedSkeletonsKeepTheirHoovesOnTheGround) {
  for (const RawSkeleton& raw : horses()) {
    const Walk walk(raw);
    for (const float height : {0.9f, 1.1f}) {
      SkeletonModifier tall;
      for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
        tall.scale_bone(bone, glm::vec3(height), true);
      }
      expect_grounded(walk, tall, raw.name + " height " + std::to_string(height));
    }
    // The parade's three modifiers together: taller, heavier (belly, neck, legs), longer tail.
    // Legs thicken sideways only: a scale along x commutes with the walk's rotations about x,
    // so the joints below keep their shape through the whole cycle, not only at rest.
    SkeletonModifier height;
    SkeletonModifier weight;
    SkeletonModifier tail;
    for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
      height.scale_bone(bone, glm::vec3(1.08f), true);
      weight.scale_bone(bone, {1.15f, 1.0f, 1.0f}, false);
    }
    weight.scale_bone("belly", glm::vec3(1.2f), true).scale_bone("neck_1", {1.15f, 1.0f, 1.0f}, false);
    tail.scale_bone("tail_1", {1.0f, 1.0f, 1.2f}, false).scale_bone("tail_2", {1.0f, 1.0f, 1.2f}, false);
    SkeletonModifier all;
    for (const SkeletonModifier* m : {&height, &weight, &tail}) {
      for (const BoneOperation& op : m->operations()) {
        if (op.op == BoneOp::scale) all.scale_bone(op.bone, op.value, op.scale_children);
      }
    }
    expect_grounded(walk, all, raw.name + " parade");
    // Uneven legs: the body pitches and the hooves still land.
    SkeletonModifier uneven;
    for (const char* bone : {"humerus_fl", "humerus_fr"}) uneven.scale_bone(bone, glm::vec3(1.06f), true);
    for (const char* bone : {"femur_hl", "femur_hr"}) uneven.scale_bone(bone, glm::vec3(0.96f), true);
    expect_grounded(walk, uneven, raw.name + " uneven");
  }
}

TEST(HorseWalk, RejectsSkeletonsOffTheContract) {
  RawSkeleton raw = testing::contract_horse_skeleton();
  raw.joints[4].name = "lumbar";  // fine: spine_3 is not animated
  EXPECT_TRUE(build_walk_clip(raw));
  raw.joints[10].name = "skull";
  const Result<RawClip> missing = build_walk_clip(raw);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no joint 'head'"), std::string::npos) << missing.error().message;
  EXPECT_NE(missing.error().message.find("skeleton 'contract_horse'"), std::string::npos);
  raw = testing::contract_horse_skeleton();
  raw.joints[20].rest.rotation = glm::angleAxis(0.3f, glm::vec3(1, 0, 0));
  EXPECT_FALSE(build_walk_clip(raw));
  raw = testing::contract_horse_skeleton();
  raw.joints[22].parent = 19;  // pastern hung from the humerus
  EXPECT_FALSE(build_walk_clip(raw));
}

}  // namespace
}  // namespace herd::anim
