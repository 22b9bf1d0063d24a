#include "herd/anim/gait.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"

namespace herd::anim {

namespace {

// Leaves within this fraction of the model's height of the lowest leaf are feet.
constexpr float foot_reach = 0.25f;
// A foot is low within this fraction of its own vertical range of its lowest point ...
constexpr float low_fraction = 0.3f;
// ... or within this fraction of the model's height, for a foot that hardly lifts.
constexpr float low_floor = 0.005f;
// ... and slow while its ground speed is under this fraction of the body's speed.
constexpr float slow_fraction = 0.5f;
// A cycle displacement under this fraction of the model's length is no root motion.
constexpr float motion_fraction = 0.01f;
// Contacts shorter than this fraction of the cycle are dropped.
constexpr float shortest_run = 1.0f / 50.0f;

glm::vec2 horizontal(glm::vec3 v) { return {v.x, v.z}; }

void extend(Bounds& bounds, bool& empty, glm::vec3 p) {
  if (empty) {
    bounds = {p, p};
    empty = false;
  } else {
    bounds.min = glm::min(bounds.min, p);
    bounds.max = glm::max(bounds.max, p);
  }
}

std::vector<glm::mat4> model_matrices(std::span<const int> parents, std::span<const Transform> pose) {
  std::vector<glm::mat4> model(pose.size());
  LocalToModelJob job;
  job.parents = parents;
  job.local = pose;
  job.output = model;
  job.run();
  return model;
}

glm::vec3 snap_axis(glm::vec2 direction) {
  if (std::abs(direction.x) > std::abs(direction.y)) return {direction.x > 0.0f ? 1.0f : -1.0f, 0.0f, 0.0f};
  return {0.0f, 0.0f, direction.y >= 0.0f ? 1.0f : -1.0f};
}

// The circular runs of true samples of `mask`, as [first, last] sample indices (last < first
// when a run wraps), in order of first; one run [0, n − 1] when every sample is true.
std::vector<std::pair<int, int>> circular_runs(const std::vector<char>& mask) {
  const int n = static_cast<int>(mask.size());
  std::vector<std::pair<int, int>> runs;
  const auto wrap = [n](int i) { return static_cast<std::size_t>(((i % n) + n) % n); };
  if (std::all_of(mask.begin(), mask.end(), [](char c) { return c != 0; })) {
    if (n > 0) runs.emplace_back(0, n - 1);
    return runs;
  }
  int start = 0;  // a false sample, so no run straddles the scan's start
  while (mask[wrap(start)] != 0) ++start;
  for (int k = 1; k <= n; ++k) {
    const int i = start + k;
    if (mask[wrap(i)] == 0 || mask[wrap(i - 1)] != 0) continue;
    int last = i;
    while (mask[wrap(last + 1)] != 0) ++last;
    runs.emplace_back(static_cast<int>(wrap(i)), static_cast<int>(wrap(last)));
  }
  std::sort(runs.begin(), runs.end());
  return runs;
}

struct Samples {
  int count = 0;  // samples per cycle; poses hold count + 1 (the last at the duration)
  float dt = 0.0f;
  std::vector<std::vector<glm::mat4>> model;  // per pose, per joint
};

Samples sample_clip(const Skeleton& skeleton, const Clip& clip, int count) {
  Samples out;
  out.count = count;
  out.dt = clip.duration() / static_cast<float>(count);
  const auto joints = static_cast<std::size_t>(skeleton.num_joints());
  std::vector<Transform> pose(joints);
  SamplingJob job;
  job.clip = &clip;
  // Not looping: the last pose, at the duration, is the first one a cycle on, root motion included.
  job.looping = false;
  job.rest = skeleton.rest_pose();
  job.output = pose;
  out.model.reserve(static_cast<std::size_t>(count) + 1);
  for (int i = 0; i <= count; ++i) {
    job.time =
        i == count ? clip.duration() : static_cast<float>(static_cast<double>(i) * clip.duration() / count);
    job.run();
    out.model.push_back(model_matrices(skeleton.parents(), pose));
  }
  return out;
}

glm::vec3 position(const Samples& samples, int pose, int joint) {
  return glm::vec3(samples.model[static_cast<std::size_t>(pose)][static_cast<std::size_t>(joint)][3]);
}

// Lowest common ancestor of the feet: the body joint whose motion carries them all.
int common_ancestor(std::span<const int> parents, const std::vector<Foot>& feet) {
  std::vector<int> path;
  for (int j = feet.front().joint; j >= 0; j = parents[static_cast<std::size_t>(j)]) path.push_back(j);
  std::reverse(path.begin(), path.end());  // root first
  std::size_t depth = path.size();
  for (const Foot& foot : feet) {
    std::vector<int> other;
    for (int j = foot.joint; j >= 0; j = parents[static_cast<std::size_t>(j)]) other.push_back(j);
    std::reverse(other.begin(), other.end());
    std::size_t shared = 0;
    while (shared < depth && shared < other.size() && other[shared] == path[shared]) ++shared;
    depth = shared;
  }
  return depth == 0 ? path.front() : path[depth - 1];
}

}  // namespace

ContactSamples contact_samples(const Contact& contact, int count) {
  const auto n = static_cast<float>(count);
  ContactSamples samples{static_cast<int>(std::ceil(contact.start * n)),
                         static_cast<int>(std::ceil(contact.end * n))};
  if (contact.end <= contact.start) samples.end += count;
  // A start within the last pose's step rounds up to the next cycle's first pose.
  if (samples.first >= count) {
    samples.first -= count;
    samples.end -= count;
  }
  return samples;
}

Bounds skeleton_bounds(const Skeleton& skeleton) {
  const std::vector<glm::mat4> rest = model_matrices(skeleton.parents(), skeleton.rest_pose());
  Bounds bounds;
  bool empty = true;
  for (const glm::mat4& m : rest) extend(bounds, empty, glm::vec3(m[3]));
  return bounds;
}

Bounds model_bounds(const Model& model) {
  Bounds bounds;
  bool empty = true;
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      for (const glm::vec3& p : primitive.positions) extend(bounds, empty, p);
    }
  }
  if (!empty) return bounds;
  // No vertex: the joints' bind positions, parents first.
  std::vector<glm::mat4> world(model.skeleton.joints.size());
  for (std::size_t j = 0; j < world.size(); ++j) {
    const RawJoint& joint = model.skeleton.joints[j];
    const glm::mat4 local = to_matrix(joint.rest);
    world[j] = joint.parent >= 0 && static_cast<std::size_t>(joint.parent) < j
                   ? world[static_cast<std::size_t>(joint.parent)] * local
                   : local;
    extend(bounds, empty, glm::vec3(world[j][3]));
  }
  return bounds;
}

