// The built-in horse's mesh: size, shape, normals, closure, symmetry, part labels, skin weights
// and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "contract_skeleton.hpp"
#include "herd/anim/horse.hpp"

namespace herd::anim {
namespace {

const HorseBody& horse() {
  static const HorseBody body = build_horse_body();
  return body;
}

std::array<std::int64_t, 3> quantise(glm::vec3 p) {
  return {std::llround(p.x * 1e5), std::llround(p.y * 1e5), std::llround(p.z * 1e5)};
}

TEST(HorseMesh, HasConsistentAttributesAndEnoughTriangles) {
  const Primitive& m = horse().mesh;
  const std::size_t n = m.positions.size();
  EXPECT_EQ(m.normals.size(), n);
  EXPECT_EQ(m.uvs.size(), n);
  EXPECT_EQ(m.joints.size(), n);
  EXPECT_EQ(m.weights.size(), n);
  EXPECT_EQ(horse().vertex_part.size(), n);
  EXPECT_EQ(horse().hair_direction_uv.size(), n);
  ASSERT_EQ(m.indices.size() % 3, 0u);
  EXPECT_GE(m.indices.size() / 3, 5000u);
  EXPECT_LT(n, 65536u) << "indices should stay small enough for any viewer";
  for (const std::uint32_t i : m.indices) ASSERT_LT(i, n);
  EXPECT_EQ(m.material, 0);
}

TEST(HorseMesh, HasAHorsesSize) {
  const HorseBody& h = horse();
  const Primitive& m = h.mesh;
  float withers = 0.0f;
  float min_y = 1e9f;
  float nose = -1e9f;
  float buttock = 1e9f;
  float half_width = 0.0f;
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3 p = m.positions[v];
    const HorsePart part = h.vertex_part[v];
    min_y = std::min(min_y, p.y);
    if (part == HorsePart::body && p.z > 0.2f && p.z < 0.65f) withers = std::max(withers, p.y);
    if (part == HorsePart::muzzle) nose = std::max(nose, p.z);
    if (part == HorsePart::body) buttock = std::min(buttock, p.z);
    if (part == HorsePart::body) half_width = std::max(half_width, std::abs(p.x));
  }
  EXPECT_NEAR(withers, 1.6f, 0.05f);
  EXPECT_NEAR(h.landmarks.withers_height, withers, 1e-6f);
  EXPECT_FLOAT_EQ(min_y, 0.0f) << "soles stand on the ground";
  EXPECT_NEAR(nose - buttock, 2.45f, 0.15f) << "nose to buttock";
  EXPECT_NEAR(2.0f * half_width, 0.6f, 0.1f) << "barrel width";
}

// Conformation, by the figures judges and anatomy texts give for a riding horse: withers a
// little above the croup; the body as deep at the girth as the leg below it is long; a head of
// about 0.6 m (a little over a third of the height); the fore cannon plumb under the forearm
// and the hind cannon plumb under the point of the hock; pasterns at 50-55 degrees in front and
// 53-58 behind; a hoof about as wide as it is long.
TEST(HorseMesh, HasARidingHorsesConformation) {
  const HorseBody& h = horse();
  const Primitive& m = h.mesh;
  float croup = 0.0f;
  float girth = 1e9f;  // the chest floor just behind the elbows
  float poll = 0.0f;
  glm::vec2 muzzle{0.0f, -1e9f};  // (y, z) of the muzzle's front
  glm::vec2 nape{0.0f, 0.0f};
  std::array<float, 2> hoof_x{1e9f, -1e9f};
  std::array<float, 2> hoof_z{1e9f, -1e9f};
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3 p = m.positions[v];
    const HorsePart part = h.vertex_part[v];
    if (part == HorsePart::body && p.z > -0.75f && p.z < -0.45f) croup = std::max(croup, p.y);
    if ((part == HorsePart::body || part == HorsePart::belly) && p.z > 0.15f && p.z < 0.4f) {
      girth = std::min(girth, p.y);
    }
    if (part == HorsePart::muzzle && p.z > muzzle.y) muzzle = {p.y, p.z};
    if (part == HorsePart::head && p.y > poll) {
      poll = p.y;
      nape = {p.y, p.z};
    }
    // The near fore hoof's sole.
    if (part == HorsePart::hoof && p.y < 0.002f && p.x > 0.0f && p.z > 0.0f) {
      hoof_x = {std::min(hoof_x[0], p.x), std::max(hoof_x[1], p.x)};
      hoof_z = {std::min(hoof_z[0], p.z), std::max(hoof_z[1], p.z)};
    }
  }
  const float withers = h.landmarks.withers_height;
  EXPECT_GT(withers - croup, 0.005f) << "withers above the croup";
  EXPECT_LT(withers - croup, 0.05f);
  const float depth = withers - girth;
  EXPECT_NEAR(depth / girth, 1.0f, 0.15f)
      << "depth of the body " << depth << " m, leg below it " << girth << " m";
  const float head = glm::length(muzzle - nape);
  EXPECT_GT(head, 0.55f);
  EXPECT_LT(head, 0.72f);
  const RawSkeleton skeleton = build_horse_skeleton();
  const auto at = [&](const char* name) { return testing::bind_joint(skeleton, name).position; };
  // Degrees from vertical of the segment a → b, seen from the side.
  const auto from_vertical = [](glm::vec3 a, glm::vec3 b) {
    return glm::degrees(std::atan2(std::abs(b.z - a.z), std::abs(b.y - a.y)));
  };
  EXPECT_LT(from_vertical(at("forearm_fl"), at("cannon_fl")), 3.0f) << "forearm";
  EXPECT_LT(from_vertical(at("cannon_fl"), at("pastern_fl")), 3.0f) << "fore cannon";
  EXPECT_LT(from_vertical(at("cannon_hl"), at("pastern_hl")), 3.0f) << "hind cannon";
  const float fore_pastern = 90.0f - from_vertical(at("pastern_fl"), at("hoof_fl"));
  const float hind_pastern = 90.0f - from_vertical(at("pastern_hl"), at("hoof_hl"));
  EXPECT_GE(fore_pastern, 50.0f);
  EXPECT_LE(fore_pastern, 55.5f);
  EXPECT_GE(hind_pastern, 53.0f);
  EXPECT_LE(hind_pastern, 58.0f);
  const float hoof_width = hoof_x[1] - hoof_x[0];
  const float hoof_length = hoof_z[1] - hoof_z[0];
  EXPECT_NEAR(hoof_width / hoof_length, 1.0f, 0.15f);
  EXPECT_GT(hoof_width, 0.10f);
  EXPECT_LT(hoof_width, 0.15f);
  std::printf(
      "withers %.3f m, croup %.3f m, body depth %.3f m over a %.3f m leg, head %.3f m, pasterns %.1f/%.1f "
      "deg, "
      "hoof %.3f x %.3f m\n",
      withers, croup, depth, girth, head, fore_pastern, hind_pastern, hoof_width, hoof_length);
}

