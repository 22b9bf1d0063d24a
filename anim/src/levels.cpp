#include "herd/anim/levels.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

#include <meshoptimizer.h>

#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skinning_palette_job.hpp"

namespace herd::anim {
namespace {

void build_primitive_levels(Primitive& primitive, const LevelOptions& options) {
  primitive.levels.clear();
  const std::size_t vertex_count = primitive.positions.size();
  const std::size_t index_count = primitive.indices.size() - primitive.indices.size() % 3;
  if (vertex_count == 0 || index_count == 0) return;
  const float* positions = &primitive.positions[0].x;
  const std::size_t stride = sizeof(glm::vec3);
  // The simplifier's errors are relative to the mesh's extent; this turns them into model units.
  const float scale = meshopt_simplifyScale(positions, vertex_count, stride);
  const unsigned options_mask = options.lock_border ? unsigned(meshopt_SimplifyLockBorder) : 0u;

  // Welded corners: vertices that differ only in their normal (a flat-shaded mesh stores each
  // corner once per face) are one vertex to the simplifier, else every face is an island it
  // cannot touch. Each corner names the first vertex of its kind, so levels stay over the
  // original vertices; a welded corner draws with that vertex's normal.
  std::vector<meshopt_Stream> streams{{positions, sizeof(glm::vec3), sizeof(glm::vec3)}};
  if (primitive.uvs.size() == vertex_count)
    streams.push_back({primitive.uvs.data(), sizeof(glm::vec2), sizeof(glm::vec2)});
  if (primitive.joints.size() == vertex_count) {
    streams.push_back({primitive.joints.data(), sizeof(primitive.joints[0]), sizeof(primitive.joints[0])});
  }
  if (primitive.weights.size() == vertex_count) {
    streams.push_back({primitive.weights.data(), sizeof(glm::vec4), sizeof(glm::vec4)});
  }
  if (primitive.colors.size() == vertex_count)
    streams.push_back({primitive.colors.data(), sizeof(glm::vec4), sizeof(glm::vec4)});
  std::vector<std::uint32_t> remap(vertex_count);
  const std::size_t unique = meshopt_generateVertexRemapMulti(
      remap.data(), primitive.indices.data(), index_count, vertex_count, streams.data(), streams.size());
  std::vector<std::uint32_t> first(unique, ~0u);
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (remap[v] < unique && first[remap[v]] == ~0u) first[remap[v]] = v;
  }
  std::vector<std::uint32_t> welded(index_count);
  for (std::size_t i = 0; i < index_count; ++i) welded[i] = first[remap[primitive.indices[i]]];

  std::size_t previous = index_count;
  std::vector<std::uint32_t> simplified(index_count);
  for (const float ratio : options.ratios) {
    const auto target = std::max<std::size_t>(3, std::size_t(double(index_count / 3) * ratio) * 3);
    float relative_error = 0.0f;
    // Each level simplifies the full mesh, not the previous level, so its error is measured
    // against the surface drawn at level 0. The target error is the whole extent: the triangle
    // count alone decides where it stops.
    std::size_t count = meshopt_simplify(simplified.data(), welded.data(), index_count, positions,
                                         vertex_count, stride, target, 1.0f, options_mask, &relative_error);
    const auto reduced = [&] {
      return count > 0 && double(count) <= double(previous) * options.min_reduction;
    };
    if (!reduced() && options.sloppy_fallback) {
      // Edge collapse found nothing it may collapse (meshoptimizer 0.18 on the Khronos Fox, say):
      // clustering ignores topology, so it still reaches the target, closing small gaps.
      count = meshopt_simplifySloppy(simplified.data(), welded.data(), index_count, positions, vertex_count,
                                     stride, target, 1.0f, &relative_error);
    }
    if (!reduced()) continue;
    Level level;
    level.indices.resize(count);
    meshopt_optimizeVertexCache(level.indices.data(), simplified.data(), count, vertex_count);
    level.error = relative_error * scale;
    primitive.levels.push_back(std::move(level));
    previous = count;
  }
}

}  // namespace