float metres_per_unit(const Bounds& bounds) {
  const glm::vec3 size = bounds.max - bounds.min;
  return std::max({size.x, size.y, size.z}) > centimetre_span ? 0.01f : 1.0f;
}

void scale_model(Model& model, float factor) {
  for (Mesh& mesh : model.meshes) {
    for (Primitive& primitive : mesh.primitives) {
      for (glm::vec3& p : primitive.positions) p *= factor;
    }
  }
  for (RawJoint& joint : model.skeleton.joints) {
    joint.rest.translation *= factor;
    // Uniform scaling leaves a joint's rotation and scale and moves its origin: the inverse of
    // [A t] is [A⁻¹ −A⁻¹t], so only its translation column scales too.
    joint.inverse_bind[3] = glm::vec4(glm::vec3(joint.inverse_bind[3]) * factor, joint.inverse_bind[3].w);
  }
  for (RawClip& clip : model.clips) {
    for (RawChannel& channel : clip.channels) {
      if (channel.target != ChannelTarget::translation) continue;
      for (float& v : channel.values) v *= factor;
    }
  }
}

int root_joint(const Skeleton& skeleton) {
  const std::span<const int> parents = skeleton.parents();
  std::vector<int> descendants(parents.size(), 0);
  // Parents come before children: a backward pass adds each subtree to its parent.
  for (std::size_t j = parents.size(); j-- > 0;) {
    if (parents[j] >= 0) descendants[static_cast<std::size_t>(parents[j])] += descendants[j] + 1;
  }
  int best = 0;
  for (std::size_t j = 0; j < parents.size(); ++j) {
    if (parents[j] < 0 && descendants[j] > descendants[static_cast<std::size_t>(best)])
      best = static_cast<int>(j);
  }
  return best;
}

