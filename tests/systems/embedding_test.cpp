// Embedding (issue 5 §6): the systems run unchanged on a registry written here, with its own
// entity ids and storage (ordered maps keyed by scrambled ids, so it visits entities in an order
// unrelated to creation), and give bit-identical results to herd::ecs::Registry. The
// VariationSystem too, on the GPU: the same coats (bit for bit), made on the same frames.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <typeindex>
#include <unordered_map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_test_support.hpp"
#include "herd/ecs/concept.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/systems/simulation.hpp"
#include "herd/systems/variation_system.hpp"
#include "simulation_state.hpp"

namespace {

using namespace herd::systems;

/// A game's own registry: 64-bit ids, one std::map per component type.
class MapRegistry {
 public:
  using entity_type = std::uint64_t;

  template <class... Ts>
  class View {
   public:
    explicit View(MapRegistry* registry) : registry_(registry) {}
    template <class Fn>
    void each(Fn fn) const {
      auto& lead = registry_->pool<std::tuple_element_t<0, std::tuple<Ts...>>>();
      for (auto& [e, first] : lead) {
        if (registry_->all_of<Ts...>(e)) fn(e, registry_->get<Ts>(e)...);
      }
    }

   private:
    MapRegistry* registry_;
  };

  entity_type create() {
    // A scrambled id (odd multiplier: a bijection), so map order is unrelated to creation order.
    const entity_type e = (++counter_) * 0x9e3779b97f4a7c15ULL;
    alive_.insert(e);
    return e;
  }
  void destroy(entity_type e) {
    for (auto& [type, pool] : pools_) pool->erase(e);
    alive_.erase(e);
  }
  bool valid(entity_type e) const { return alive_.count(e) != 0; }

  template <class T, class... Args>
  T& emplace(entity_type e, Args&&... args) {
    return pool<T>().emplace(e, T{std::forward<Args>(args)...}).first->second;
  }
  template <class T>
  T& get(entity_type e) {
    return pool<T>().at(e);
  }
  template <class T>
  T* try_get(entity_type e) {
    auto& p = pool<T>();
    const auto it = p.find(e);
    return it == p.end() ? nullptr : &it->second;
  }
  template <class... Ts>
  std::size_t remove(entity_type e) {
    return (std::size_t{0} + ... + pool<Ts>().erase(e));
  }
  template <class... Ts>
  bool all_of(entity_type e) {
    return ((pool<Ts>().count(e) != 0) && ...);
  }
  template <class... Ts>
  View<Ts...> view() {
    return View<Ts...>(this);
  }

 private:
  struct PoolBase {
    virtual ~PoolBase() = default;
    virtual void erase(entity_type e) = 0;
  };
  template <class T>
  struct Pool : PoolBase {
    std::map<entity_type, T> items;
    void erase(entity_type e) override { items.erase(e); }
  };
  template <class T>
  std::map<entity_type, T>& pool() {
    auto& slot = pools_[std::type_index(typeid(T))];
    if (!slot) slot = std::make_unique<Pool<T>>();
    return static_cast<Pool<T>&>(*slot).items;
  }

  entity_type counter_ = 0;
  std::set<entity_type> alive_;
  std::unordered_map<std::type_index, std::unique_ptr<PoolBase>> pools_;
};

static_assert(herd::ecs::RegistryFor<MapRegistry, VariationComponent, SkinComponent, AnimationComponent,
                                     Transform, Movement>);

template <class R>
std::vector<std::uint32_t> visit_order(R& registry) {
  std::vector<std::uint32_t> slots;
  registry.template view<AnimationComponent>().each(
      [&](auto, AnimationComponent& a) { slots.push_back(a.slot); });
  return slots;
}

TEST(Embedding, SystemsGiveBitIdenticalResultsOnAnotherRegistry) {
  SceneConfig scene;
  scene.seed = 99;
  scene.start_z = -5.0f;
  scene.end_z = 5.0f;
  scene.lanes = 3;
  scene.spacing = 2.5f;
  Simulation ours = Simulation::create_builtin(scene).value();
  Simulation theirs = Simulation::create_builtin(scene).value();
  herd::ecs::Registry ecs_registry;
  MapRegistry map_registry;
  ours.spawn(ecs_registry, 15);
  theirs.spawn(map_registry, 15);
  // The two registries really walk the horses in different orders.
  ASSERT_NE(visit_order(ecs_registry), visit_order(map_registry));

  for (int frame = 0; frame < 500; ++frame) {
    ASSERT_TRUE(ours.step(ecs_registry, 0.1f));
    ASSERT_TRUE(theirs.step(map_registry, 0.1f));
    if (frame % 50 != 49) continue;
    const auto a = test_state::horse_states(ecs_registry, ours);
    const auto b = test_state::horse_states(map_registry, theirs);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].serial, b[i].serial) << "slot " << i << " frame " << frame;
      ASSERT_EQ(std::memcmp(&a[i].transform, &b[i].transform, sizeof(Transform)), 0) << "slot " << i;
      ASSERT_EQ(a[i].animation.phase, b[i].animation.phase);
      ASSERT_EQ(a[i].animation.rate, b[i].animation.rate);
      ASSERT_EQ(a[i].movement.speed, b[i].movement.speed);
    }
    const auto pa = ours.palettes();
    const auto pb = theirs.palettes();
    ASSERT_EQ(pa.size(), pb.size());
    ASSERT_EQ(std::memcmp(pa.data(), pb.data(), pa.size_bytes()), 0) << "palettes differ at frame " << frame;
    ASSERT_EQ(test_state::state_hash(ecs_registry, ours), test_state::state_hash(map_registry, theirs));
  }
  EXPECT_GT(ours.recycled(), 5u);
  EXPECT_EQ(ours.recycled(), theirs.recycled());
}