TEST(HorseMesh, EveryHoofStandsOnTheGround) {
  const HorseBody& h = horse();
  // Lowest hoof point per quadrant (front/hind by z, left/right by x).
  std::map<std::pair<bool, bool>, float> lowest;
  for (std::size_t v = 0; v < h.mesh.positions.size(); ++v) {
    if (h.vertex_part[v] != HorsePart::hoof) continue;
    const glm::vec3 p = h.mesh.positions[v];
    EXPECT_LT(p.y, 0.13f);
    const auto key = std::make_pair(p.z > 0.0f, p.x > 0.0f);
    lowest.try_emplace(key, 1e9f);
    lowest[key] = std::min(lowest[key], p.y);
  }
  ASSERT_EQ(lowest.size(), 4u);
  for (const auto& [quadrant, y] : lowest) EXPECT_FLOAT_EQ(y, 0.0f);
}

TEST(HorseMesh, NormalsAreUnitAndPointOutward) {
  const Primitive& m = horse().mesh;
  for (const glm::vec3 n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
  double volume = 0.0;
  std::size_t disagree = 0;
  const std::size_t triangles = m.indices.size() / 3;
  for (std::size_t t = 0; t < triangles; ++t) {
    const glm::vec3 a = m.positions[m.indices[3 * t]];
    const glm::vec3 b = m.positions[m.indices[3 * t + 1]];
    const glm::vec3 c = m.positions[m.indices[3 * t + 2]];
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    const glm::vec3 face = glm::cross(b - a, c - a);
    const glm::vec3 smooth =
        m.normals[m.indices[3 * t]] + m.normals[m.indices[3 * t + 1]] + m.normals[m.indices[3 * t + 2]];
    if (glm::dot(face, smooth) <= 0.0f) ++disagree;
  }
  EXPECT_GT(volume, 0.2) << "counter-clockwise seen from outside encloses positive volume";
  EXPECT_LT(volume, 1.0) << "a 500 kg horse is about half a cubic metre";
  EXPECT_EQ(disagree, 0u) << "triangles whose winding disagrees with their smooth normals";
}

TEST(HorseMesh, EveryPartIsClosed) {
  // Weld seam duplicates by position: then every edge of a closed surface has two triangles.
  const Primitive& m = horse().mesh;
  std::map<std::array<std::int64_t, 3>, std::uint32_t> weld;
  std::vector<std::uint32_t> id(m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    id[v] = weld.try_emplace(quantise(m.positions[v]), static_cast<std::uint32_t>(weld.size())).first->second;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;  // directed edge → count
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = id[m.indices[t + e]];
      const std::uint32_t b = id[m.indices[t + (e + 1) % 3]];
      ASSERT_NE(a, b) << "degenerate triangle " << t / 3;
      ++edges[{a, b}];
    }
  }
  std::size_t open = 0;
  for (const auto& [edge, count] : edges) {
    const auto back = edges.find({edge.second, edge.first});
    if (count != 1 || back == edges.end() || back->second != 1) ++open;
  }
  EXPECT_EQ(open, 0u) << "edges without exactly one opposite edge";
}