std::optional<glm::vec3> parse_forward(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "+x") return glm::vec3(1.0f, 0.0f, 0.0f);
  if (lower == "-x") return glm::vec3(-1.0f, 0.0f, 0.0f);
  if (lower == "+z") return glm::vec3(0.0f, 0.0f, 1.0f);
  if (lower == "-z") return glm::vec3(0.0f, 0.0f, -1.0f);
  return std::nullopt;
}

std::string forward_name(glm::vec3 axis) {
  const glm::vec3 snapped = snap_axis(horizontal(axis));
  if (snapped.x != 0.0f) return snapped.x > 0.0f ? "+x" : "-x";
  return snapped.z > 0.0f ? "+z" : "-z";
}

Result<Gait> analyse_gait(const Skeleton& skeleton, const Clip& clip, const GaitOptions& options) {
  const std::string where = "clip '" + clip.name() + "'";
  if (clip.num_joints() != skeleton.num_joints()) {
    return Error{where + ": built for " + std::to_string(clip.num_joints()) + " joints, the skeleton has " +
                 std::to_string(skeleton.num_joints())};
  }
  const std::span<const int> parents = skeleton.parents();
  const auto joints = static_cast<std::size_t>(skeleton.num_joints());
  std::vector<int> children(joints, 0);
  for (std::size_t j = 0; j < joints; ++j) {
    if (parents[j] >= 0) ++children[static_cast<std::size_t>(parents[j])];
  }

  if (std::all_of(parents.begin(), parents.end(), [](int parent) { return parent < 0; })) {
    return Error{where + ": skeleton '" + skeleton.name() + "' has no limbs (no joint below another)"};
  }
  const Bounds rest_box = skeleton_bounds(skeleton);
  const glm::vec3 size = rest_box.max - rest_box.min;
  const float length = std::max({size.x, size.y, size.z});
  const float height = size.y > 0.1f * length ? size.y : length;
  if (!(length > 0.0f)) return Error{where + ": the skeleton's joints all sit at one point"};

  const int count = options.samples > 0
                        ? options.samples
                        : std::clamp(static_cast<int>(std::lround(clip.duration() * 120.0f)), 64, 2048);
  const Samples samples = sample_clip(skeleton, clip, count);

  Gait gait;
  gait.root = root_joint(skeleton);
  gait.root_translates = clip.find_track(gait.root, ChannelTarget::translation) >= 0;

  // Feet: the leaves that reach lowest.
  std::vector<float> lowest(joints, std::numeric_limits<float>::max());
  float lowest_leaf = std::numeric_limits<float>::max();
  for (std::size_t j = 0; j < joints; ++j) {
    if (children[j] != 0 || parents[j] < 0) continue;
    for (int i = 0; i < count; ++i)
      lowest[j] = std::min(lowest[j], position(samples, i, static_cast<int>(j)).y);
    lowest_leaf = std::min(lowest_leaf, lowest[j]);
  }
  if (lowest_leaf == std::numeric_limits<float>::max()) {
    return Error{where + ": skeleton '" + skeleton.name() + "' has no limbs (no joint below another)"};
  }
  for (std::size_t j = 0; j < joints; ++j) {
    if (children[j] != 0 || parents[j] < 0 || lowest[j] > lowest_leaf + foot_reach * height) continue;
    Foot foot;
    foot.joint = static_cast<int>(j);
    foot.lowest = lowest[j];
    int top = foot.joint;
    while (parents[static_cast<std::size_t>(top)] >= 0 &&
           children[static_cast<std::size_t>(parents[static_cast<std::size_t>(top)])] == 1 &&
           parents[static_cast<std::size_t>(parents[static_cast<std::size_t>(top)])] >= 0) {
      top = parents[static_cast<std::size_t>(top)];
    }
    foot.limb_top = top;
    gait.feet.push_back(std::move(foot));
  }
  gait.ground = lowest_leaf;
  for (const Foot& foot : gait.feet) gait.ground = std::min(gait.ground, foot.lowest);
  for (Foot& foot : gait.feet) {
    float limb = 0.0f;  // the limb's length at rest, bone by bone from its top to the foot
    for (int k = foot.joint; k != foot.limb_top; k = parents[static_cast<std::size_t>(k)]) {
      limb += glm::length(skeleton.rest_pose()[static_cast<std::size_t>(k)].translation);
    }
    foot.pivot_reach = std::max(pivot_per_limb * limb, 2.0f * (foot.lowest - gait.ground));
  }

  // Root motion: how far the body joint above all the feet gets in one cycle.
  const int body = common_ancestor(parents, gait.feet);
  const glm::vec3 displacement = position(samples, count, body) - position(samples, 0, body);
  gait.root_velocity = displacement / clip.duration();
  gait.root_motion = glm::length(horizontal(displacement)) > motion_fraction * length;

  // Per foot: height and horizontal model-space velocity at each sample (central differences,
  // wrapping one cycle on by the foot's own cycle displacement).
  const std::size_t feet = gait.feet.size();
  // Velocities over a window of about a twentieth of the cycle: game clips keyed at a low rate
  // move a planted foot in steps.
  const int smoothing = std::max(1, static_cast<int>(std::lround(count / 40.0)));
  std::vector<std::vector<float>> heights(feet, std::vector<float>(static_cast<std::size_t>(count)));
  std::vector<std::vector<glm::vec2>> velocity(feet, std::vector<glm::vec2>(static_cast<std::size_t>(count)));
  std::vector<std::vector<char>> low(feet, std::vector<char>(static_cast<std::size_t>(count)));
  // Foot f's horizontal position `i` samples on (any i), a cycle displacement per wrap.
  const auto at = [&](std::size_t f, int i) {
    const int j = gait.feet[f].joint;
    const glm::vec2 cycle = horizontal(position(samples, count, j) - position(samples, 0, j));
    const int wraps = (i >= 0 ? i : i - count + 1) / count;
    return horizontal(position(samples, i - wraps * count, j)) + static_cast<float>(wraps) * cycle;
  };
  for (std::size_t f = 0; f < feet; ++f) {
    const int j = gait.feet[f].joint;
    float top = -std::numeric_limits<float>::max();
    for (int i = 0; i < count; ++i) {
      const glm::vec3 p = position(samples, i, j);
      heights[f][static_cast<std::size_t>(i)] = p.y;
      top = std::max(top, p.y);
      velocity[f][static_cast<std::size_t>(i)] =
          (at(f, i + smoothing) - at(f, i - smoothing)) / (2.0f * static_cast<float>(smoothing) * samples.dt);
    }
    const float threshold =
        gait.feet[f].lowest + std::max(low_fraction * (top - gait.feet[f].lowest), low_floor * height);
    for (int i = 0; i < count; ++i) {
      low[f][static_cast<std::size_t>(i)] = heights[f][static_cast<std::size_t>(i)] <= threshold ? 1 : 0;
    }
  }

  // The mean horizontal velocity of the feet over the samples in `mask`.
  const auto mean_velocity = [&](const std::vector<std::vector<char>>& mask) {
    glm::vec2 sum(0.0f);
    int n = 0;
    for (std::size_t f = 0; f < feet; ++f) {
      for (int i = 0; i < count; ++i) {
        if (mask[f][static_cast<std::size_t>(i)] == 0) continue;
        sum += velocity[f][static_cast<std::size_t>(i)];
        ++n;
      }
    }
    return n == 0 ? glm::vec2(0.0f) : sum / static_cast<float>(n);
  };

  // Forward and speed, first from the low samples, then from the contacts found with them.
  const glm::vec2 travel =
      gait.root_motion ? horizontal(displacement) / clip.duration() : -mean_velocity(low);
  // A clip whose feet do not travel (standing, looking around) walks nowhere.
  const float still = 0.05f * height;  // units per second
  gait.moves = glm::length(travel) > still;
  if (options.forward) {
    gait.forward = *options.forward;
    gait.forward_given = true;
  } else if (gait.moves) {
    gait.forward = snap_axis(travel);
  }
  const glm::vec2 forward = horizontal(gait.forward);
  gait.speed = gait.moves ? glm::dot(travel, forward) : 0.0f;

  // Contacts: each run of low samples, less its ends where the foot moves fast over the ground
  // (touching down, lifting off). Inside a contact a clip keyed at a low rate may move the foot
  // in steps; those stay in. In place, the speed is then the one that best keeps the feet still
  // over their contacts: the least-squares fit of displacement + speed · duration = 0.
  const int shortest = std::max(2, static_cast<int>(std::lround(shortest_run * static_cast<float>(count))));
  std::vector<std::vector<std::pair<int, int>>> runs(feet);
  for (int round = 0; round < 3; ++round) {
    // In place, the ground moves back under the body at its speed; with root motion the model
    // frame is the ground's.
    const glm::vec2 body_velocity = gait.root_motion ? glm::vec2(0.0f) : gait.speed * forward;
    const float limit = slow_fraction * std::abs(gait.speed);
    float moved = 0.0f;
    float squares = 0.0f;
    for (std::size_t f = 0; f < feet; ++f) {
      runs[f].clear();
      const auto fast = [&](int i) {
        return gait.moves &&
               !(glm::length(velocity[f][static_cast<std::size_t>(((i % count) + count) % count)] +
                             body_velocity) < limit);
      };
      for (auto [first, last] : circular_runs(low[f])) {
        if (last < first) last += count;
        const bool whole = first == 0 && last == count - 1;
        if (!whole) {
          while (first <= last && fast(first)) ++first;
          while (last >= first && fast(last)) --last;
        }
        if (last - first + 1 < shortest) continue;
        runs[f].emplace_back(first, last);
        const float seconds = static_cast<float>(last + 1 - first) * samples.dt;
        moved += glm::dot(at(f, last + 1) - at(f, first), forward) * seconds;
        squares += seconds * seconds;
      }
    }
    if (!gait.moves || gait.root_motion || !(squares > 0.0f) || !(-moved / squares > 0.0f)) break;
    gait.speed = -moved / squares;
  }

  std::map<int, int> steps;  // contacts per cycle → feet
  for (std::size_t f = 0; f < feet; ++f) {
    Foot& foot = gait.feet[f];
    int in_contact = 0;
    for (const auto& [first, last] : runs[f]) {
      in_contact += last - first + 1;
      foot.contacts.push_back({static_cast<float>(first % count) / static_cast<float>(count),
                               static_cast<float>((last + 1) % count) / static_cast<float>(count)});
    }
    foot.duty_factor = static_cast<float>(in_contact) / static_cast<float>(count);
    ++steps[static_cast<int>(runs[f].size())];
  }
  int best = 0;
  for (const auto& [contacts, n] : steps) {
    if (contacts > 0 && n > best) {
      best = n;
      gait.strides_per_cycle = contacts;
    }
  }
  gait.stride = gait.speed * clip.duration() / static_cast<float>(gait.strides_per_cycle);

  // Front and hind: the halves of the feet along the forward axis, at rest.
  if (feet >= 4) {
    const std::vector<glm::mat4> rest = model_matrices(parents, skeleton.rest_pose());
    std::vector<float> along(feet);
    for (std::size_t f = 0; f < feet; ++f) {
      along[f] = glm::dot(glm::vec3(rest[static_cast<std::size_t>(gait.feet[f].joint)][3]), gait.forward);
    }
    std::vector<float> sorted = along;
    std::sort(sorted.begin(), sorted.end());
    const float middle = 0.5f * (sorted[(feet - 1) / 2] + sorted[feet / 2]);
    for (std::size_t f = 0; f < feet; ++f) gait.feet[f].front = along[f] > middle;
  }
  return gait;
}

