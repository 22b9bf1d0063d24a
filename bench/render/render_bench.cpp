// Texture variation: ms per variation of the built-in horse for a recipe of 4 texture modifiers
// with 10 procedural masks and 2 image masks, at 512², 1024² and 2048² (the size is the
// benchmark's argument, so it is in every name), and per pass. Variants show what each
// optimisation buys: no bounds restriction, no fusing (one target per mask, one filter draw per
// modifier), masks at half resolution. BM_NoisePass and BM_PassFloor are yardsticks: what one
// pass of noise, of writing a constant, or of reading one or three textures costs here; each
// variation benchmark also reports its time in noise passes measured around it (noise_passes).
//   herd_render_bench --benchmark_out=render.json --benchmark_out_format=json
// With --png=DIR (before the benchmark flags) it first writes the recipe's texture at each size,
// and its mip level 3, to DIR/variation_<size>.png and DIR/variation_<size>_mip3.png, to look at,
// and at 1024² the same recipe undilated then dilated by the iterative CPU reference
// (variation_1024_iterative.png), with the largest difference to it printed.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>

#include "herd/anim/horse.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/context.hpp"
#include "herd/render/dilation_pass.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/log.hpp"
#include "herd/render/procedural_pass.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/shader.hpp"
#include "herd/render/texture_variator.hpp"
#include "noise_yardstick.hpp"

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
glm::vec3 at(const Bench& b, float fx, float fy, float fz) {
  return b.lo + (b.hi - b.lo) * glm::vec3(fx, fy, fz);
}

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
  const double noise_before = bench::noise_pass_ms(*b.resources);
  const auto loop_start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    auto handle = variator->generate(*prepared, variation, size, 1, &stats, per_pass);
    if (!handle) {
      state.SkipWithError(handle.error().message.c_str());
      return;
    }
    glFinish();
    b.resources->release(*handle);
    for (int p = 0; p < variation_pass_count; ++p) total.milliseconds[p] += stats.milliseconds[p];
    total.procedural_texels += stats.procedural_texels;
    ++n;
  }
  const double loop_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - loop_start).count();
  if (n > 0) {
    bench::report_noise_passes(state, loop_ms / static_cast<double>(n), noise_before,
                               bench::noise_pass_ms(*b.resources));
  }
  if (per_pass && n > 0) {
    for (int p = 0; p < variation_pass_count; ++p) {
      state.counters[std::string(to_string(static_cast<VariationPass>(p))) + "_ms"] =
          total.milliseconds[p] / n;
    }
  }
  state.counters["draws_procedural"] = stats.draws[0];
  state.counters["draws_blend"] = stats.draws[1];
  state.counters["draws_filter"] = stats.draws[2];
  state.counters["procedural_texels"] = n > 0 ? static_cast<double>(total.procedural_texels) / n : 0.0;
  state.counters["variations_per_s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  b.resources->trim();
}

