// herd::ecs benchmarks. Each reports items_per_second with items = entities touched, so
// ns/entity = 1e9 / items_per_second (Google Benchmark rates use CPU time). Names are matched by
// scripts: iterate, iterate_partial, create_destroy_3, create_destroy_0; the extra ones
// (plain_arrays_baseline, each_with_entity, first_use_*) contain none of those words.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

#include "herd/ecs/registry.hpp"

namespace {

constexpr std::size_t entity_count = 1'000'000;

struct position {
  float x, y, z;
};
struct velocity {
  float x, y, z;
};
struct payload {
  float data[8];
};
static_assert(sizeof(position) == 12 && sizeof(velocity) == 12 && sizeof(payload) == 32);

void populate(herd::ecs::Registry& registry, bool partial) {
  for (std::size_t i = 0; i < entity_count; ++i) {
    const auto e = registry.create();
    const float f = static_cast<float>(i);
    registry.emplace<position>(e, f, 0.0f, -f);
    registry.emplace<velocity>(e, 1.0f, 0.5f, 0.25f);
    if (!partial || i % 2 == 0) registry.emplace<payload>(e);
  }
}

template <class Fn>
void run_iterate(benchmark::State& state, bool partial, Fn&& fn) {
  herd::ecs::Registry registry;
  populate(registry, partial);
  auto view = registry.view<position, velocity, payload>();
  std::size_t touched = 0;
  for (auto _ : state) {
    view.each(fn);
    benchmark::ClobberMemory();
    touched += view.size_hint();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(touched));
}

// position += velocity * dt over every entity (all three components on all of them).
void iterate(benchmark::State& state) {
  constexpr float dt = 1.0f / 60.0f;
  run_iterate(state, false, [](position& p, const velocity& v, payload&) {
    p.x += v.x * dt;
    p.y += v.y * dt;
    p.z += v.z * dt;
  });
}

// The same with the entity passed too (the form systems use to reach other components).
void each_with_entity(benchmark::State& state) {
  constexpr float dt = 1.0f / 60.0f;
  run_iterate(state, false, [](herd::ecs::entity, position& p, const velocity& v, payload&) {
    p.x += v.x * dt;
    p.y += v.y * dt;
    p.z += v.z * dt;
  });
}

// The payload only on every other entity: 500,000 matches, the pools are not aligned.
void iterate_partial(benchmark::State& state) {
  constexpr float dt = 1.0f / 60.0f;
  run_iterate(state, true, [](position& p, const velocity& v, payload&) {
    p.x += v.x * dt;
    p.y += v.y * dt;
    p.z += v.z * dt;
  });
}

// The bound for iterate: the same update over plain arrays, no ECS at all. iterate close to this
// means the view costs nothing beyond the memory traffic (12 B read + 12 B written of position,
// 12 B read of velocity per entity; the payload is not read).
void plain_arrays_baseline(benchmark::State& state) {
  constexpr float dt = 1.0f / 60.0f;
  std::vector<position> positions(entity_count);
  std::vector<velocity> velocities(entity_count, velocity{1.0f, 0.5f, 0.25f});
  std::vector<payload> payloads(entity_count);
  benchmark::DoNotOptimize(payloads.data());
  for (auto _ : state) {
    position* p = positions.data();
    const velocity* v = velocities.data();
    for (std::size_t i = entity_count; i-- > 0;) {
      p[i].x += v[i].x * dt;
      p[i].y += v[i].y * dt;
      p[i].z += v[i].z * dt;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * entity_count));
}

void fill_3(herd::ecs::Registry& registry, std::vector<herd::ecs::entity>& entities) {
  for (auto& e : entities) {
    e = registry.create();
    registry.emplace<position>(e, 0.0f, 0.0f, 0.0f);
    registry.emplace<velocity>(e, 1.0f, 1.0f, 1.0f);
    registry.emplace<payload>(e);
  }
}

void fill_0(herd::ecs::Registry& registry, std::vector<herd::ecs::entity>& entities) {
  for (auto& e : entities) e = registry.create();
}

void destroy_all(herd::ecs::Registry& registry, const std::vector<herd::ecs::entity>& entities) {
  for (const auto e : entities) registry.destroy(e);
}

// Create 1M entities with the three components, then destroy them all. Steady state: one
// untimed round first, so the pools have grown to size and the timing is the registry's work,
// not the operating system's first touch of ~100 MB (first_use_3 measures that case).
void create_destroy_3(benchmark::State& state) {
  herd::ecs::Registry registry;
  std::vector<herd::ecs::entity> entities(entity_count);
  fill_3(registry, entities);
  destroy_all(registry, entities);
  for (auto _ : state) {
    fill_3(registry, entities);
    destroy_all(registry, entities);
    benchmark::DoNotOptimize(registry.alive());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * entity_count));
}

// Create and destroy 1M bare entities (steady state, as above).
void create_destroy_0(benchmark::State& state) {
  herd::ecs::Registry registry;
  std::vector<herd::ecs::entity> entities(entity_count);
  fill_0(registry, entities);
  destroy_all(registry, entities);
  for (auto _ : state) {
    fill_0(registry, entities);
    destroy_all(registry, entities);
    benchmark::DoNotOptimize(registry.alive());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * entity_count));
}

// The same work on a fresh registry every time: includes growing the pools and the page faults
// of their first use, and freeing everything at the end.
void first_use_3(benchmark::State& state) {
  std::vector<herd::ecs::entity> entities(entity_count);
  for (auto _ : state) {
    herd::ecs::Registry registry;
    fill_3(registry, entities);
    destroy_all(registry, entities);
    benchmark::DoNotOptimize(registry.alive());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * entity_count));
}

void first_use_0(benchmark::State& state) {
  std::vector<herd::ecs::entity> entities(entity_count);
  for (auto _ : state) {
    herd::ecs::Registry registry;
    fill_0(registry, entities);
    destroy_all(registry, entities);
    benchmark::DoNotOptimize(registry.alive());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * entity_count));
}

}  // namespace

BENCHMARK(plain_arrays_baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(iterate)->Unit(benchmark::kMillisecond);
BENCHMARK(each_with_entity)->Unit(benchmark::kMillisecond);
BENCHMARK(iterate_partial)->Unit(benchmark::kMillisecond);
BENCHMARK(create_destroy_3)->Unit(benchmark::kMillisecond);
BENCHMARK(create_destroy_0)->Unit(benchmark::kMillisecond);
BENCHMARK(first_use_3)->Unit(benchmark::kMillisecond);
BENCHMARK(first_use_0)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
