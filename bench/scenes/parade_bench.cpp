// The parade's frame time, headless at 1280x720 on whatever GL the machine has (llvmpipe here):
// one Parade::step() per iteration (simulation, texture work within the budget, the instanced
// draw and the frame read back, which waits for the GPU like a swap would), for 9, 100 and 1,000
// horses. Counters: median_ms and p99_ms of the iterations (FrameTimeHistogram, within 0.5 %),
// recycles and variations during the run, the coat size the parade chose for that crowd.
// BM_ParadeRecycling/9/S runs nine horses with the walk sped up so one is recycled every ~6
// frames, its coat made within the per-frame budget of S coat steps (0: whole coats, each within
// one frame; 2: the parade's default): p99_over_median is the hitch figure (target <= 1.5).
//
// The parades are built once per argument, outside the timing (the first herd's coats are made
// in Parade::create). llvmpipe is slow: pick iterations with --benchmark_min_time or keep the
// fixed ones below.
//   herd_scenes_bench --benchmark_out=scenes.json --benchmark_out_format=json
#include <compare>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "herd/render/log.hpp"
#include "parade.hpp"

namespace {

using herd::scenes::FrameTimeHistogram;
using herd::scenes::Parade;
using herd::scenes::ParadeOptions;

herd::render::StderrLogger logger(herd::render::LogLevel::warning);

// What a benchmark's parade is; one parade per distinct one, kept for the whole program.
struct BenchParade {
  int horses = 9;
  double time_scale = 1.0;
  int steps_per_frame = -1;  // -1: the default
  bool lod = true;
  herd::scenes::View view = herd::scenes::View::side;
  bool cull_palettes = true;
  auto operator<=>(const BenchParade&) const = default;
};

ParadeOptions bench_options(const BenchParade& b) {
  ParadeOptions options;
  options.display = herd::scenes::DisplayMode::headless;
  options.horses = b.horses;
  options.seed = 20261212;
  options.size = {1280, 720};
  options.time_scale = b.time_scale;
  if (b.steps_per_frame >= 0) options.budget.steps_per_frame = b.steps_per_frame;
  options.lod = b.lod;
  options.view = b.view;
  options.cull_palettes = b.cull_palettes;
  return options;
}

Parade* parade_for(const BenchParade& wanted) {
  static std::map<BenchParade, std::unique_ptr<Parade>> parades;
  auto& slot = parades[wanted];
  if (!slot) {
    auto created = Parade::create(bench_options(wanted), logger);
    if (!created) {
      std::fprintf(stderr, "parade_bench: %s\n", created.error().message.c_str());
      return nullptr;
    }
    slot = std::move(created).value();
    // A few frames first: the layer copies of the first coats and the first draws' shader work.
    for (int i = 0; i < 3; ++i) (void)slot->step();
  }
  return slot.get();
}

// Steps `parade` once per iteration and reports the frame times, their split and the counters;
// a parade that could not be created skips the benchmark.
void run_frames(benchmark::State& state, Parade* created) {
  if (created == nullptr) {
    state.SkipWithError("the parade could not be created");
    return;
  }
  Parade& parade = *created;
  FrameTimeHistogram frames, unread;  // whole frames; frames without their readback
  FrameTimeHistogram simulation, variation, render, palettes, select, submit, finish, readback;
  const herd::scenes::ParadeCounters before = parade.counters();
  for (auto _ : state) {
    herd::Result<herd::scenes::FrameTimings> step = parade.step();
    if (!step) {
      state.SkipWithError(step.error().message.c_str());
      return;
    }
    frames.add(step->total_ms);
    unread.add(step->total_ms - step->readback_ms);
    simulation.add(step->simulation_ms);
    variation.add(step->variation_ms);
    render.add(step->render_ms);
    palettes.add(step->palettes_ms);
    select.add(step->select_ms);
    submit.add(step->submit_ms);
    finish.add(step->finish_ms);
    readback.add(step->readback_ms);
  }
  // The split, medians: the simulation (of it, the phases and palettes), the coats, and the
  // drawing (coat adoption with culling and level choice, the draws as the CPU submits them,
  // the GPU finishing the frame, the readback of the frame).
  state.counters["simulation_ms"] = simulation.quantile(0.5);
  state.counters["palettes_ms"] = palettes.quantile(0.5);
  state.counters["variation_ms"] = variation.quantile(0.5);
  state.counters["render_ms"] = render.quantile(0.5);
  state.counters["select_ms"] = select.quantile(0.5);
  state.counters["submit_ms"] = submit.quantile(0.5);
  state.counters["finish_ms"] = finish.quantile(0.5);
  state.counters["readback_ms"] = readback.quantile(0.5);
  // Frame times without the readback (issue 17 §5 reports those).
  state.counters["unread_median_ms"] = unread.quantile(0.5);
  state.counters["unread_p99_ms"] = unread.quantile(0.99);
  const herd::scenes::ParadeCounters after = parade.counters();
  state.counters["horses"] = parade.options().horses;
  state.counters["texture_size"] = parade.options().texture_size;
  state.counters["median_ms"] = frames.quantile(0.5);
  state.counters["p99_ms"] = frames.quantile(0.99);
  state.counters["max_ms"] = frames.max();
  state.counters["p99_over_median"] = frames.quantile(0.99) / frames.quantile(0.5);
  state.counters["recycles"] = static_cast<double>(after.recycles - before.recycles);
  state.counters["lookahead_hits"] = static_cast<double>(after.lookahead_hits - before.lookahead_hits);
  state.counters["steps_per_frame"] = parade.options().budget.steps_per_frame;
  state.counters["variations"] =
      static_cast<double>(after.variations_generated - before.variations_generated);
  const herd::scenes::ParadeStats stats = parade.stats();
  state.counters["culled"] = static_cast<double>(stats.culled);
  state.counters["unposed"] = static_cast<double>(stats.unposed);
  double level_sum = 0.0;
  std::size_t drawn = 0;
  for (std::size_t level = 0; level < stats.drawn_per_level.size(); ++level) {
    level_sum += static_cast<double>(level * stats.drawn_per_level[level]);
    drawn += stats.drawn_per_level[level];
  }
  state.counters["mean_level"] = drawn > 0 ? level_sum / static_cast<double>(drawn) : 0.0;
}

void BM_ParadeFrame(benchmark::State& state) {
  run_frames(state, parade_for({.horses = static_cast<int>(state.range(0))}));
}
BENCHMARK(BM_ParadeFrame)->Arg(9)->Iterations(100)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ParadeFrame)->Arg(100)->Iterations(20)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ParadeFrame)->Arg(1000)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same parades drawing the full mesh for every horse (--no-lod), to compare in one run.
void BM_ParadeFrameNoLod(benchmark::State& state) {
  run_frames(state, parade_for({.horses = static_cast<int>(state.range(0)), .lod = false}));
}
BENCHMARK(BM_ParadeFrameNoLod)->Arg(9)->Iterations(100)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ParadeFrameNoLod)->Arg(100)->Iterations(20)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ParadeFrameNoLod)->Arg(1000)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();