void BM_Variation(benchmark::State& state) { run(state, VariatorConfig{}, false); }
void BM_VariationPerPass(benchmark::State& state) { run(state, VariatorConfig{}, true); }
void BM_VariationHalfResMasks(benchmark::State& state) {
  run(state, VariatorConfig{.mask_downscale = 2}, false);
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

// Writes the recipe's texture (and its mip level 3) at each size into `dir`; false on failure.
bool write_pngs(const std::filesystem::path& dir) {
  Bench& b = Bench::get();
  auto variator = TextureVariator::create(*b.resources, b.context->info());
  if (!variator) return false;
  auto prepared = variator->prepare(b.horse);
  if (!prepared) return false;
  std::filesystem::create_directories(dir);
  for (int size : {512, 1024, 2048}) {
    auto handle = variator->generate(*prepared, recipe(b), size, 1);
    if (!handle) return false;
    const std::uint32_t texture = b.resources->get(*handle)->texture;
    const std::string stem = (dir / ("variation_" + std::to_string(size))).string();
    const bool ok = export_texture(texture, stem + ".png", 4).has_value() &&
                    export_texture(texture, stem + "_mip3.png", 4, 3).has_value();
    if (!ok) {
      b.resources->release(*handle);
      return false;
    }
    if (size == 1024) {
      auto fast = read_texture(texture, 4);
      auto plain_variator =
          TextureVariator::create(*b.resources, b.context->info(), {.dilation_iterations = -1});
      if (!fast || !plain_variator) return false;
      auto plain_prepared = plain_variator->prepare(b.horse);
      if (!plain_prepared) return false;
      auto plain = plain_variator->generate(*plain_prepared, recipe(b), size, 1);
      if (!plain) return false;
      auto undilated = read_texture(b.resources->get(*plain)->texture, 4);
      b.resources->release(*plain);
      if (!undilated) return false;
      const anim::Image iterative = dilate_reference(*undilated, default_dilation_iterations);
      if (!write_image(iterative, stem + "_iterative.png")) return false;
      int chart = 0, margin = 0;
      for (std::size_t i = 0; i < iterative.pixels.size() / 4; ++i) {
        const bool on_chart = undilated->pixels[4 * i + 3] >= 128;
        for (int c = 0; c < 4; ++c) {
          const int d = std::abs(iterative.pixels[4 * i + c] - fast->pixels[4 * i + c]);
          (on_chart ? chart : margin) = std::max(on_chart ? chart : margin, d);
        }
      }
      std::printf("1024: largest difference to the iterative dilation: %d on the charts, %d in the margin\n",
                  chart, margin);
    }
    b.resources->release(*handle);
  }
  b.resources->trim();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::strncmp(argv[i], "--png=", 6) == 0) {
      if (!write_pngs(argv[i] + 6)) {
        std::fprintf(stderr, "herd_render_bench: --png: could not write the textures to %s\n", argv[i] + 6);
        return 1;
      }
      continue;
    }
    args.push_back(argv[i]);
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Filter-pass benchmarks (the colour filter, its tiles, the mipmaps).
#include <ctime>

#include "herd/render/colour_filter.hpp"
#include "herd/render/mipmap_pass.hpp"
#include "herd/render/uv_mesh.hpp"

namespace {

using namespace herd;
using namespace herd::render;

// CPU time of the whole process (llvmpipe's threads included): less disturbed by other load on a
// shared machine than wall time.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// The colour-filter draw of the recipe alone (4 layers: the coat mask, the spots' union
// restricted by it, the legs' and the face's unions, three unions sharing one RGBA target),
// dilated through the DilationMap into a mipmapped RGBA8 target, every layer on every live tile
// (interior tiles without the map, margin-only tiles by a gather of the filtered texels).
struct FilterSetup {
  std::unique_ptr<UvMesh> mesh;
  std::unique_ptr<DilationMap> map;
  gl::Texture base, coat;
  TargetHandle positions, shared, output;
  std::vector<FilterLayer> layers;
};

bool make_filter_setup(Bench& b, int size, FilterSetup& s) {
  auto data = collect_uv_mesh(b.horse);
  if (!data) return false;
  auto mesh = UvMesh::create(std::move(data).value());
  auto positions_pass = PositionMapPass::create();
  auto procedural = ProceduralPass::create();
  if (!mesh || !positions_pass || !procedural) return false;
  s.mesh = std::make_unique<UvMesh>(std::move(mesh).value());
  auto positions = b.resources->acquire({size, size, TextureFormat::rgba32f, false});
  auto shared = b.resources->acquire({size, size, TextureFormat::rgba8, false});
  auto output = b.resources->acquire({size, size, TextureFormat::rgba8, true});
  if (!positions || !shared || !output) return false;
  s.positions = *positions;
  s.shared = *shared;
  s.output = *output;
  positions_pass->render(*s.mesh, *b.resources->get(s.positions));
  auto read = read_texture_float(b.resources->get(s.positions)->texture, 4);
  if (!read) return false;
  anim::Image coverage{"coverage", size, size, 1,
                       std::vector<std::uint8_t>(static_cast<std::size_t>(size) * size)};
  for (std::size_t i = 0; i < coverage.pixels.size(); ++i)
    coverage.pixels[i] = read->pixels[4 * i + 3] >= 0.5f ? 255 : 0;
  auto map = DilationMap::create(coverage, default_dilation_iterations);
  auto tiles = PositionTiles::create(*read, 8);
  if (!map || !tiles) return false;
  s.map = std::make_unique<DilationMap>(std::move(map).value());
  const int material = b.horse.meshes[0].primitives[0].material;
  const anim::Image& base_image = b.horse.images[static_cast<std::size_t>(
      b.horse.materials[static_cast<std::size_t>(material)].base_color_texture)];
  const anim::Image* coat_image = nullptr;
  for (const anim::Image& m : b.horse.masks) coat_image = m.name == "coat" ? &m : coat_image;
  if (coat_image == nullptr || base_image.width != size) return false;
  auto base = upload_texture(base_image);
  auto coat = upload_texture(*coat_image);
  if (coat_image->channels != 1 || coat_image->width != size || base_image.channels < 3) return false;
  if (!base || !coat) return false;
  s.base = std::move(base).value();
  s.coat = std::move(coat).value();
  const TextureVariation v = recipe(b);
  const RenderTarget& rt = *b.resources->get(s.shared);
  glBindFramebuffer(GL_FRAMEBUFFER, rt.framebuffer);
  const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, zero);
  for (int m = 1; m < 4; ++m) {
    if (!procedural->render_tiles(b.resources->get(s.positions)->texture, *tiles,
                                  v.modifiers[static_cast<std::size_t>(m)].procedural, rt, m - 1)) {
      return false;
    }
  }
  const std::uint32_t coat_id = s.coat.id();
  s.layers.push_back({v.modifiers[0].lightness, v.modifiers[0].saturation, coat_id, 0});
  s.layers.push_back({v.modifiers[1].lightness, v.modifiers[1].saturation, rt.texture, 0});
  s.layers.back().restrict_by = {coat_id};
  s.layers.push_back({v.modifiers[2].lightness, v.modifiers[2].saturation, rt.texture, 1});
  s.layers.push_back({v.modifiers[3].lightness, v.modifiers[3].saturation, rt.texture, 2});
  glFinish();
  return true;
}

void BM_FilterTiles(benchmark::State& state) {
  Bench& b = Bench::get();
  const int size = static_cast<int>(state.range(0));
  FilterSetup s;
  auto pass = ColourFilterPass::create(b.context->info().max_texture_image_units);
  if (!pass || !make_filter_setup(b, size, s)) {
    for (TargetHandle handle : {s.positions, s.shared, s.output}) {
      if (handle) b.resources->release(handle);
    }
    state.SkipWithError("filter setup failed");
    return;
  }
  const std::uint32_t source = s.base.id();
  const RenderTarget& out = *b.resources->get(s.output);
  for (int i = 0; i < 2; ++i) {
    if (!pass->apply(0, s.map.get(), source, s.layers, out)) {
      state.SkipWithError("filter failed");
      return;
    }
  }
  glFinish();
  const double cpu_start = process_cpu_ms();
  for (auto _ : state) {
    (void)pass->apply(0, s.map.get(), source, s.layers, out);
    glFinish();
  }
  state.counters["process_cpu_ms"] = (process_cpu_ms() - cpu_start) / static_cast<double>(state.iterations());
  using Kind = DilationMap::TileKind;
  state.counters["tiles_interior"] = static_cast<double>(s.map->live_tiles(Kind::interior));
  state.counters["tiles_edge"] = static_cast<double>(s.map->live_tiles(Kind::edge));
  state.counters["tiles_margin"] = static_cast<double>(s.map->live_tiles(Kind::margin));
  b.resources->release(s.positions);
  b.resources->release(s.shared);
  b.resources->release(s.output);
  b.resources->trim();
}
// The mip chain of a 1024² RGBA8 target holding the horse's base coat: second argument 0
// glGenerateTextureMipmap, 1 MipmapPass (box filter in compute shaders).
void BM_Mipmaps(benchmark::State& state) {
  Bench& b = Bench::get();
  const int size = static_cast<int>(state.range(0));
  const bool ours = state.range(1) == 1;
  auto pass = MipmapPass::create();
  auto target = b.resources->acquire({size, size, TextureFormat::rgba8, true});
  if (!pass || !target) {
    state.SkipWithError("mipmap setup failed");
    return;
  }
  const RenderTarget& rt = *b.resources->get(*target);
  const int material = b.horse.meshes[0].primitives[0].material;
  const anim::Image& base = b.horse.images[static_cast<std::size_t>(
      b.horse.materials[static_cast<std::size_t>(material)].base_color_texture)];
  if (base.width == size && base.height == size && base.channels == 4) {
    glTextureSubImage2D(rt.texture, 0, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, base.pixels.data());
  }
  // With the third argument 1, level 0 is rendered again before each chain (a clear through the
  // framebuffer, not timed), as in a variation.
  const bool redraw = state.range(2) == 1;
  const auto generate = [&] {
    if (ours) {
      pass->generate(rt);
    } else {
      glGenerateTextureMipmap(rt.texture);
    }
    glFinish();
  };
  const auto render_level_0 = [&] {
    glBindFramebuffer(GL_FRAMEBUFFER, rt.framebuffer);
    glViewport(0, 0, size, size);
    const float colour[4] = {0.5f, 0.25f, 0.75f, 1.0f};
    glClearBufferfv(GL_COLOR, 0, colour);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glFinish();
  };
  generate();
  double cpu = 0.0;
  for (auto _ : state) {
    if (redraw) {
      state.PauseTiming();
      render_level_0();
      state.ResumeTiming();
    }
    const double start = process_cpu_ms();
    generate();
    cpu += process_cpu_ms() - start;
  }
  state.counters["process_cpu_ms"] = cpu / static_cast<double>(state.iterations());
  b.resources->release(*target);
  b.resources->trim();
}
BENCHMARK(BM_Mipmaps)
    ->Args({1024, 0, 0})
    ->Args({1024, 1, 0})
    ->Args({1024, 0, 1})
    ->Args({1024, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_FilterTiles)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// Procedural-mask benchmarks (pass (a) alone).
namespace {

using namespace herd;
using namespace herd::render;

// Pass (a) alone, as the variator draws it: the recipe's three procedural modifiers' unions into
// one RGBA target (a channel each) over the horse's position map and its 8² tiles, at the size
// of the argument. Counter texels_shaded: the texels the tiles cover, summed over the masks.
void BM_MaskPassTiles(benchmark::State& state) {
  Bench& b = Bench::get();
  const int size = static_cast<int>(state.range(0));
  auto pass = ProceduralPass::create();
  auto positions_pass = PositionMapPass::create();
  auto data = collect_uv_mesh(b.horse);
  if (!pass || !positions_pass || !data) {
    state.SkipWithError("mask pass setup failed");
    return;
  }
  auto mesh = UvMesh::create(std::move(data).value());
  auto positions = b.resources->acquire({size, size, TextureFormat::rgba32f, false});
  auto target = b.resources->acquire({size, size, TextureFormat::rgba8, false});
  if (!mesh || !positions || !target) {
    state.SkipWithError("mask pass targets failed");
    return;
  }
  const RenderTarget& map = *b.resources->get(*positions);
  const RenderTarget& rt = *b.resources->get(*target);
  positions_pass->render(*mesh, map);
  auto read = read_texture_float(map.texture, 4);
  auto tiles = read ? PositionTiles::create(*read, 8) : Result<PositionTiles>(Error{"read failed"});
  if (!tiles) {
    state.SkipWithError(tiles.error().message.c_str());
    return;
  }
  const TextureVariation variation = recipe(b);
  std::size_t shaded = 0;
  const auto draw = [&] {
    const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    glClearNamedFramebufferfv(rt.framebuffer, GL_COLOR, 0, zero);
    shaded = 0;
    int channel = 0;
    for (const TextureModifier& m : variation.modifiers) {
      if (m.procedural.empty()) continue;
      shaded += pass->render_tiles(map.texture, *tiles, m.procedural, rt, channel++).value();
    }
    glFinish();
  };
  draw();
  draw();
  const double cpu_start = process_cpu_ms();
  for (auto _ : state) draw();
  state.counters["process_cpu_ms"] = (process_cpu_ms() - cpu_start) / static_cast<double>(state.iterations());
  state.counters["texels_shaded"] = static_cast<double>(shaded);
  b.resources->release(*positions);
  b.resources->release(*target);
  b.resources->trim();
}
BENCHMARK(BM_MaskPassTiles)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

// The floor under every pass: one full-screen 1024² draw into an RGBA8 target that writes a
// constant (argument 0) or the product of 1 or 3 RGBA8 textures read texel for texel
// (texelFetch), as the filter reads the base coat and its masks. What a pass costs on this
// rasteriser before it computes anything.
void BM_PassFloor(benchmark::State& state) {
  Bench& b = Bench::get();
  constexpr int size = 1024;
  const int reads = static_cast<int>(state.range(0));
  std::string source =
      "#version 450 core\nlayout(binding = 0) uniform sampler2D u_a;\n"
      "layout(binding = 1) uniform sampler2D u_b;\nlayout(binding = 2) uniform sampler2D u_c;\n"
      "layout(location = 0) out vec4 o_colour;\nvoid main() {\n  ivec2 t = ivec2(gl_FragCoord.xy);\n";
  source += reads == 0 ? "  o_colour = vec4(0.5);\n"
            : reads == 1
                ? "  o_colour = texelFetch(u_a, t, 0);\n"
                : "  o_colour = texelFetch(u_a, t, 0) * texelFetch(u_b, t, 0).r * texelFetch(u_c, t, 0).g;\n";
  source += "}\n";
  auto vertex = compile_shader("pass_quad.vert.glsl");
  auto fragment = compile_shader_source("pass floor", ShaderStage::fragment, source);
  if (!vertex || !fragment) {
    state.SkipWithError("pass floor shaders failed");
    return;
  }
  const gl::Shader shaders[] = {std::move(vertex).value(), std::move(fragment).value()};
  auto program = link_program("pass floor", shaders);
  auto target = b.resources->acquire({size, size, TextureFormat::rgba8, false});
  if (!program || !target) {
    state.SkipWithError("pass floor setup failed");
    return;
  }
  std::vector<gl::Texture> textures;
  for (int i = 0; i < 3; ++i) {
    anim::Image image{"noise", size, size, 4,
                      std::vector<std::uint8_t>(static_cast<std::size_t>(size) * size * 4)};
    std::uint32_t x = 0x9e3779b9u * static_cast<std::uint32_t>(i + 1);
    for (std::uint8_t& v : image.pixels) {
      x ^= x << 13;
      x ^= x >> 17;
      x ^= x << 5;
      v = static_cast<std::uint8_t>(x);
    }
    auto texture = upload_texture(image);
    if (!texture) {
      state.SkipWithError("pass floor textures failed");
      return;
    }
    textures.push_back(std::move(texture).value());
  }
  const RenderTarget& rt = *b.resources->get(*target);
  gl::VertexArray empty = gl::create_vertex_array();
  const auto draw = [&] {
    glBindFramebuffer(GL_FRAMEBUFFER, rt.framebuffer);
    glViewport(0, 0, size, size);
    glUseProgram(program->id());
    for (int i = 0; i < 3; ++i)
      glBindTextureUnit(static_cast<GLuint>(i), textures[static_cast<std::size_t>(i)].id());
    glBindVertexArray(empty.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFinish();
  };
  draw();
  for (auto _ : state) draw();
  glBindVertexArray(0);
  for (GLuint i = 0; i < 3; ++i) glBindTextureUnit(i, 0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  b.resources->release(*target);
  b.resources->trim();
}
BENCHMARK(BM_PassFloor)->Arg(0)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
