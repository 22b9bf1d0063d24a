// Coats of the parade recipe (issue 4 §7 asks for the parade recipe once it exists): ms per
// variation of the built-in horse, averaged over the rolls of horses 0..19 of one run seed, as
// whole generate() calls and as VariationJob steps (the largest step is what a frame pays when
// the VariationSystem spreads a coat, one step a frame). Arguments: the texture size, the mask
// downscale (1: masks at full size, the default; 2: at half size), and whole coats or steps.
// The *_ms counters are each pass's share, from one timed generate() of every roll after
// the timed loop (glFinish after each pass, so they add up to a little more than the time), with
// mask_texels the texels the masks shaded; process_cpu_ms is the CPU time of every thread per
// coat (llvmpipe's rasterizer threads too), steadier than the wall clock on a shared machine;
// noise_passes is the coat's time in full-screen 1024² noise passes measured before and after
// (noise_pass_ms), the yardstick, steadier still.
//   herd_coat_bench --benchmark_out=coats.json --benchmark_out_format=json
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>
#include <squish.h>

#include "herd/anim/horse.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/coat_encoder.hpp"
#include "herd/render/context.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/random.hpp"
#include "herd/systems/recipe.hpp"
#include "noise_yardstick.hpp"

namespace {

using namespace herd;
using namespace herd::render;

constexpr std::uint64_t kRunSeed = 20261212;
constexpr int kRolls = 20;

// One GL context, resource manager, horse and set of rolls for the whole run.
struct Coats {
  StderrLogger logger{LogLevel::warning};
  SteadyClock clock;
  std::unique_ptr<Context> context;
  std::unique_ptr<ResourceManager> resources;
  anim::Model horse;
  std::vector<TextureVariation> rolls;

  static Coats& get() {
    static Coats coats;
    return coats;
  }

 private:
  Coats() {
    auto created = create_headless_context(logger, ContextConfig{.debug = false, .prefer_device = true});
    auto recipe = systems::builtin_recipe();
    if (!created || !recipe) {
      std::fprintf(stderr, "herd coat bench: %s\n",
                   (!created ? created.error() : recipe.error()).message.c_str());
      std::exit(1);
    }
    context = std::move(created).value();
    resources = std::make_unique<ResourceManager>(clock, logger);
    horse = anim::build_horse();
    for (int i = 0; i < kRolls; ++i) {
      rolls.push_back(
          systems::roll_horse(*recipe, systems::horse_seed(kRunSeed, static_cast<std::uint64_t>(i))).texture);
    }
  }
};

// CPU time of every thread of the process (llvmpipe's rasterizer threads too): steadier than
// the wall clock on a shared machine.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void BM_ParadeCoat(benchmark::State& state) {
  Coats& c = Coats::get();
  const int size = static_cast<int>(state.range(0));
  const bool stepped = state.range(2) != 0;
  auto variator = TextureVariator::create(*c.resources, c.context->info(),
                                          {.mask_downscale = static_cast<int>(state.range(1))});
  if (!variator) {
    state.SkipWithError(variator.error().message.c_str());
    return;
  }
  auto prepared = variator->prepare(c.horse);
  if (!prepared) {
    state.SkipWithError(prepared.error().message.c_str());
    return;
  }
  // Warm-up: every roll once (llvmpipe compiles shader variants at first use; the pool fills).
  for (const TextureVariation& roll : c.rolls) {
    auto made = variator->generate(*prepared, roll, size, 1);
    if (!made) {
      state.SkipWithError(made.error().message.c_str());
      return;
    }
    c.resources->release(*made);
  }
  glFinish();
  std::size_t next = 0;
  double largest_step = 0.0;
  double steps = 0.0;
  std::uint64_t n = 0;
  const double noise_before = bench::noise_pass_ms(*c.resources);
  const double cpu_start = process_cpu_ms();
  const auto loop_start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const TextureVariation& roll = c.rolls[next];
    next = (next + 1) % c.rolls.size();
    if (!stepped) {
      auto made = variator->generate(*prepared, roll, size, 1);
      glFinish();
      if (!made) {
        state.SkipWithError(made.error().message.c_str());
        return;
      }
      c.resources->release(*made);
    } else {
      auto job = variator->begin(*prepared, roll, size, 1);
      if (!job) {
        state.SkipWithError(job.error().message.c_str());
        return;
      }
      while (!job->done()) {
        const auto start = std::chrono::steady_clock::now();
        if (!job->step()) {
          state.SkipWithError("a coat step failed");
          return;
        }
        glFinish();
        largest_step = std::max(largest_step, since(start));
      }
      steps += job->steps_total();
      c.resources->release(job->take());
    }
    ++n;
  }
  const double loop_ms = since(loop_start);
  state.counters["process_cpu_ms"] = n > 0 ? (process_cpu_ms() - cpu_start) / static_cast<double>(n) : 0.0;
  if (n > 0) {
    bench::report_noise_passes(state, loop_ms / static_cast<double>(n), noise_before,
                               bench::noise_pass_ms(*c.resources));
  }
  state.counters["variations_per_s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  std::array<double, variation_pass_count> pass_ms{};
  double shaded = 0.0;
  for (const TextureVariation& roll : c.rolls) {
    VariationStats stats;
    auto made = variator->generate(*prepared, roll, size, 1, &stats, true);
    if (!made) break;
    c.resources->release(*made);
    for (int p = 0; p < variation_pass_count; ++p) {
      pass_ms[p] += stats.milliseconds[p] / static_cast<double>(c.rolls.size());
    }
    shaded += static_cast<double>(stats.procedural_texels) / static_cast<double>(c.rolls.size());
  }
  for (int p = 0; p < variation_pass_count; ++p) {
    state.counters[std::string(to_string(static_cast<VariationPass>(p))) + "_ms"] = pass_ms[p];
  }
  state.counters["mask_texels"] = shaded;
  if (stepped && n > 0) {
    state.counters["steps_per_coat"] = steps / static_cast<double>(n);
    state.counters["largest_step_ms"] = largest_step;
  }
  c.resources->trim();
}

