#pragma once
// Levels of detail as model data: each primitive gets a chain of coarser index buffers over its
// own, untouched vertices, so a level needs no vertex data of its own and skins with the same
// palette, UVs and weights as the full mesh. Choosing a level is systems/' job; drawing it,
// render/'s.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/clip.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {

/// How build_levels() simplifies.
struct LevelOptions {
  /// Target triangle counts as fractions of the full primitive's, finer first.
  std::vector<float> ratios{1.0f / 2.0f, 1.0f / 4.0f, 1.0f / 10.0f, 1.0f / 30.0f};
  /// Keep vertices on open edges (a hole's rim, a cut at a chart border that is not a UV seam
  /// over one surface) where they are. Off by default: a level's error is measured, so a rim
  /// that moves counts in it like any other vertex; and a mesh of overlapping parts (the
  /// built-in horse's neck and legs grow out of its barrel) has its open rims buried, where
  /// locking them spends the coarse levels' triangles on what no one sees (the horse's coarsest
  /// level strays 22.9 mm from the full mesh unlocked, 33.7 mm locked). Pieces that meet along
  /// shared positions stay closed either way (meshoptimizer keeps such seams).
  bool lock_border = false;
  /// A level is kept only when it has at most this fraction of the previous level's triangles:
  /// one the simplifier could not reduce further would cost a draw and save nothing.
  float min_reduction = 0.9f;
  /// Where edge collapse cannot reach that (a mesh of separate faces, or complex edges), build
  /// the level with meshopt_simplifySloppy, which ignores topology and the locked border.
  bool sloppy_fallback = true;
};

/// Replaces every primitive's levels with a chain built by meshoptimizer from its full indices:
/// corners that differ only in their normal are welded, simplified to each target (edge
/// collapse, else clustering), then reordered for the vertex cache. Vertex order is kept (no
/// vertex-fetch reordering), so every level indexes the primitive's original vertices. Each
/// level's error is in the model's units.
void build_levels(Model& model, const LevelOptions& options = {});

/// The model's levels as one chain: entry l is the largest error of level l over its primitives,
/// level 0 (the full mesh) first with error 0. A primitive whose chain is shorter draws its
/// coarsest level at the levels beyond (level_indices()), and that error counts there.
[[nodiscard]] std::vector<float> level_errors(const Model& model);

/// The triangles a primitive draws at model level `level`: its indices at 0, else
/// levels[level - 1], its coarsest where its chain is shorter.
[[nodiscard]] const std::vector<std::uint32_t>& level_indices(const Primitive& primitive, std::size_t level);

/// A sphere in the space of the root joint's skinning matrix (joint 0's palette entry): a horse
/// whose root palette is P covers P·centre ± radius·(P's scale) wherever it stands.
struct RootBound {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
};

/// The bound of every vertex of `model` (skinned by `skeleton`) over `clip`, sampled at `frames`
/// evenly spaced times, relative to the root joint's skinning matrix at each: so it holds over
/// the whole cycle, root motion or in place, for culling and level choice. A model without
/// vertices gets radius 0.
[[nodiscard]] RootBound clip_bound(const Model& model, const Skeleton& skeleton, const Clip& clip,
                                   int frames = 16);

/// The number of distinct vertices the given triangles reference.
[[nodiscard]] std::size_t referenced_vertices(const std::vector<std::uint32_t>& indices,
                                              std::size_t vertex_count);

}  // namespace herd::anim
