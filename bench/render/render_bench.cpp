// Texture variation: ms per variation of the built-in horse for a recipe of 4 texture modifiers
// with 10 procedural masks and 2 image masks, at 512², 1024² and 2048² (the size is the
// benchmark's argument, so it is in every name), and per pass. Variants show what each
// optimisation buys: no bounds restriction, no fusing (one target per mask, one filter draw per
// modifier), masks at half resolution.
//   herd_render_bench --benchmark_out=render.json --benchmark_out_format=json

#include <cstdio>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>

#include "herd/anim/horse.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/context.hpp"
#include "herd/render/log.hpp"
#include "herd/render/procedural_pass.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_variator.hpp"

namespace {

using namespace herd;
using namespace herd::render;

// One GL context, resource manager and prepared horse for the whole run.
struct Bench {
  StderrLogger logger{LogLevel::warning};
  SteadyClock clock;
  std::unique_ptr<Context> context;
  std::unique_ptr<ResourceManager> resources;
  anim::Model horse;
  glm::vec3 lo{0.0f}, hi{0.0f};

  static Bench& get() {
    static Bench bench;
    return bench;
  }

 private:
  Bench() {
    auto created = create_headless_context(logger, ContextConfig{.debug = false, .prefer_device = true});
    if (!created) {
      std::fprintf(stderr, "herd_render_bench: %s\n", created.error().message.c_str());
      std::exit(1);
    }
    context = std::move(created).value();
    resources = std::make_unique<ResourceManager>(clock, logger);
    horse = anim::build_horse();
    bool first = true;
    for (const auto& mesh : horse.meshes) {
      for (const auto& primitive : mesh.primitives) {
        for (const glm::vec3& p : primitive.positions) {
          lo = first ? p : glm::min(lo, p);
          hi = first ? p : glm::max(hi, p);
          first = false;
        }
      }
    }
  }
};

// A point at fractions (fx, fy, fz) of the horse's bounding box.
glm::vec3 at(const Bench& b, float fx, float fy, float fz) { return b.lo + (b.hi - b.lo) * glm::vec3(fx, fy, fz); }

// The recipe: 4 modifiers, 10 procedural masks, 2 image masks (a spotted, dark-legged horse with
// a face marking, seed 8.1.1 style).
TextureVariation recipe(const Bench& b) {
  TextureVariation v;
  // Coat colour through the coat mask.
  v.modifiers.push_back({true, -0.35f, -0.15f, {}, {"coat"}});
  // Spots on the body, kept off the head and legs: 5 masks, restricted to the coat.
  TextureModifier spots{true, 0.9f, -0.8f, {}, {"coat"}};
  for (int i = 0; i < 5; ++i) {
    ProceduralTexture t;
    t.frequency = glm::vec3(5.0f + static_cast<float>(i));
    t.displacement = {13.0f * i, -7.0f * i, 3.0f * i};
    t.threshold = 0.55f;
    t.sharpness = 8.0f;
    t.distortion = i % 2 == 0 ? 0.15f : 0.0f;
    t.bounds_min = at(b, 0.0f, 0.45f, 0.05f + 0.12f * i);
    t.bounds_max = at(b, 1.0f, 0.85f, 0.30f + 0.12f * i);
    t.bounds_falloff = 0.08f;
    spots.procedural.push_back(t);
  }
  v.modifiers.push_back(spots);
  // Dark lower legs: 3 smooth masks below the knees and hocks.
  TextureModifier legs{true, -0.7f, 0.1f, {}, {}};
  for (int i = 0; i < 3; ++i) {
    ProceduralTexture t;
    t.frequency = {2.0f, 6.0f, 2.0f};
    t.displacement = {5.0f * i, 1.0f, -2.0f * i};
    t.threshold = -0.6f;
    t.sharpness = 1.5f;
    t.bounds_min = at(b, 0.0f, 0.0f, 0.0f) - glm::vec3(0.1f);
    t.bounds_max = at(b, 1.0f, 0.18f + 0.04f * i, 1.0f) + glm::vec3(0.1f);
    t.bounds_falloff = 0.1f;
    legs.procedural.push_back(t);
  }
  v.modifiers.push_back(legs);
  // A blaze on the face: 2 masks at the front of the head.
  TextureModifier face{true, 1.0f, -1.0f, {}, {}};
  for (int i = 0; i < 2; ++i) {
    ProceduralTexture t;
    t.frequency = {9.0f, 3.0f, 3.0f};
    t.displacement = {2.0f * i, 0.0f, 4.0f};
    t.threshold = 0.1f;
    t.sharpness = 6.0f;
    t.distortion = 0.1f;
    t.bounds_min = at(b, 0.4f, 0.6f, 0.85f);
    t.bounds_max = at(b, 0.6f, 1.0f, 1.0f) + glm::vec3(0.0f, 0.0f, 0.05f);
    t.bounds_falloff = 0.03f;
    face.procedural.push_back(t);
  }
  v.modifiers.push_back(face);
  return v;
}

void run(benchmark::State& state, const VariatorConfig& config, bool per_pass) {
  Bench& b = Bench::get();
  const int size = static_cast<int>(state.range(0));
  auto variator = TextureVariator::create(*b.resources, b.context->info(), config);
  if (!variator) {
    state.SkipWithError(variator.error().message.c_str());
    return;
  }
  auto prepared = variator->prepare(b.horse);
  if (!prepared) {
    state.SkipWithError(prepared.error().message.c_str());
    return;
  }
  const TextureVariation variation = recipe(b);
  // Warm-up: llvmpipe compiles each shader variant at its first draw, and the pool fills.
  for (int i = 0; i < 2; ++i) {
    auto handle = variator->generate(*prepared, variation, size, 1);
    if (!handle) {
      state.SkipWithError(handle.error().message.c_str());
      return;
    }
    b.resources->release(*handle);
  }
  glFinish();
  VariationStats stats;
  VariationStats total;
  std::uint64_t n = 0;
  for (auto _ : state) {
    auto handle = variator->generate(*prepared, variation, size, 1, &stats, per_pass);
    if (!handle) {
      state.SkipWithError(handle.error().message.c_str());
      return;
    }
    glFinish();
    b.resources->release(*handle);
    for (int p = 0; p < variation_pass_count; ++p) total.milliseconds[p] += stats.milliseconds[p];
    total.procedural_triangles += stats.procedural_triangles;
    ++n;
  }
  if (per_pass && n > 0) {
    for (int p = 0; p < variation_pass_count; ++p) {
      state.counters[std::string(to_string(static_cast<VariationPass>(p))) + "_ms"] = total.milliseconds[p] / n;
    }
  }
  state.counters["draws_procedural"] = stats.draws[0];
  state.counters["draws_blend"] = stats.draws[1];
  state.counters["draws_filter"] = stats.draws[2];
  state.counters["procedural_triangles"] = n > 0 ? static_cast<double>(total.procedural_triangles) / n : 0.0;
  state.counters["variations_per_s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  b.resources->trim();
}

void BM_Variation(benchmark::State& state) { run(state, VariatorConfig{}, false); }
void BM_VariationPerPass(benchmark::State& state) { run(state, VariatorConfig{}, true); }
void BM_VariationHalfResMasks(benchmark::State& state) { run(state, VariatorConfig{.mask_downscale = 2}, false); }
void BM_VariationUnrestricted(benchmark::State& state) {
  run(state, VariatorConfig{.restrict_to_bounds = false}, false);
}
void BM_VariationNaive(benchmark::State& state) {
  run(state, VariatorConfig{.restrict_to_bounds = false, .fuse_procedural = false, .fuse_filters = false}, true);
}

// The yardstick: one full-screen pass of raw simplex noise (the issue's "about 1.6 ms at 1024²
// on llvmpipe here"). The ratio of a variation to it carries over between machine loads.
void BM_NoisePass(benchmark::State& state) {
  Bench& b = Bench::get();
  const int size = static_cast<int>(state.range(0));
  auto probe = NoiseProbe::create();
  auto target = b.resources->acquire({size, size, TextureFormat::r32f, false});
  if (!probe || !target) {
    state.SkipWithError("noise probe setup failed");
    return;
  }
  const RenderTarget& rt = *b.resources->get(*target);
  probe->render(rt, {0.3f, 0.2f, 0.1f}, {0.01f, 0.0f, 0.0f}, {0.0f, 0.01f, 0.0f});
  glFinish();
  for (auto _ : state) {
    probe->render(rt, {0.3f, 0.2f, 0.1f}, {0.01f, 0.0f, 0.0f}, {0.0f, 0.01f, 0.0f});
    glFinish();
  }
  b.resources->release(*target);
  b.resources->trim();
}

BENCHMARK(BM_NoisePass)->Arg(512)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Variation)->Arg(512)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VariationPerPass)->Arg(512)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VariationHalfResMasks)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VariationUnrestricted)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VariationNaive)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
