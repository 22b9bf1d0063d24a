#include "herd/anim/levels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include <meshoptimizer.h>

#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skinning_palette_job.hpp"

namespace herd::anim {
namespace {

// The distance from p to the segment ab.
float segment_distance(glm::vec3 p, glm::vec3 a, glm::vec3 b) {
  const glm::vec3 ab = b - a;
  const float length2 = glm::dot(ab, ab);
  const float t = length2 > 0.0f ? glm::clamp(glm::dot(p - a, ab) / length2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

// The distance from p to triangle abc: to its plane when p's foot on the plane falls inside the
// triangle (its barycentric coordinates all at least 0), else to the nearest of its edges.
float triangle_distance(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d00 = glm::dot(ab, ab), d01 = glm::dot(ab, ac), d11 = glm::dot(ac, ac);
  const float d20 = glm::dot(ap, ab), d21 = glm::dot(ap, ac);
  const float determinant = d00 * d11 - d01 * d01;
  if (determinant > 1e-12f * d00 * d11) {
    const float v = (d11 * d20 - d01 * d21) / determinant;
    const float w = (d00 * d21 - d01 * d20) / determinant;
    if (v >= 0.0f && w >= 0.0f && v + w <= 1.0f) return glm::length(ap - v * ab - w * ac);
  }
  return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

// floor(v) as an int within [0, last]: NaN and values beyond either end (a hostile model's
// positions of 1e30 or infinity) land on the nearer end instead of overflowing.
int cell_index(float v, int last) {
  if (!(v >= 1.0f)) return 0;
  if (!(v < static_cast<float>(last))) return last;
  return static_cast<int>(v);
}

// The triangles of one level bucketed in a uniform grid, for the distance from a point to the
// nearest of them.
class TriangleGrid {
 public:
  TriangleGrid(std::span<const glm::vec3> positions, std::span<const std::uint32_t> triangles)
      : positions_(positions), triangles_(triangles) {
    lo_ = glm::vec3(std::numeric_limits<float>::max());
    glm::vec3 hi(std::numeric_limits<float>::lowest());
    for (const std::uint32_t index : triangles) {
      lo_ = glm::min(lo_, positions[index]);
      hi = glm::max(hi, positions[index]);
    }
    // A surface, not a volume: cells about the size of a square of four triangles' area, so a
    // cell the surface crosses holds a few of them; never more cells than twice the triangles,
    // nor more than 256 along the longest side.
    const glm::vec3 extent = glm::max(hi - lo_, glm::vec3(1e-6f));
    double area = 0.0;
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
      const glm::vec3 a = positions[triangles[t]];
      area += 0.5 * double(glm::length(glm::cross(positions[triangles[t + 1]] - a, positions[triangles[t + 2]] - a)));
    }
    const double count = std::max<double>(1.0, double(triangles.size() / 3));
    const double volume = double(extent.x) * extent.y * extent.z;
    cell_ = std::max({float(std::sqrt(4.0 * area / count)), float(std::cbrt(volume / (2.0 * count))),
                      std::max({extent.x, extent.y, extent.z}) / 256.0f, 1e-9f});
    if (!std::isfinite(cell_) || !std::isfinite(lo_.x + lo_.y + lo_.z)) {
      // Positions too far apart to measure in floats: one cell, searched whole.
      cell_ = std::numeric_limits<float>::max();
      lo_ = glm::vec3(0.0f);
    }
    for (int axis = 0; axis < 3; ++axis) cells_[axis] = 1 + cell_index(std::ceil(extent[axis] / cell_) - 1.0f, 255);
    starts_.assign(std::size_t(cells_.x) * cells_.y * cells_.z + 1, 0);
    // Counting sort of (cell, triangle) pairs: each triangle goes in every cell its box touches.
    const auto each_cell = [&](std::size_t t, auto&& visit) {
      glm::vec3 a = positions[triangles[t]], b = positions[triangles[t + 1]], c = positions[triangles[t + 2]];
      const glm::ivec3 from = cell_of(glm::min(a, glm::min(b, c)));
      const glm::ivec3 to = cell_of(glm::max(a, glm::max(b, c)));
      for (int z = from.z; z <= to.z; ++z)
        for (int y = from.y; y <= to.y; ++y)
          for (int x = from.x; x <= to.x; ++x) visit(flat(glm::ivec3(x, y, z)));
    };
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) each_cell(t, [&](std::size_t c) { ++starts_[c + 1]; });
    for (std::size_t c = 1; c < starts_.size(); ++c) starts_[c] += starts_[c - 1];
    entries_.resize(starts_.back());
    std::vector<std::uint32_t> fill(starts_.begin(), starts_.end() - 1);
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3)
      each_cell(t, [&](std::size_t c) { entries_[fill[c]++] = std::uint32_t(t); });
    // Each triangle's bounding sphere (about its centroid), to skip the exact distance for those
    // that cannot be nearer than the nearest found so far.
    spheres_.reserve(triangles.size() / 3);
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
      const glm::vec3 a = positions[triangles[t]], b = positions[triangles[t + 1]], c = positions[triangles[t + 2]];
      const glm::vec3 centre = (a + b + c) / 3.0f;
      const float radius = std::sqrt(std::max({glm::dot(a - centre, a - centre), glm::dot(b - centre, b - centre),
                                               glm::dot(c - centre, c - centre)}));
      spheres_.push_back(glm::vec4(centre, radius));
    }
  }