Result<Gait> analyse_gait(const Model& model, const Skeleton& skeleton, const Clip& clip,
                          const GaitOptions& options) {
  Result<Gait> result = analyse_gait(skeleton, clip, options);
  if (!result) return result;
  Gait& gait = *result;
  // The vertices the feet carry: those whose strongest influence is a foot or the joint above it
  // inside its limb.
  const std::span<const int> parents = skeleton.parents();
  std::vector<char> carried(static_cast<std::size_t>(skeleton.num_joints()), 0);
  for (const Foot& foot : gait.feet) {
    carried[static_cast<std::size_t>(foot.joint)] = 1;
    if (foot.joint != foot.limb_top)
      carried[static_cast<std::size_t>(parents[static_cast<std::size_t>(foot.joint)])] = 1;
  }
  struct Vertex {
    glm::vec4 position;
    std::array<std::uint16_t, 4> joints;
    glm::vec4 weights;
  };
  std::vector<Vertex> vertices;
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      if (primitive.joints.size() != primitive.positions.size() ||
          primitive.weights.size() != primitive.positions.size()) {
        continue;
      }
      for (std::size_t v = 0; v < primitive.positions.size(); ++v) {
        const auto& js = primitive.joints[v];
        const glm::vec4& ws = primitive.weights[v];
        int strongest = 0;
        for (int k = 1; k < 4; ++k) {
          if (ws[k] > ws[strongest]) strongest = k;
        }
        const std::uint16_t j = js[static_cast<std::size_t>(strongest)];
        if (j < carried.size() && carried[j] != 0)
          vertices.push_back({glm::vec4(primitive.positions[v], 1.0f), js, ws});
      }
    }
  }
  if (vertices.empty()) return result;
  const int count = options.samples > 0
                        ? options.samples
                        : std::clamp(static_cast<int>(std::lround(clip.duration() * 120.0f)), 64, 2048);
  const Samples samples = sample_clip(skeleton, clip, count);
  const std::span<const glm::mat4> binds = skeleton.inverse_binds();
  std::vector<glm::mat4> palette(binds.size());
  float ground = std::numeric_limits<float>::max();
  for (int i = 0; i < count; ++i) {
    const std::vector<glm::mat4>& m = samples.model[static_cast<std::size_t>(i)];
    for (std::size_t j = 0; j < palette.size(); ++j) palette[j] = m[j] * binds[j];
    for (const Vertex& vertex : vertices) {
      float y = 0.0f;
      for (int k = 0; k < 4; ++k) {
        const std::uint16_t j = vertex.joints[static_cast<std::size_t>(k)];
        if (vertex.weights[k] == 0.0f || j >= palette.size()) continue;
        y += vertex.weights[k] * (palette[j] * vertex.position).y;
      }
      ground = std::min(ground, y);
    }
  }
  gait.ground = ground;
  return result;
}

