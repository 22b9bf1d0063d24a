// The herd's simulation without rendering: one frame (recycling with fresh rolls, shapes of the
// new horses, movement with lane spacing, phases and all skinning palettes) for 10,000 and
// 100,000 horses on herd::ecs::Registry, one core. The scene is sized for the herd (100 horses
// a lane, 3 m apart), so horses keep crossing the edge and being re-rolled during the run.
//
//   herd_systems_bench --benchmark_out=systems.json --benchmark_out_format=json
#include <cstdint>
#include <map>
#include <memory>
#include <utility>

#include <benchmark/benchmark.h>

#include "herd/ecs/registry.hpp"
#include "herd/systems/simulation.hpp"

namespace {

using namespace herd::systems;

constexpr float dt = 1.0f / 30.0f;

struct World {
  Simulation sim;
  herd::ecs::Registry registry;
};

SceneConfig scene_for(std::size_t horses) {
  SceneConfig scene;
  scene.seed = 20261212;
  scene.lanes = static_cast<std::uint32_t>(horses / 100);
  scene.spacing = 3.0f;
  scene.start_z = -150.0f;
  scene.end_z = 150.0f;
  scene.lane_width = 2.5f;
  return scene;
}

// Built once per size and reused (spawning rolls every horse from the recipe).
World& world(std::size_t horses) {
  static std::map<std::size_t, std::unique_ptr<World>> worlds;
  auto& w = worlds[horses];
  if (!w) {
    w = std::make_unique<World>(World{Simulation::create_builtin(scene_for(horses)).value(), {}});
    w->sim.spawn(w->registry, horses);
    benchmark::DoNotOptimize(w->sim.step(w->registry, dt));  // shapes of the spawned herd
  }
  return *w;
}

void BM_SimulationStep(benchmark::State& state) {
  World& w = world(static_cast<std::size_t>(state.range(0)));
  const std::uint64_t recycled_before = w.sim.recycled();
  for (auto _ : state) {
    herd::Status status = w.sim.step(w.registry, dt);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(w.sim.palettes().data());
  }
  state.counters["horses"] = static_cast<double>(state.range(0));
  state.counters["recycles_per_frame"] =
      static_cast<double>(w.sim.recycled() - recycled_before) / static_cast<double>(state.iterations());
  state.counters["ns_per_horse"] =
      benchmark::Counter(static_cast<double>(state.range(0)),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SimulationStep)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The systems one by one on the same herds, to show where a frame goes.
void BM_MovementSystem(benchmark::State& state) {
  World& w = world(static_cast<std::size_t>(state.range(0)));
  MovementSystem movement(w.sim.scene());
  for (auto _ : state) movement.update(w.registry, 0.0f);  // dt 0: the same work, nobody moves
}
BENCHMARK(BM_MovementSystem)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AnimationSystem(benchmark::State& state) {
  World& w = world(static_cast<std::size_t>(state.range(0)));
  const SimulationAssets& a = w.sim.assets();
  AnimationSystem animation(a.skeleton, a.baked, a.root_velocity);
  std::vector<glm::mat4> palettes(w.sim.palettes().size());
  for (auto _ : state) {
    animation.update(w.registry, dt, palettes);
    benchmark::DoNotOptimize(palettes.data());
  }
}
BENCHMARK(BM_AnimationSystem)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RecycleScan(benchmark::State& state) {
  World& w = world(static_cast<std::size_t>(state.range(0)));
  // A scene whose edge nobody reaches: the scan and sort work of RecycleSystem without rolls.
  SceneConfig far = w.sim.scene();
  far.end_z = 1e9f;
  RecycleSystem recycle(far, w.sim.roller(), w.sim.next_serial());
  for (auto _ : state) benchmark::DoNotOptimize(recycle.update(w.registry));
}
BENCHMARK(BM_RecycleScan)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RollAndShape(benchmark::State& state) {
  // One recycled horse's cost: a roll from the built-in recipe and its shape.
  World& w = world(10000);
  const SimulationAssets& a = w.sim.assets();
  std::uint64_t serial = 1u << 30;
  std::vector<herd::anim::Transform> scratch(48);
  VariationComponent variation;
  SkinComponent skin;
  skin.rest_translations.resize(48);
  skin.rest_scales.resize(48);
  for (auto _ : state) {
    assign_roll(w.sim.roller().roll(serial), serial, variation, skin);
    ++serial;
    const ShapeJob job{&a.skeleton,      &skin.modifier,  scratch, skin.rest_translations,
                       skin.rest_scales, &skin.locomotion};
    herd::Status status = job.run();
    benchmark::DoNotOptimize(status);
  }
}
BENCHMARK(BM_RollAndShape)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
