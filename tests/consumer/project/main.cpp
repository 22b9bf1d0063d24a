// Uses herd the way an outside project would: only public headers and exported targets.
#include <herd/ecs/registry.hpp>

#include <cstdio>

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
  std::puts("consumer: ok");
  return 0;
}