void build_levels(Model& model, const LevelOptions& options) {
  for (Mesh& mesh : model.meshes) {
    for (Primitive& primitive : mesh.primitives) build_primitive_levels(primitive, options);
  }
}

std::vector<float> level_errors(const Model& model) {
  std::size_t count = 1;
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) count = std::max(count, primitive.levels.size() + 1);
  }
  std::vector<float> errors(count, 0.0f);
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      for (std::size_t level = 1; level < count && !primitive.levels.empty(); ++level) {
        const std::size_t own = std::min(level, primitive.levels.size());
        errors[level] = std::max(errors[level], primitive.levels[own - 1].error);
      }
    }
  }
  return errors;
}

const std::vector<std::uint32_t>& level_indices(const Primitive& primitive, std::size_t level) {
  if (level == 0 || primitive.levels.empty()) return primitive.indices;
  return primitive.levels[std::min(level, primitive.levels.size()) - 1].indices;
}

std::size_t referenced_vertices(const std::vector<std::uint32_t>& indices, std::size_t vertex_count) {
  std::vector<bool> seen(vertex_count, false);
  std::size_t count = 0;
  for (const std::uint32_t index : indices) {
    if (index < vertex_count && !seen[index]) {
      seen[index] = true;
      ++count;
    }
  }
  return count;
}

RootBound clip_bound(const Model& model, const Skeleton& skeleton, const Clip& clip, int frames) {
  const auto joints = static_cast<std::size_t>(skeleton.num_joints());
  std::vector<Transform> locals(joints);
  std::vector<glm::mat4> models(joints);
  std::vector<glm::mat4> palette(joints);
  frames = std::max(frames, 1);
  // Visits every vertex at every sampled time, in the root palette's space (twice: once for the
  // box, once for the radius, rather than holding millions of points).
  const auto each_point = [&](auto&& visit) {
    for (int f = 0; f < frames && joints > 0; ++f) {
      SamplingJob sampling;
      sampling.clip = &clip;
      sampling.time = clip.duration() * static_cast<float>(f) / static_cast<float>(frames);
      sampling.rest = skeleton.rest_pose();
      sampling.output = locals;
      LocalToModelJob to_model{skeleton.parents(), locals, glm::mat4(1.0f), models};
      SkinningPaletteJob skinning{models, skeleton.inverse_binds(), palette};
      if (!sampling.run() || !to_model.run() || !skinning.run()) return;
      const glm::mat4 to_root = glm::inverse(palette[0]);
      for (const Mesh& mesh : model.meshes) {
        for (const Primitive& primitive : mesh.primitives) {
          const bool skinned = primitive.joints.size() == primitive.positions.size() &&
                               primitive.weights.size() == primitive.positions.size();
          for (std::size_t v = 0; v < primitive.positions.size(); ++v) {
            glm::mat4 skin = skinned ? glm::mat4(0.0f) : palette[0];
            for (int k = 0; k < 4 && skinned; ++k) {
              const std::size_t joint = primitive.joints[v][k];
              if (primitive.weights[v][k] != 0.0f && joint < joints)
                skin += primitive.weights[v][k] * palette[joint];
            }
            visit(glm::vec3(to_root * skin * glm::vec4(primitive.positions[v], 1.0f)));
          }
        }
      }
    }
  };
  glm::vec3 lo(std::numeric_limits<float>::max());
  glm::vec3 hi(std::numeric_limits<float>::lowest());
  each_point([&](glm::vec3 p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  });
  RootBound bound;
  if (lo.x > hi.x) return bound;    // no vertices
  bound.centre = 0.5f * (lo + hi);  // the box's centre: a sphere a little larger than the least
  each_point([&](glm::vec3 p) { bound.radius = std::max(bound.radius, glm::length(p - bound.centre)); });
  return bound;
}

}  // namespace herd::anim