// The coats by slot: serial, state and a hash of the texture (0 for none).
struct Coat {
  std::uint64_t serial = 0;
  ComponentState state = ComponentState::pending;
  std::uint64_t texture = 0;
  friend bool operator==(const Coat&, const Coat&) = default;
};

class EmbeddingGpu : public gpu_test::GpuSystemsTest {
 protected:
  template <class R>
  std::vector<Coat> coats(R& registry, const Simulation& sim, const VariationSystem& variation) {
    std::vector<Coat> out(sim.horses());
    registry.template view<VariationComponent, AnimationComponent>().each(
        [&](auto, VariationComponent& v, AnimationComponent& a) {
          const herd::render::RenderTarget* texture = variation.texture(v.texture);
          out.at(a.slot) = Coat{v.serial, v.state, texture != nullptr ? texture_hash(texture->texture) : 0};
        });
    return out;
  }
};

TEST_F(EmbeddingGpu, TheVariationSystemMakesTheSameCoatsOnAnotherRegistry) {
  Simulation ours = gpu_test::make_simulation(gpu_test::short_scene(99));
  Simulation theirs = gpu_test::make_simulation(gpu_test::short_scene(99));
  herd::ecs::Registry ecs_registry;
  MapRegistry map_registry;
  ours.spawn(ecs_registry, 6);
  theirs.spawn(map_registry, 6);
  ASSERT_NE(visit_order(ecs_registry), visit_order(map_registry));
  auto ours_variation = make_variation(99, VariationBudget{2, 1000.0, 2});
  auto theirs_variation = make_variation(99, VariationBudget{2, 1000.0, 2});

  int textures_compared = 0;
  for (int frame = 0; frame < 80; ++frame) {
    ASSERT_TRUE(ours.step(ecs_registry, 0.8f));
    ASSERT_TRUE(theirs.step(map_registry, 0.8f));
    const VariationFrameStats a = ours_variation->update(ecs_registry, ours.next_serial());
    const VariationFrameStats b = theirs_variation->update(map_registry, theirs.next_serial());
    ASSERT_EQ(a.generated, b.generated) << "frame " << frame;
    ASSERT_EQ(a.pregenerated, b.pregenerated) << "frame " << frame;
    ASSERT_EQ(a.adopted_from_lookahead, b.adopted_from_lookahead) << "frame " << frame;
    ASSERT_EQ(a.failed, b.failed) << "frame " << frame;
    ASSERT_EQ(a.pending, b.pending) << "frame " << frame;
    clock.advance(std::chrono::milliseconds(16));
    if (frame % 20 != 19) continue;
    const std::vector<Coat> ca = coats(ecs_registry, ours, *ours_variation);
    const std::vector<Coat> cb = coats(map_registry, theirs, *theirs_variation);
    ASSERT_EQ(ca, cb) << "frame " << frame;
    for (const Coat& c : ca) textures_compared += c.texture != 0 ? 1 : 0;
  }
  EXPECT_GT(ours.recycled(), 5u);
  EXPECT_GT(textures_compared, 15);
  EXPECT_EQ(ours_variation->totals().lookahead_hits, theirs_variation->totals().lookahead_hits);
  EXPECT_GT(ours_variation->totals().lookahead_hits, 0u);
}

}  // namespace
