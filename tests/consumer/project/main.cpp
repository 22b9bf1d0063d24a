// Uses herd the way an outside project would: only public headers and exported targets.
#include <herd/ecs/registry.hpp>

#include <cstdio>

#ifdef HERD_CONSUMER_ALL_MODULES
#include <herd/anim/skeleton.hpp>
#include <herd/render/noise.hpp>
#include <herd/systems/random.hpp>
#endif

struct Position {
  float x = 0;
};

int main() {
  herd::ecs::Registry registry;
  auto entity = registry.create();
  registry.emplace<Position>(entity, 2.0f);
  float sum = 0;
  registry.view<Position>().each([&](Position& position) { sum += position.x; });
  if (sum != 2.0f || !registry.valid(entity)) {
    std::puts("consumer: herd::ecs did not behave");
    return 1;
  }
#ifdef HERD_CONSUMER_ALL_MODULES
  // One call into each compiled module, so their libraries and dependencies must link.
  herd::anim::RawSkeleton raw;
  raw.name = "stick";
  raw.joints.push_back({.name = "root"});
  auto skeleton = herd::anim::build_skeleton(raw);
  if (!skeleton || skeleton->num_joints() != 1) {
    std::puts("consumer: herd::anim did not behave");
    return 1;
  }
  const float noise = herd::render::simplex_noise(glm::vec3(0.3f, 0.2f, 0.1f));
  if (!(noise >= -1.0f && noise <= 1.0f) || herd::systems::horse_seed(1, 2) == herd::systems::horse_seed(1, 3)) {
    std::puts("consumer: herd::render or herd::systems did not behave");
    return 1;
  }
#endif
  std::puts("consumer: ok");
  return 0;
}
