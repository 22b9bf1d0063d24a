#include "herd/anim/levels.hpp"

#include <algorithm>
#include <cstdint>

#include <meshoptimizer.h>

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

}  // namespace herd::anim