glm::vec3 contact_pivot(std::span<const glm::mat4> frames, float reach) {
  if (frames.size() < 2 || !(reach > 0.0f)) return glm::vec3(0.0f);
  // Minimise the spread of M_t p about its mean: with A_t = R_t - mean R and b_t = x_t - mean x,
  // solve (sum A_t^T A_t + eps I) p = -sum A_t^T b_t; eps keeps p at the joint along directions
  // no frame constrains (the axis of a pure rotation, every direction of a pure translation).
  glm::mat3 mean_r(0.0f);
  glm::vec3 mean_x(0.0f);
  for (const glm::mat4& m : frames) {
    mean_r += glm::mat3(m);
    mean_x += glm::vec3(m[3]);
  }
  const float n = static_cast<float>(frames.size());
  mean_r /= n;
  mean_x /= n;
  glm::mat3 normal(0.0f);
  glm::vec3 rhs(0.0f);
  for (const glm::mat4& m : frames) {
    const glm::mat3 a = glm::mat3(m) - mean_r;
    normal += glm::transpose(a) * a;
    rhs -= glm::transpose(a) * (glm::vec3(m[3]) - mean_x);
  }
  normal += glm::mat3(1e-6f * n);
  if (std::abs(glm::determinant(normal)) < 1e-18f) return glm::vec3(0.0f);
  glm::vec3 p = glm::inverse(normal) * rhs;
  const float length = glm::length(p);
  if (length > reach) p *= reach / length;
  return p;
}

float contact_travel(std::span<const glm::mat4> frames, float reach) {
  if (frames.empty()) return 0.0f;
  const glm::vec4 pivot(contact_pivot(frames, reach), 1.0f);
  const glm::vec3 start(frames.front() * pivot);
  float most = 0.0f;
  for (const glm::mat4& m : frames) {
    const glm::vec3 d = glm::vec3(m * pivot) - start;
    most = std::max(most, std::hypot(d.x, d.z));
  }
  return most;
}

}  // namespace herd::anim
