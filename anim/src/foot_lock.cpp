#include "herd/anim/foot_lock.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"

namespace herd::anim {

namespace {

constexpr float samples_per_second = 240.0f;
constexpr int fewest_samples = 128;
// Metres of sliding per contact below which lock_walk() leaves a clip as it is.
constexpr float negligible_sliding = 0.001f;

int sample_count(const Clip& clip) {
  return std::max(fewest_samples, static_cast<int>(std::lround(clip.duration() * samples_per_second)));
}

// One cycle of local poses at `count` even steps, looping (pose i at i · duration / count).
std::vector<std::vector<Transform>> sample_poses(const Skeleton& skeleton, const Clip& clip, int count) {
  std::vector<std::vector<Transform>> poses(
      static_cast<std::size_t>(count),
      std::vector<Transform>(static_cast<std::size_t>(skeleton.num_joints())));
  SamplingJob job;
  job.clip = &clip;
  job.rest = skeleton.rest_pose();
  for (int i = 0; i < count; ++i) {
    job.time = static_cast<float>(static_cast<double>(i) * clip.duration() / count);
    job.output = poses[static_cast<std::size_t>(i)];
    job.run();
  }
  return poses;
}

std::vector<glm::mat4> model_of(const Skeleton& skeleton, std::span<const Transform> pose) {
  std::vector<glm::mat4> model(pose.size());
  LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run();
  return model;
}

glm::quat rotation_of(const glm::mat4& m) {
  return glm::normalize(glm::quat_cast(glm::mat3(
      glm::normalize(glm::vec3(m[0])), glm::normalize(glm::vec3(m[1])), glm::normalize(glm::vec3(m[2])))));
}

// The shortest rotation turning unit vector `from` onto unit vector `to` (not opposite).
glm::quat rotation_between(glm::vec3 from, glm::vec3 to) {
  const glm::vec3 axis = glm::cross(from, to);
  return glm::normalize(glm::quat(1.0f + glm::dot(from, to), axis.x, axis.y, axis.z));
}

// The pose ranges [first, last] (last >= first, possibly past count: it wraps) of each of the
// foot's contacts on a grid of `count` poses, in order of first.
std::vector<std::pair<int, int>> contact_ranges(const Foot& foot, int count) {
  std::vector<std::pair<int, int>> ranges;
  for (const Contact& contact : foot.contacts) {
    const ContactSamples samples = contact_samples(contact, count);
    if (samples.end > samples.first) ranges.emplace_back(samples.first, samples.end - 1);
  }
  std::sort(ranges.begin(), ranges.end());
  return ranges;
}

// The joints the two-bone solver turns for a foot: the limb's top joint and its child towards the
// foot; `knee` is the foot itself for a limb of two joints, -1 for a foot that is its limb's top.
struct Limb {
  int hip = -1;
  int knee = -1;
};

Limb limb_of(const Skeleton& skeleton, const Foot& foot) {
  const std::span<const int> parents = skeleton.parents();
  Limb limb;
  if (foot.joint == foot.limb_top) return limb;
  limb.hip = foot.limb_top;
  limb.knee = foot.joint;
  while (parents[static_cast<std::size_t>(limb.knee)] != limb.hip)
    limb.knee = parents[static_cast<std::size_t>(limb.knee)];
  return limb;
}

// Turns the limb's hip and knee in `pose` (whose model matrices are `model`) so that the foot
// reaches `target` as nearly as the limb's lengths allow; returns the distance it stays short.
float reach(const Skeleton& skeleton, const Limb& limb, int foot, glm::vec3 target, glm::vec3 lateral,
            std::span<const glm::mat4> model, std::span<Transform> pose) {
  const auto at = [&](int j) { return glm::vec3(model[static_cast<std::size_t>(j)][3]); };
  const int parent = skeleton.parents()[static_cast<std::size_t>(limb.hip)];
  const glm::quat parent_rotation =
      parent >= 0 ? rotation_of(model[static_cast<std::size_t>(parent)]) : glm::quat(1, 0, 0, 0);
  const glm::quat hip_rotation = rotation_of(model[static_cast<std::size_t>(limb.hip)]);
  const glm::vec3 hip = at(limb.hip);
  glm::vec3 end = at(foot);
  float miss = 0.0f;
  if (limb.knee != foot) {
    // Bend the knee until the hip-to-foot distance is the hip-to-target distance (law of cosines).
    const glm::vec3 knee = at(limb.knee);
    const glm::vec3 upper = hip - knee;
    const glm::vec3 lower = end - knee;
    const float a = glm::length(upper);
    const float b = glm::length(lower);
    if (!(a > 0.0f) || !(b > 0.0f)) return glm::length(target - end);
    const float wanted = glm::length(target - hip);
    const float reachable = std::clamp(wanted, std::abs(a - b) * 1.0001f, (a + b) * 0.9999f);
    miss = std::abs(wanted - reachable);
    const float current = std::acos(std::clamp(glm::dot(upper, lower) / (a * b), -1.0f, 1.0f));
    const float desired =
        std::acos(std::clamp((a * a + b * b - reachable * reachable) / (2.0f * a * b), -1.0f, 1.0f));
    glm::vec3 axis = glm::cross(upper, lower);
    // A straight limb has no bending plane of its own: bend it about the body's side axis.
    axis = glm::length(axis) > 1e-6f * a * b ? glm::normalize(axis) : lateral;
    const glm::quat bend = glm::angleAxis(desired - current, axis);
    Transform& k = pose[static_cast<std::size_t>(limb.knee)];
    k.rotation = glm::normalize(glm::inverse(hip_rotation) * bend * hip_rotation * k.rotation);
    end = knee + bend * lower;
  }
  // Then swing the whole limb about the hip onto the target.
  const glm::vec3 from = end - hip;
  const glm::vec3 to = target - hip;
  if (glm::length(from) > 0.0f && glm::length(to) > 0.0f) {
    const glm::quat swing = rotation_between(glm::normalize(from), glm::normalize(to));
    Transform& h = pose[static_cast<std::size_t>(limb.hip)];
    h.rotation = glm::normalize(glm::inverse(parent_rotation) * swing * parent_rotation * h.rotation);
  }
  if (limb.knee == foot) miss = std::abs(glm::length(to) - glm::length(from));
  return miss;
}

void append_key(RawChannel& channel, float time, const Transform& t) {
  channel.times.push_back(time);
  if (channel.target == ChannelTarget::translation) {
    channel.values.insert(channel.values.end(), {t.translation.x, t.translation.y, t.translation.z});
  } else if (channel.target == ChannelTarget::scale) {
    channel.values.insert(channel.values.end(), {t.scale.x, t.scale.y, t.scale.z});
  } else {
    glm::quat q = t.rotation;
    // Keep neighbouring keys in one hemisphere so linear keys blend the short way.
    if (channel.values.size() >= 4) {
      const std::size_t n = channel.values.size();
      const glm::quat last(channel.values[n - 1], channel.values[n - 4], channel.values[n - 3],
                           channel.values[n - 2]);
      if (glm::dot(last, q) < 0.0f) q = -q;
    }
    channel.values.insert(channel.values.end(), {q.x, q.y, q.z, q.w});
  }
}

}  // namespace

float contact_sliding(const Skeleton& skeleton, const Clip& clip, const Gait& gait) {
  const int n = static_cast<int>(std::lround(clip.duration() * samples_per_second));
  std::vector<Transform> pose(static_cast<std::size_t>(skeleton.num_joints()));
  std::vector<glm::mat4> model(pose.size());
  // Two cycles, so a contact that wraps reads on: each foot joint's model matrix per sample, its
  // translation carried on by the body's travel.
  std::vector<std::vector<glm::mat4>> path(gait.feet.size());
  SamplingJob job;
  job.clip = &clip;
  job.looping = false;
  job.rest = skeleton.rest_pose();
  job.output = pose;
  for (int i = 0; i < 2 * n; ++i) {
    const float t = clip.duration() * static_cast<float>(i) / static_cast<float>(n);
    job.time = i < n ? t : t - clip.duration();
    job.run();
    LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run();
    for (std::size_t f = 0; f < gait.feet.size(); ++f) {
      glm::mat4 m = model[static_cast<std::size_t>(gait.feet[f].joint)];
      glm::vec3 travel(0.0f);
      if (i >= n) travel += gait.root_velocity * clip.duration();  // the second cycle, a cycle on
      if (!gait.root_motion) travel += gait.forward * (gait.speed * t);
      m[3] += glm::vec4(travel, 0.0f);
      path[f].push_back(m);
    }
  }
  // Per contact, the foot's point that stays most still (a hoof's toe as the heel lifts).
  float worst = 0.0f;
  for (std::size_t f = 0; f < gait.feet.size(); ++f) {
    const float reach = gait.feet[f].pivot_reach;
    for (const Contact& contact : gait.feet[f].contacts) {
      const int first = static_cast<int>(std::ceil(contact.start * static_cast<float>(n)));
      int last = static_cast<int>(std::floor(contact.end * static_cast<float>(n)));
      if (last <= first) last += n;
      last = std::min(last, 2 * n - 1);
      if (last < first) continue;
      const std::span<const glm::mat4> frames(path[f].data() + first,
                                              static_cast<std::size_t>(last - first + 1));
      worst = std::max(worst, contact_travel(frames, reach));
    }
  }
  return worst;
}

Result<FootLock> lock_feet(const Skeleton& skeleton, const Clip& clip, const Gait& gait, float speed) {
  const std::string where = "clip '" + clip.name() + "': foot locking";
  if (gait.root_motion) return Error{where + ": the clip moves its root; locking is for a clip in place"};
  if (!std::isfinite(speed) || !(speed > 0.0f))
    return Error{where + ": speed " + std::to_string(speed) + " is not positive"};
  if (clip.num_joints() != skeleton.num_joints()) {
    return Error{where + ": the clip is for " + std::to_string(clip.num_joints()) +
                 " joints, the skeleton has " + std::to_string(skeleton.num_joints())};
  }
  for (const Foot& foot : gait.feet) {
    if (foot.joint < 0 || foot.joint >= skeleton.num_joints() || foot.limb_top < 0 ||
        foot.limb_top >= skeleton.num_joints()) {
      return Error{where + ": the gait is for another skeleton"};
    }
  }
  const int count = sample_count(clip);
  const float dt = clip.duration() / static_cast<float>(count);
  std::vector<std::vector<Transform>> poses = sample_poses(skeleton, clip, count);
  std::vector<std::vector<glm::mat4>> models;
  models.reserve(poses.size());
  for (const std::vector<Transform>& pose : poses) models.push_back(model_of(skeleton, pose));

  const glm::vec2 forward(gait.forward.x, gait.forward.z);
  const glm::vec3 lateral = glm::normalize(glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), gait.forward));
  const auto wrap = [count](int i) { return static_cast<std::size_t>(i % count); };
  FootLock out;
  for (const Foot& foot : gait.feet) {
    const Limb limb = limb_of(skeleton, foot);
    const std::vector<std::pair<int, int>> contacts = contact_ranges(foot, count);
    if (limb.hip < 0 || contacts.empty()) continue;
    const auto ground_at = [&](int i) {
      const glm::vec4& p = models[wrap(i)][static_cast<std::size_t>(foot.joint)][3];
      return glm::vec2(p.x, p.z);
    };
    // In contact: the foot where the ground under the body puts it, anchored at the contact's
    // mean so the correction is as small as it can be.
    std::vector<glm::vec2> shift(static_cast<std::size_t>(count), glm::vec2(0.0f));
    for (const auto& [first, last] : contacts) {
      glm::vec2 anchor(0.0f);
      for (int i = first; i <= last; ++i)
        anchor += ground_at(i) + forward * (speed * dt * static_cast<float>(i - first));
      anchor /= static_cast<float>(last - first + 1);
      for (int i = first; i <= last; ++i)
        shift[wrap(i)] = anchor - forward * (speed * dt * static_cast<float>(i - first)) - ground_at(i);
    }
    // In the swing: from the last correction of one contact to the first of the next, eased.
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const int from = contacts[c].second;
      const int to = c + 1 < contacts.size() ? contacts[c + 1].first : contacts.front().first + count;
      const glm::vec2 start = shift[wrap(from)];
      const glm::vec2 end = shift[wrap(to)];
      for (int i = from + 1; i < to; ++i) {
        const float x = static_cast<float>(i - from) / static_cast<float>(to - from);
        shift[wrap(i)] = glm::mix(start, end, x * x * (3.0f - 2.0f * x));
      }
    }
    for (int i = 0; i < count; ++i) {
      const glm::vec2 s = shift[static_cast<std::size_t>(i)];
      out.largest_shift = std::max(out.largest_shift, glm::length(s));
      if (s == glm::vec2(0.0f)) continue;
      const glm::vec3 target =
          glm::vec3(models[static_cast<std::size_t>(i)][static_cast<std::size_t>(foot.joint)][3]) +
          glm::vec3(s.x, 0.0f, s.y);
      const float miss = reach(skeleton, limb, foot.joint, target, lateral,
                               models[static_cast<std::size_t>(i)], poses[static_cast<std::size_t>(i)]);
      out.largest_miss = std::max(out.largest_miss, miss);
    }
  }

  // Every track of the original, and a rotation track for each joint the solver turned.
  std::vector<RawChannel> channels;
  const auto channel_for = [&](int joint, ChannelTarget target) {
    for (const RawChannel& c : channels) {
      if (c.joint == joint && c.target == target) return;
    }
    RawChannel c;
    c.joint = joint;
    c.target = target;
    channels.push_back(std::move(c));
  };
  for (const Track& track : clip.tracks()) channel_for(track.joint, track.target);
  for (const Foot& foot : gait.feet) {
    const Limb limb = limb_of(skeleton, foot);
    if (limb.hip < 0) continue;
    channel_for(limb.hip, ChannelTarget::rotation);
    channel_for(limb.knee, ChannelTarget::rotation);
  }
  for (RawChannel& channel : channels) {
    for (int i = 0; i <= count; ++i) {
      // The last key, at the duration, is the first pose again: the cycle closes.
      append_key(channel, i == count ? clip.duration() : static_cast<float>(i) * dt,
                 poses[wrap(i)][static_cast<std::size_t>(channel.joint)]);
    }
  }
  out.clip.name = clip.name();
  out.clip.duration = clip.duration();
  out.clip.channels = std::move(channels);
  return out;
}

