#pragma once
// Test helper: a simulation's whole state in slot order (independent of the order a registry
// visits entities in), and a hash of it with the palettes.

#include <cstdint>
#include <cstring>
#include <vector>

#include "herd/systems/simulation.hpp"

namespace herd::systems::test_state {

/// One horse's state, by palette slot.
struct HorseState {
  Transform transform;
  AnimationComponent animation;
  Movement movement;
  std::uint64_t serial = 0;
  std::uint64_t seed = 0;
  std::size_t subsystem = 0;
  float stride_scale = 0.0f;
};

template <class R>
std::vector<HorseState> horse_states(R& registry, const Simulation& sim) {
  std::vector<HorseState> states(sim.horses());
  registry.template view<VariationComponent, SkinComponent, AnimationComponent, Transform, Movement>().each(
      [&](auto, VariationComponent& v, SkinComponent& s, AnimationComponent& a, Transform& t, Movement& m) {
        states.at(a.slot) =
            HorseState{t, a, m, v.serial, v.seed, v.subsystem_index, s.locomotion.stride_scale};
      });
  return states;
}

inline void hash_bytes(std::uint64_t& h, const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
}

/// FNV-1a of every horse's transform, phase, numbers and of all palettes.
template <class R>
std::uint64_t state_hash(R& registry, const Simulation& sim) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const HorseState& s : horse_states(registry, sim)) {
    hash_bytes(h, &s.transform.position, sizeof s.transform.position);
    hash_bytes(h, &s.transform.heading, sizeof s.transform.heading);
    hash_bytes(h, &s.animation.phase, sizeof s.animation.phase);
    hash_bytes(h, &s.animation.rate, sizeof s.animation.rate);
    hash_bytes(h, &s.serial, sizeof s.serial);
    hash_bytes(h, &s.seed, sizeof s.seed);
    hash_bytes(h, &s.subsystem, sizeof s.subsystem);
    hash_bytes(h, &s.stride_scale, sizeof s.stride_scale);
  }
  const auto palettes = sim.palettes();
  hash_bytes(h, palettes.data(), palettes.size_bytes());
  return h;
}

}  // namespace herd::systems::test_state