TEST(HorseMesh, IsMirrorSymmetric) {
  // Every vertex has a mirror image across x = 0 within 20 µm (float rounding differs by side).
  const Primitive& m = horse().mesh;
  auto cell = [](glm::vec3 p) {
    return std::array<std::int64_t, 3>{std::llround(p.x * 1e4), std::llround(p.y * 1e4),
                                       std::llround(p.z * 1e4)};
  };
  std::map<std::array<std::int64_t, 3>, std::vector<glm::vec3>> grid;
  for (const glm::vec3 p : m.positions) grid[cell(p)].push_back(p);
  std::size_t missing = 0;
  for (const glm::vec3 p : m.positions) {
    const glm::vec3 q(-p.x, p.y, p.z);
    const auto c = cell(q);
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (const glm::vec3 r : it->second) found = found || glm::length(r - q) < 2e-5f;
        }
    if (!found) ++missing;
  }
  EXPECT_EQ(missing, 0u);
}

TEST(HorseMesh, LabelsEveryPartWhereItBelongs) {
  const HorseBody& h = horse();
  std::array<std::size_t, horse_part_count> count{};
  std::array<glm::vec3, horse_part_count> sum{};
  for (std::size_t v = 0; v < h.vertex_part.size(); ++v) {
    const auto part = static_cast<std::size_t>(h.vertex_part[v]);
    ASSERT_LT(part, count.size());
    ++count[part];
    sum[part] += h.mesh.positions[v];
  }
  for (int p = 0; p < horse_part_count; ++p)
    EXPECT_GT(count[static_cast<std::size_t>(p)], 0u) << horse_part_name(static_cast<HorsePart>(p));
  auto mean = [&](HorsePart p) {
    return sum[static_cast<std::size_t>(p)] / float(count[static_cast<std::size_t>(p)]);
  };
  EXPECT_GT(mean(HorsePart::muzzle).z, mean(HorsePart::eye).z);
  EXPECT_GT(mean(HorsePart::ear).y, mean(HorsePart::head).y);
  EXPECT_LT(mean(HorsePart::belly).y, mean(HorsePart::body).y);
  EXPECT_LT(mean(HorsePart::tail).z, -0.8f);
  EXPECT_LT(mean(HorsePart::leg_lower).y, mean(HorsePart::leg_upper).y);
  EXPECT_LT(mean(HorsePart::hoof).y, 0.1f);
  EXPECT_GT(mean(HorsePart::mane).y, mean(HorsePart::neck).y);
  EXPECT_EQ(horse_part_name(HorsePart::leg_lower), "leg_lower");
}