std::string describe_lock(const WalkLock& lock) {
  if (!lock.locked) return {};
  char text[160];
  std::snprintf(text, sizeof text, "its feet held on the ground: %.1f cm of sliding as authored, %.1f cm now",
                static_cast<double>(lock.sliding_before * lock.metres_per_unit * 100.0f),
                static_cast<double>(lock.sliding_after * lock.metres_per_unit * 100.0f));
  return text;
}

Result<WalkLockPlan> plan_walk_lock(const Model& model, std::size_t clip, const GaitOptions& options,
                                    std::optional<float> speed, bool measure_only) {
  if (clip >= model.clips.size()) return Error{"model: animations: no clip " + std::to_string(clip)};
  Result<Skeleton> skeleton = build_skeleton(model.skeleton);
  if (!skeleton) return skeleton.error();
  Result<Clip> built = build_clip(model.clips[clip], *skeleton);
  if (!built) return built.error();
  Result<Gait> gait = analyse_gait(model, *skeleton, *built, options);
  if (!gait) return gait.error();
  WalkLockPlan plan;
  WalkLock& out = plan.lock;
  out.metres_per_unit = metres_per_unit(model_bounds(model));
  out.speed = speed ? *speed : gait->speed;
  plan.gait = *gait;
  Gait walked = *gait;
  walked.speed = out.speed;
  out.sliding_before = contact_sliding(*skeleton, *built, walked);
  out.sliding_after = out.sliding_before;
  if (measure_only || gait->root_motion || !gait->moves || !(out.speed > 0.0f)) return plan;
  // A clip whose feet already stand still is left exactly as authored.
  if (out.sliding_before * out.metres_per_unit < negligible_sliding) return plan;
  Result<FootLock> locked = lock_feet(*skeleton, *built, *gait, out.speed);
  if (!locked) return locked.error();
  Result<Clip> rebuilt = build_clip(locked->clip, *skeleton);
  if (!rebuilt) return rebuilt.error();
  out.locked = true;
  out.sliding_after = contact_sliding(*skeleton, *rebuilt, walked);
  out.largest_shift = locked->largest_shift;
  out.largest_miss = locked->largest_miss;
  plan.clip = std::move(locked->clip);
  return plan;
}

Result<WalkLock> lock_walk(Model& model, std::size_t clip, const GaitOptions& options,
                           std::optional<float> speed, bool measure_only) {
  Result<WalkLockPlan> plan = plan_walk_lock(model, clip, options, speed, measure_only);
  if (!plan) return plan.error();
  if (plan->lock.locked) model.clips[clip] = std::move(plan->clip);
  return plan->lock;
}

}  // namespace herd::anim
