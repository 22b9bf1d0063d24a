// 10,000 horses × 48 joints, each at its own phase of the walk and on its own modified skeleton,
// through to skinning palettes. One iteration = one frame for the whole herd, on one core.
//
//   herd_anim_bench --benchmark_out=anim.json --benchmark_out_format=json
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "herd/anim/baked_clip.hpp"
#include "herd/anim/crowd_palette_job.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skeleton_modifier.hpp"
#include "herd/anim/skinning_palette_job.hpp"

namespace {

using namespace herd::anim;

constexpr int horse_count = 10000;
constexpr std::size_t joints = 48;

// The herd: one skeleton and clip, and per horse its shape, locomotion and phase.
struct Herd {
  Skeleton skeleton;
  Clip clip;
  BakedClip baked;
  std::vector<std::vector<Transform>> shapes;  // the generic path's per-horse rest poses
  std::vector<glm::vec3> translations;         // the fused path's, horse-major SoA
  std::vector<glm::vec3> scales;
  std::vector<Locomotion> locomotion;
  std::vector<int> phase;  // frame offset

  Herd() {
    const RawSkeleton raw = build_horse_skeleton();
    skeleton = build_skeleton(raw).value();
    clip = build_clip(build_walk_clip(raw).value(), skeleton).value();
    baked = bake_clip(clip, skeleton, walk_frames).value();
    std::mt19937 rng(20261212u);
    std::uniform_real_distribution<float> height(0.9f, 1.1f);
    std::uniform_real_distribution<float> weight(1.0f, 1.2f);
    std::uniform_real_distribution<float> tail(0.8f, 1.2f);
    std::uniform_int_distribution<int> frame(0, walk_frames - 1);
    for (int h = 0; h < horse_count; ++h) {
      // The parade's three modifiers (seed 5.2): height, weight, tail length.
      const float tall = height(rng);
      const float heavy = weight(rng);
      SkeletonModifier m;
      for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
        m.scale_bone(bone, glm::vec3(tall), true);
        m.scale_bone(bone, {heavy, 1.0f, 1.0f}, false);
      }
      m.scale_bone("belly", {heavy, heavy, 1.0f}, false).scale_bone("neck_1", {heavy, 1.0f, 1.0f}, false);
      m.scale_bone("tail_1", {1.0f, 1.0f, tail(rng)}, true);
      std::vector<Transform> shape = m.apply(skeleton).value();
      locomotion.push_back(compute_locomotion(skeleton, shape).value());
      for (const Transform& t : shape) {
        translations.push_back(t.translation);
        scales.push_back(t.scale);
      }
      shapes.push_back(std::move(shape));
      phase.push_back(frame(rng));
    }
  }
};

const Herd& herd() {
  static const Herd instance;
  return instance;
}

// The shared clip pre-sampled once (130 frames); per horse only its shape, locomotion,
// local-to-model and palette, fused in one pass. Palettes for the whole herd land in one buffer,
// as a renderer would upload them.
void BM_CrowdPalettes10000(benchmark::State& state) {
  const Herd& h = herd();
  std::vector<glm::mat4> palettes(horse_count * joints);
  std::vector<glm::mat4> model(joints);
  int tick = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < horse_count; ++i) {
      const std::span<const glm::vec3> t(h.translations.data() + i * joints, joints);
      const std::span<const glm::vec3> s(h.scales.data() + i * joints, joints);
      CrowdPaletteJob job{&h.baked,  (h.phase[i] + tick) % walk_frames, h.skeleton.parents(),
                          h.skeleton.inverse_binds(), t, s, &h.locomotion[i], model,
                          std::span<glm::mat4>(palettes.data() + i * joints, joints)};
      job.run();
    }
    benchmark::DoNotOptimize(palettes.data());
    benchmark::ClobberMemory();
    ++tick;
  }
  state.SetItemsProcessed(state.iterations() * horse_count);
  state.counters["joints"] = static_cast<double>(horse_count * joints);
}
BENCHMARK(BM_CrowdPalettes10000)->Unit(benchmark::kMillisecond);

// For the analysis: the same work with each horse's palette written over one small buffer that
// stays in cache, so the difference to BM_CrowdPalettes10000 is the cost of writing 30 MB of
// palettes to memory. Not a usable result.
void BM_CrowdPalettes10000_CacheResidentOutput(benchmark::State& state) {
  const Herd& h = herd();
  std::vector<glm::mat4> palette(joints);
  std::vector<glm::mat4> model(joints);
  int tick = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < horse_count; ++i) {
      const std::span<const glm::vec3> t(h.translations.data() + i * joints, joints);
      const std::span<const glm::vec3> s(h.scales.data() + i * joints, joints);
      CrowdPaletteJob job{&h.baked, (h.phase[i] + tick) % walk_frames, h.skeleton.parents(),
                          h.skeleton.inverse_binds(), t, s, &h.locomotion[i], model, palette};
      job.run();
      benchmark::DoNotOptimize(palette.data());
    }
    ++tick;
  }
  state.SetItemsProcessed(state.iterations() * horse_count);
}
BENCHMARK(BM_CrowdPalettes10000_CacheResidentOutput)->Unit(benchmark::kMillisecond);

// Memory floor: only writing the herd's 10,000 × 48 palettes (30.7 MB), no animation.
void BM_PaletteStores10000(benchmark::State& state) {
  std::vector<glm::mat4> palettes(horse_count * joints);
  float v = 0.0f;
  for (auto _ : state) {
    const glm::mat4 m(v);
    for (glm::mat4& p : palettes) p = m;
    benchmark::DoNotOptimize(palettes.data());
    benchmark::ClobberMemory();
    v += 1.0f;
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(palettes.size() * sizeof(glm::mat4)));
}
BENCHMARK(BM_PaletteStores10000)->Unit(benchmark::kMillisecond);

// The generic path per horse: sample the clip (25 tracks, slerp) on the horse's own rest pose,
// locomotion, LocalToModelJob, SkinningPaletteJob — what ozz's full-sampling anchor measures.
void BM_FullSampling10000(benchmark::State& state) {
  const Herd& h = herd();
  std::vector<glm::mat4> palettes(horse_count * joints);
  std::vector<Transform> pose(joints);
  std::vector<glm::mat4> model(joints);
  int tick = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < horse_count; ++i) {
      const float time = static_cast<float>((h.phase[i] + tick) % walk_frames) / walk_fps;
      SamplingJob sample{&h.clip, time, true, RotationBlend::slerp, h.shapes[i], h.skeleton.rest_pose(), pose};
      sample.run();
      apply_locomotion(h.locomotion[i], pose);
      LocalToModelJob{h.skeleton.parents(), pose, glm::mat4(1.0f), model}.run();
      SkinningPaletteJob{model, h.skeleton.inverse_binds(), std::span<glm::mat4>(palettes.data() + i * joints, joints)}
          .run();
    }
    benchmark::DoNotOptimize(palettes.data());
    benchmark::ClobberMemory();
    ++tick;
  }
  state.SetItemsProcessed(state.iterations() * horse_count);
}
BENCHMARK(BM_FullSampling10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