TEST(HorseMesh, LandmarksLieOnTheHead) {
  const HorseBody& h = horse();
  const HorseLandmarks& l = h.landmarks;
  auto nearest = [&](glm::vec3 q) {
    float best = 1e9f;
    for (const glm::vec3 p : h.mesh.positions) best = std::min(best, glm::length(p - q));
    return best;
  };
  for (const glm::vec3 q : {l.eye_left, l.eye_right, l.nostril_left, l.nostril_right, l.forehead})
    EXPECT_LT(nearest(q), 0.03f);
  EXPECT_GT(l.eye_left.x, 0.05f);
  EXPECT_FLOAT_EQ(l.eye_right.x, -l.eye_left.x);
  EXPECT_GT(l.nostril_left.z, l.eye_left.z + 0.15f);
  EXPECT_GT(l.eye_left.y, 1.5f);
}

TEST(HorseMesh, HairDirectionsAreUnitAndRunDownTheLegs) {
  const HorseBody& h = horse();
  for (const glm::vec2 d : h.hair_direction_uv) ASSERT_NEAR(glm::length(d), 1.0f, 1e-4f);
  // On a leg the hair runs down: following the UV direction a little must lower the point.
  const Primitive& m = h.mesh;
  std::size_t down = 0;
  std::size_t total = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t a = m.indices[t];
    if (h.vertex_part[a] != HorsePart::leg_lower) continue;
    const std::uint32_t b = m.indices[t + 1];
    const std::uint32_t c = m.indices[t + 2];
    // Solve the UV step for the model-space step of the hair direction in this triangle.
    const glm::vec2 e1 = m.uvs[b] - m.uvs[a];
    const glm::vec2 e2 = m.uvs[c] - m.uvs[a];
    const float det = e1.x * e2.y - e1.y * e2.x;
    if (std::abs(det) < 1e-12f) continue;
    const glm::vec2 d = h.hair_direction_uv[a];
    const float s = (d.x * e2.y - d.y * e2.x) / det;
    const float r = (e1.x * d.y - e1.y * d.x) / det;
    const glm::vec3 step = s * (m.positions[b] - m.positions[a]) + r * (m.positions[c] - m.positions[a]);
    ++total;
    if (step.y < 0.0f) ++down;
  }
  ASSERT_GT(total, 100u);
  EXPECT_GT(static_cast<double>(down) / static_cast<double>(total), 0.95);
}

// ---- Skin weights ---------------------------------------------------------------------------

enum class Limb { none, fl, fr, hl, hr };

Limb limb_of(int joint) {
  if (joint >= 18 && joint <= 23) return Limb::fl;
  if (joint >= 24 && joint <= 29) return Limb::fr;
  if (joint >= 30 && joint <= 34) return Limb::hl;
  if (joint >= 35 && joint <= 39) return Limb::hr;
  return Limb::none;
}

// +1 for left-side joints, -1 for right-side joints, 0 on the midline.
int side_of(int joint) {
  const Limb limb = limb_of(joint);
  if (limb == Limb::fl || limb == Limb::hl || joint == 13) return 1;
  if (limb == Limb::fr || limb == Limb::hr || joint == 14) return -1;
  return 0;
}

TEST(HorseWeights, AtMostFourPerVertexSummingToOne) {
  const Primitive& m = horse().mesh;
  for (std::size_t v = 0; v < m.weights.size(); ++v) {
    float sum = 0.0f;
    std::set<int> used;
    for (int k = 0; k < 4; ++k) {
      const float w = m.weights[v][k];
      ASSERT_GE(w, 0.0f) << "vertex " << v;
      sum += w;
      ASSERT_LT(m.joints[v][k], 48) << "vertex " << v;
      if (w > 0.0f) {
        EXPECT_TRUE(used.insert(m.joints[v][k]).second) << "joint repeated at vertex " << v;
      }
    }
    ASSERT_NEAR(sum, 1.0f, 1e-6f) << "vertex " << v;
  }
}

