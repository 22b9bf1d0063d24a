#include "herd/ecs/concept.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "herd/ecs/registry.hpp"

namespace herd::ecs {
namespace {

struct position {
  float x = 0;
};
struct velocity {
  float dx = 0;
};
struct frozen {};

static_assert(RegistryFor<Registry, position, velocity>);
static_assert(RegistryFor<Registry, position, velocity, frozen>);
static_assert(RegistryFor<Registry, std::string, std::unique_ptr<int>>);

// A system written only against the concept.
template <class R>
requires RegistryFor<R, position, velocity>
void integrate(R& registry, float dt) {
  registry.template view<position, velocity>().each(
      [dt](typename R::entity_type, position& p, velocity& v) { p.x += v.dx * dt; });
}

template <class R>
requires RegistryFor<R, position, velocity>
typename R::entity_type spawn(R& registry, float x, float dx) {
  const auto e = registry.create();
  registry.template emplace<position>(e, x);
  registry.template emplace<velocity>(e, dx);
  return e;
}

// A second, deliberately different registry (maps, 64-bit ids): the contract is all they share.
class map_registry {
 public:
  using entity_type = std::uint64_t;

  entity_type create() { return alive_.emplace_back(next_++); }
  void destroy(entity_type e) {
    std::erase(alive_, e);
    positions_.erase(e);
    velocities_.erase(e);
  }
  bool valid(entity_type e) const { return std::find(alive_.begin(), alive_.end(), e) != alive_.end(); }

  template <class T, class... Args>
  T& emplace(entity_type e, Args&&... args) {
    return table<T>()[e] = T{std::forward<Args>(args)...};
  }
  template <class T>
  T& get(entity_type e) {
    return table<T>().at(e);
  }
  template <class T>
  T* try_get(entity_type e) {
    auto it = table<T>().find(e);
    return it == table<T>().end() ? nullptr : &it->second;
  }
  template <class T>
  std::size_t remove(entity_type e) {
    return table<T>().erase(e);
  }
  template <class... Ts>
  bool all_of(entity_type e) {
    return (table<Ts>().contains(e) && ...);
  }

  template <class... Ts>
  struct view_type {
    map_registry* owner;
    template <class Fn>
    void each(Fn fn) {
      for (const entity_type e : owner->alive_) {
        if (owner->all_of<Ts...>(e)) fn(e, owner->get<Ts>(e)...);
      }
    }
  };
  template <class... Ts>
  view_type<Ts...> view() {
    return {this};
  }

 private:
  template <class T>
  std::map<entity_type, T>& table() {
    if constexpr (std::is_same_v<T, position>) {
      return positions_;
    } else {
      return velocities_;
    }
  }

  entity_type next_ = 1;
  std::vector<entity_type> alive_;
  std::map<entity_type, position> positions_;
  std::map<entity_type, velocity> velocities_;
};

static_assert(RegistryFor<map_registry, position, velocity>);

// Registries that miss part of the contract do not model it.
struct no_view {
  using entity_type = int;
  int create();
  void destroy(int);
  bool valid(int);
  template <class T, class... A>
  T& emplace(int, A&&...);
  template <class T>
  T& get(int);
  template <class T>
  T* try_get(int);
  template <class T>
  void remove(int);
  template <class... T>
  bool all_of(int);
};
static_assert(!RegistryFor<no_view, position>);
static_assert(RegistryFor<no_view>);  // the entity part alone is there

struct get_by_value : no_view {
  template <class T>
  T get(int);
  template <class... Ts>
  struct v {
    template <class F>
    void each(F);
  };
  template <class... Ts>
  v<Ts...> view();
};
static_assert(!RegistryFor<get_by_value, position>);

struct no_entity_type {
  int create();
};
static_assert(!RegistryFor<no_entity_type>);

template <class R>
float run_system(R& registry) {
  const auto a = spawn(registry, 1.0f, 2.0f);
  const auto b = spawn(registry, 10.0f, -1.0f);
  integrate(registry, 0.5f);
  integrate(registry, 0.5f);
  EXPECT_TRUE(registry.valid(a));
  EXPECT_NE(registry.template try_get<position>(b), nullptr);
  EXPECT_TRUE((registry.template all_of<position, velocity>(b)));
  registry.template remove<velocity>(b);
  integrate(registry, 1.0f);  // b no longer moves
  const float sum = registry.template get<position>(a).x + registry.template get<position>(b).x;
  registry.destroy(a);
  EXPECT_FALSE(registry.valid(a));
  return sum;
}

TEST(Concept, TheSameSystemRunsOnBothRegistries) {
  Registry herd_registry;
  map_registry other;
  const float ours = run_system(herd_registry);
  const float theirs = run_system(other);
  EXPECT_EQ(ours, theirs);
  EXPECT_FLOAT_EQ(ours, (1.0f + 2.0f + 2.0f) + (10.0f - 1.0f));
}

}  // namespace
}  // namespace herd::ecs