// size, mask downscale, stepped
BENCHMARK(BM_ParadeCoat)
    ->Args({512, 1, 0})
    ->Args({1024, 1, 0})
    ->Args({2048, 1, 0})
    ->Args({1024, 2, 0})
    ->Args({1024, 1, 1})
    ->Iterations(60)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Block compression of the parade's coats (issue 18): ms to encode a size² coat with its mip
// chain into a layer, and psnr_db, the colour's PSNR over the chart texels of level 0 (alpha
// 255 in the coat) decoded by GL against the uncompressed coat, all 20 coats' errors pooled.
// make_ms is a coat's making (generate(), glFinish) timed in the same run, encode_share the
// encoding's time over it (the target: at most 0.3 on llvmpipe). Formats: 1 herd's BC1 on the GPU, 2
// herd's BC7 (mode 6), 3 libsquish's BC1 (cluster fit, on the CPU, every level), the anchor herd's BC1 is
// held to.
void BM_CompressCoat(benchmark::State& state) {
  Coats& c = Coats::get();
  const int size = static_cast<int>(state.range(0));
  const int kind = static_cast<int>(state.range(1));
  const CoatFormat format = kind == 2 ? CoatFormat::bc7 : CoatFormat::bc1;
  auto variator = TextureVariator::create(*c.resources, c.context->info());
  auto encoder = CoatEncoder::create();
  if (!variator || !encoder) {
    state.SkipWithError("variator or encoder failed");
    return;
  }
  auto prepared = variator->prepare(c.horse);
  if (!prepared) {
    state.SkipWithError(prepared.error().message.c_str());
    return;
  }
  std::vector<TargetHandle> coats;
  double make_ms = 0.0;
  for (int round = 0; round < 2; ++round) {  // the first round compiles and fills the pool
    for (TargetHandle handle : coats) c.resources->release(handle);
    coats.clear();
    const auto start = std::chrono::steady_clock::now();
    for (const TextureVariation& roll : c.rolls) {
      auto made = variator->generate(*prepared, roll, size, 1);
      if (!made) {
        state.SkipWithError(made.error().message.c_str());
        return;
      }
      coats.push_back(*made);
    }
    glFinish();
    make_ms = since(start) / static_cast<double>(c.rolls.size());
  }
  const gl::Texture layer = create_coat_layers(size, format, 1);
  // The coats' texels, for libsquish and for the PSNR.
  std::vector<std::vector<anim::Image>> chains;
  for (TargetHandle handle : coats) {
    std::vector<anim::Image>& chain = chains.emplace_back();
    for (int level = 0; level < mip_levels(size); ++level) {
      auto read = read_texture(c.resources->get(handle)->texture, 4, level);
      if (!read) {
        state.SkipWithError(read.error().message.c_str());
        return;
      }
      chain.push_back(std::move(read).value());
    }
  }
  std::vector<std::uint8_t> squished;
  const auto encode = [&](std::size_t i) -> bool {
    if (kind != 3) {
      return encoder->encode(c.resources->get(coats[i])->texture, size, format, layer.id(), 0).has_value();
    }
    for (int level = 0; level < mip_levels(size); ++level) {
      const anim::Image& image = chains[i][static_cast<std::size_t>(level)];
      squished.resize(
          static_cast<std::size_t>(squish::GetStorageRequirements(image.width, image.height, squish::kDxt1)));
      squish::CompressImage(image.pixels.data(), image.width, image.height, squished.data(),
                            squish::kDxt1 | squish::kColourClusterFit);
      glCompressedTextureSubImage3D(layer.id(), level, 0, 0, 0, image.width, image.height, 1,
                                    GL_COMPRESSED_RGB_S3TC_DXT1_EXT, static_cast<GLsizei>(squished.size()),
                                    squished.data());
    }
    return true;
  };
  std::size_t next = 0;
  std::uint64_t n = 0;
  const auto loop_start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    ++n;
    if (!encode(next)) {
      state.SkipWithError("encoding failed");
      return;
    }
    glFinish();
    next = (next + 1) % coats.size();
  }
  const double encode_ms = n > 0 ? since(loop_start) / static_cast<double>(n) : 0.0;
  // Quality: every coat once more, level 0 decoded by GL.
  std::vector<anim::Image> decoded;
  std::vector<anim::Image> originals;
  for (std::size_t i = 0; i < coats.size(); ++i) {
    (void)encode(i);
    auto read = read_coat_layer(layer.id(), size, 0, 0);
    if (!read) {
      state.SkipWithError(read.error().message.c_str());
      return;
    }
    decoded.push_back(std::move(read).value());
    originals.push_back(chains[i][0]);
  }
  for (TargetHandle handle : coats) c.resources->release(handle);
  state.counters["psnr_db"] = chart_psnr(originals, decoded);
  state.counters["make_ms"] = make_ms;
  state.counters["bytes"] = static_cast<double>(coat_bytes(size, format));
  state.counters["encode_share"] = make_ms > 0.0 ? encode_ms / make_ms : 0.0;
  c.resources->trim();
}

// size, format (1 BC1, 2 BC7, 3 libsquish's BC1)
BENCHMARK(BM_CompressCoat)
    ->Args({1024, 1})
    ->Args({1024, 2})
    ->Args({1024, 3})
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