TEST(HorseWeights, NoVertexFollowsABoneAcrossTheBody) {
  const HorseBody& h = horse();
  const Primitive& m = h.mesh;
  for (std::size_t v = 0; v < m.weights.size(); ++v) {
    std::set<Limb> limbs;
    const glm::vec3 p = m.positions[v];
    for (int k = 0; k < 4; ++k) {
      if (m.weights[v][k] <= 0.0f) continue;
      const int j = m.joints[v][k];
      if (limb_of(j) != Limb::none) limbs.insert(limb_of(j));
      // A vertex left of the midline never follows a right-side bone, and the other way round.
      if (side_of(j) != 0) {
        ASSERT_GT(static_cast<float>(side_of(j)) * p.x, 0.0f) << "vertex " << v << " joint " << j;
      }
      if (limb_of(j) == Limb::fl || limb_of(j) == Limb::fr) {
        ASSERT_GT(p.z, 0.0f) << "front leg bone behind the girth";
      }
      if (limb_of(j) == Limb::hl || limb_of(j) == Limb::hr) {
        ASSERT_LT(p.z, 0.0f) << "hind leg bone ahead of the girth";
      }
    }
    ASSERT_LE(limbs.size(), 1u) << "vertex " << v << " follows two legs";
    // Leg and hoof vertices follow their own leg.
    const HorsePart part = h.vertex_part[v];
    if (part == HorsePart::hoof || part == HorsePart::leg_lower) {
      ASSERT_EQ(limbs.size(), 1u) << "vertex " << v;
      const Limb expected =
          p.z > 0.0f ? (p.x > 0.0f ? Limb::fl : Limb::fr) : (p.x > 0.0f ? Limb::hl : Limb::hr);
      ASSERT_EQ(*limbs.begin(), expected) << "vertex " << v;
    }
  }
}

TEST(HorseWeights, ChangeSmoothlyAlongEveryEdge) {
  const Primitive& m = horse().mesh;
  auto dense = [&](std::uint32_t v) {
    std::array<float, 48> w{};
    for (int k = 0; k < 4; ++k) w[m.joints[v][k]] += m.weights[v][k];
    return w;
  };
  float worst = 0.0f;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const auto a = dense(m.indices[t + e]);
      const auto b = dense(m.indices[t + (e + 1) % 3]);
      for (std::size_t j = 0; j < a.size(); ++j) worst = std::max(worst, std::abs(a[j] - b[j]));
    }
  }
  EXPECT_LT(worst, 0.5f) << "largest change of one bone's weight along an edge";
}

TEST(HorseWeights, BellyAndTailBonesDriveTheirRegions) {
  const HorseBody& h = horse();
  float belly = 0.0f;
  float tail_tip = 0.0f;
  for (std::size_t v = 0; v < h.mesh.positions.size(); ++v) {
    for (int k = 0; k < 4; ++k) {
      if (h.vertex_part[v] == HorsePart::belly && h.mesh.joints[v][k] == 6)
        belly = std::max(belly, h.mesh.weights[v][k]);
      if (h.vertex_part[v] == HorsePart::tail && h.mesh.joints[v][k] == 47)
        tail_tip = std::max(tail_tip, h.mesh.weights[v][k]);
    }
  }
  EXPECT_GT(belly, 0.5f);
  EXPECT_GT(tail_tip, 0.5f);
}

TEST(HorseBody, IsDeterministic) {
  const HorseBody a = build_horse_body();
  const HorseBody b = build_horse_body();
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  EXPECT_TRUE(same(a.mesh.positions, b.mesh.positions));
  EXPECT_TRUE(same(a.mesh.normals, b.mesh.normals));
  EXPECT_TRUE(same(a.mesh.uvs, b.mesh.uvs));
  EXPECT_TRUE(same(a.mesh.joints, b.mesh.joints));
  EXPECT_TRUE(same(a.mesh.weights, b.mesh.weights));
  EXPECT_TRUE(same(a.mesh.indices, b.mesh.indices));
  EXPECT_TRUE(same(a.vertex_part, b.vertex_part));
  EXPECT_TRUE(same(a.hair_direction_uv, b.hair_direction_uv));
}

}  // namespace
}  // namespace herd::anim