  // The distance from p to the nearest triangle: the cells in growing shells around p's cell
  // (each cell visited once), until the nearest found is nearer than any cell not yet searched or
  // every cell has been.
  [[nodiscard]] float distance(glm::vec3 p) const {
    // A p outside the grid's box starts from the box's cell nearest to it.
    const glm::ivec3 home = cell_of(p);
    // How far p is inside its cell: every triangle beyond the cells searched so far is at least
    // this much farther than their outer shell (0 outside the box).
    const glm::vec3 from_low = p - (lo_ + glm::vec3(home) * cell_);
    const glm::vec3 margins = glm::min(from_low, glm::vec3(cell_) - from_low);
    const float inside = std::max(0.0f, std::min({margins.x, margins.y, margins.z}));
    float best = std::numeric_limits<float>::max();
    const auto search = [&](int x, int y, int z) {
      const std::size_t c = flat(glm::ivec3(x, y, z));
      for (std::uint32_t e = starts_[c]; e < starts_[c + 1]; ++e) {
        const std::uint32_t t = entries_[e];
        const glm::vec4& sphere = spheres_[t / 3];
        if (glm::length(p - glm::vec3(sphere)) - sphere.w >= best) continue;
        best = std::min(best, triangle_distance(p, positions_[triangles_[t]], positions_[triangles_[t + 1]],
                                                positions_[triangles_[t + 2]]));
      }
    };
    for (int r = 0;; ++r) {
      const glm::ivec3 from = glm::max(home - r, glm::ivec3(0));
      const glm::ivec3 to = glm::min(home + r, cells_ - 1);
      for (int z = from.z; z <= to.z; ++z) {
        for (int y = from.y; y <= to.y; ++y) {
          if (std::abs(z - home.z) == r || std::abs(y - home.y) == r) {
            for (int x = from.x; x <= to.x; ++x) search(x, y, z);  // a face of the shell
          } else {
            if (home.x - r >= 0) search(home.x - r, y, z);  // its two sides along x
            if (r > 0 && home.x + r < cells_.x) search(home.x + r, y, z);
          }
        }
      }
      // Every triangle that comes nearer p than this has been searched.
      if (best <= inside + float(r) * cell_) break;
      if (from == glm::ivec3(0) && to == cells_ - 1) break;  // and every cell
    }
    return best;
  }

 private:
  [[nodiscard]] glm::ivec3 cell_of(glm::vec3 p) const {
    const glm::vec3 at = glm::floor((p - lo_) / cell_);
    return {cell_index(at.x, cells_.x - 1), cell_index(at.y, cells_.y - 1), cell_index(at.z, cells_.z - 1)};
  }
  [[nodiscard]] std::size_t flat(glm::ivec3 c) const {
    return (std::size_t(c.z) * cells_.y + c.y) * cells_.x + c.x;
  }

  std::span<const glm::vec3> positions_;
  std::span<const std::uint32_t> triangles_;
  glm::vec3 lo_{0.0f};
  float cell_ = 1.0f;
  glm::ivec3 cells_{1};
  std::vector<std::uint32_t> starts_;   // per cell, its first entry; one more at the end
  std::vector<std::uint32_t> entries_;  // triangles' first indices, by cell
  std::vector<glm::vec4> spheres_;      // per triangle: centre and radius
};

// How far the full surface strays from a level: the largest distance from a vertex of the full
// triangles to the level's triangles (the one-sided Hausdorff distance, sampled at the vertices).
// Vertices the level keeps are on it.
float deviation(std::span<const glm::vec3> positions, std::span<const std::uint32_t> full,
                std::span<const std::uint32_t> level) {
  std::vector<std::uint8_t> seen(positions.size(), 0);  // 1: on the level, 2: measured
  for (const std::uint32_t index : level) seen[index] = 1;
  const TriangleGrid grid(positions, level);
  float largest = 0.0f;
  for (const std::uint32_t index : full) {
    if (seen[index] != 0) continue;
    seen[index] = 2;
    largest = std::max(largest, grid.distance(positions[index]));
  }
  return largest;
}

void build_primitive_levels(Primitive& primitive, const LevelOptions& options) {
  primitive.levels.clear();
  const std::size_t vertex_count = primitive.positions.size();
  const std::size_t index_count = primitive.indices.size() - primitive.indices.size() % 3;
  if (vertex_count == 0 || index_count == 0) return;
  const float* positions = &primitive.positions[0].x;
  const std::size_t stride = sizeof(glm::vec3);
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
    // Each level simplifies the full mesh, not the previous level, so its error is measured
    // against the surface drawn at level 0. The target error is the whole extent: the triangle
    // count alone decides where it stops.
    std::size_t count = meshopt_simplify(simplified.data(), welded.data(), index_count, positions,
                                         vertex_count, stride, target, 1.0f, options_mask, nullptr);
    const auto reduced = [&] {
      return count > 0 && double(count) <= double(previous) * options.min_reduction;
    };
    if (!reduced() && options.sloppy_fallback) {
      // Edge collapse found nothing it may collapse (meshoptimizer 0.18 on the Khronos Fox, say):
      // clustering ignores topology, so it still reaches the target, closing small gaps.
      count = meshopt_simplifySloppy(simplified.data(), welded.data(), index_count, positions, vertex_count,
                                     stride, target, 1.0f, nullptr);
    }
    if (!reduced()) continue;
    Level level;
    level.indices.resize(count);
    meshopt_optimizeVertexCache(level.indices.data(), simplified.data(), count, vertex_count);
    // meshoptimizer's error bounds the quadrics it collapsed by, not the distance the surface
    // moved: on the built-in horse the measured one is 2 to 2.6 times larger. A level is chosen by
    // the pixels its error covers, so the error is measured; a coarser level never claims less.
    const float finer = primitive.levels.empty() ? 0.0f : primitive.levels.back().error;
    level.error = std::max(finer, deviation(primitive.positions, std::span(primitive.indices).first(index_count), level.indices));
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