// The field view (issue 17 §5): N horses over the plain, with levels of detail and without.
void BM_FieldFrame(benchmark::State& state) {
  run_frames(state,
             parade_for({.horses = static_cast<int>(state.range(0)), .view = herd::scenes::View::field}));
}
void BM_FieldFrameNoLod(benchmark::State& state) {
  run_frames(state, parade_for({.horses = static_cast<int>(state.range(0)),
                                .lod = false,
                                .view = herd::scenes::View::field}));
}
// The field view posing every horse every frame (no pose culling), for the palettes' share.
void BM_FieldFramePosingAll(benchmark::State& state) {
  run_frames(state, parade_for({.horses = static_cast<int>(state.range(0)),
                                .view = herd::scenes::View::field,
                                .cull_palettes = false}));
}
BENCHMARK(BM_FieldFrame)
    ->Arg(300)
    ->Arg(1000)
    ->Arg(3000)
    ->Arg(10000)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FieldFramePosingAll)
    ->Arg(1000)
    ->Arg(10000)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FieldFrameNoLod)
    ->Arg(300)
    ->Arg(1000)
    ->Arg(3000)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The walk at 20x (0.67 simulated seconds a frame): a horse crosses the 24 m scene in ~180
// frames, so with nine one is recycled about every 20 frames.
void BM_ParadeRecycling(benchmark::State& state) {
  run_frames(state, parade_for({.horses = static_cast<int>(state.range(0)),
                                .time_scale = 20.0,
                                .steps_per_frame = static_cast<int>(state.range(1))}));
}
BENCHMARK(BM_ParadeRecycling)
    ->Args({9, 0})
    ->Args({9, 1})
    ->Args({9, 2})
    ->Args({9, 3})
    ->Iterations(300)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
