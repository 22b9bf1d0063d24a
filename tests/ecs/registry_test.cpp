#include "herd/ecs/registry.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "counting.hpp"

namespace herd::ecs {
namespace {

using testing::counting;

struct position {
  float x = 0;
};
struct velocity {
  float dx = 0, dy = 0;
};
struct tag {};

TEST(Registry, CreatesDistinctValidEntities) {
  Registry registry;
  const entity a = registry.create(), b = registry.create();
  EXPECT_NE(a, b);
  EXPECT_TRUE(registry.valid(a));
  EXPECT_TRUE(registry.valid(b));
  EXPECT_EQ(registry.alive(), 2u);
  EXPECT_EQ(to_version(a), 0u);
}

TEST(Registry, DestroyBumpsTheVersionAndRecyclesTheIndex) {
  Registry registry;
  const entity a = registry.create();
  registry.destroy(a);
  EXPECT_FALSE(registry.valid(a));
  EXPECT_EQ(registry.alive(), 0u);
  const entity b = registry.create();
  EXPECT_EQ(to_index(b), to_index(a));
  EXPECT_EQ(to_version(b), to_version(a) + 1);
  EXPECT_TRUE(registry.valid(b));
  EXPECT_FALSE(registry.valid(a));  // the stale handle stays stale
  EXPECT_EQ(registry.current(a), b);
}

TEST(Registry, RecyclesMostRecentlyFreedFirst) {
  Registry registry;
  std::vector<entity> entities(5);
  for (entity& e : entities) e = registry.create();
  registry.destroy(entities[1]);
  registry.destroy(entities[3]);
  EXPECT_EQ(to_index(registry.create()), 3u);
  EXPECT_EQ(to_index(registry.create()), 1u);
  EXPECT_EQ(to_index(registry.create()), 5u);
  EXPECT_EQ(registry.capacity_used(), 6u);
}

TEST(Registry, VersionsWrapAroundAfter4096Destroys) {
  Registry registry;
  const entity first = registry.create();
  entity e = first;
  for (int i = 0; i < 4095; ++i) {
    registry.destroy(e);
    e = registry.create();
    ASSERT_EQ(to_index(e), to_index(first));
    ASSERT_NE(e, first);
    ASSERT_FALSE(registry.valid(first));
  }
  EXPECT_EQ(to_version(e), 4095u);
  registry.destroy(e);
  const entity wrapped = registry.create();
  // Documented limit of 12-bit versions: after 4096 recyclings the first id is live again.
  EXPECT_EQ(to_version(wrapped), 0u);
  EXPECT_EQ(wrapped, first);
  EXPECT_TRUE(registry.valid(first));
  EXPECT_FALSE(registry.valid(e));
}

TEST(Registry, ValidIsSafeOnAnyId) {
  Registry registry;
  EXPECT_FALSE(registry.valid(null));
  EXPECT_FALSE(registry.valid(make_entity(0, 0)));
  const entity e = registry.create();
  EXPECT_FALSE(registry.valid(null));
  EXPECT_FALSE(registry.valid(make_entity(to_index(e), 1)));
  EXPECT_FALSE(registry.valid(make_entity(500000, 0)));
  EXPECT_FALSE(registry.valid(make_entity(entity_traits::index_mask, 0)));
  EXPECT_EQ(registry.current(make_entity(77, 0)), null);
}

TEST(Registry, FreeSlotsNeverLookValid) {
  Registry registry;
  std::vector<entity> entities(8);
  for (entity& e : entities) e = registry.create();
  for (const entity e : entities) registry.destroy(e);
  // A free slot stores the next free index in its index bits; no id may match it.
  for (std::uint32_t index = 0; index < 8; ++index) {
    for (std::uint32_t version = 0; version < 4; ++version) {
      EXPECT_FALSE(registry.valid(make_entity(index, version)));
    }
  }
}

TEST(Registry, EmplaceGetTryGetRemove) {
  Registry registry;
  const entity e = registry.create();
  position& p = registry.emplace<position>(e, 2.0f);
  EXPECT_EQ(p.x, 2.0f);
  registry.emplace<velocity>(e, 1.0f, -1.0f);
  EXPECT_EQ(registry.get<velocity>(e).dy, -1.0f);
  registry.get<position>(e).x = 5.0f;
  EXPECT_EQ(std::as_const(registry).get<position>(e).x, 5.0f);
  EXPECT_EQ(registry.try_get<position>(e), &registry.get<position>(e));
  EXPECT_EQ(registry.try_get<tag>(e), nullptr);
  EXPECT_EQ(registry.remove<position>(e), 1u);
  EXPECT_EQ(registry.remove<position>(e), 0u);
  EXPECT_EQ(registry.try_get<position>(e), nullptr);
  EXPECT_EQ((registry.remove<position, velocity, tag>(e)), 1u);
  EXPECT_TRUE(registry.valid(e));
}

TEST(Registry, EmplaceOrReplace) {
  Registry registry;
  const entity e = registry.create();
  registry.emplace_or_replace<position>(e, 1.0f);
  registry.emplace_or_replace<position>(e, 3.0f);
  EXPECT_EQ(registry.get<position>(e).x, 3.0f);
  EXPECT_EQ(registry.count<position>(), 1u);
}

TEST(Registry, TryGetIsSafeOnAnyId) {
  Registry registry;
  EXPECT_EQ(registry.try_get<position>(null), nullptr);  // no pool yet
  const entity e = registry.create();
  registry.emplace<position>(e);
  registry.destroy(e);
  const entity f = registry.create();  // same index, new version, no component
  EXPECT_EQ(registry.try_get<position>(e), nullptr);
  EXPECT_EQ(registry.try_get<position>(f), nullptr);
  EXPECT_EQ(registry.try_get<position>(null), nullptr);
  EXPECT_EQ(registry.try_get<position>(make_entity(999999, 3)), nullptr);
  EXPECT_EQ(std::as_const(registry).try_get<velocity>(f), nullptr);
}

TEST(Registry, AllOfAndAnyOf) {
  Registry registry;
  const entity e = registry.create();
  registry.emplace<position>(e);
  registry.emplace<tag>(e);
  EXPECT_TRUE(registry.all_of<position>(e));
  EXPECT_TRUE((registry.all_of<position, tag>(e)));
  EXPECT_FALSE((registry.all_of<position, velocity>(e)));
  EXPECT_TRUE((registry.any_of<velocity, tag>(e)));
  EXPECT_FALSE(registry.any_of<velocity>(e));
  EXPECT_FALSE(registry.all_of<position>(null));
  EXPECT_FALSE(registry.any_of<position>(make_entity(123456, 0)));
  registry.destroy(e);
  EXPECT_FALSE(registry.all_of<position>(e));
  EXPECT_FALSE((registry.any_of<position, tag>(e)));
}

TEST(Registry, DestroyRemovesEveryComponent) {
  Registry registry;
  const entity a = registry.create(), b = registry.create();
  registry.emplace<position>(a);
  registry.emplace<velocity>(a);
  registry.emplace<tag>(a);
  registry.emplace<position>(b);
  registry.destroy(a);
  EXPECT_EQ(registry.count<position>(), 1u);
  EXPECT_EQ(registry.count<velocity>(), 0u);
  EXPECT_EQ(registry.count<tag>(), 0u);
  const entity c = registry.create();  // recycles a's index
  EXPECT_FALSE((registry.any_of<position, velocity, tag>(c)));
}

TEST(Registry, Counts) {
  Registry registry;
  EXPECT_EQ(registry.count<position>(), 0u);
  EXPECT_EQ(std::as_const(registry).storage<position>(), nullptr);
  for (int i = 0; i < 10; ++i) {
    const entity e = registry.create();
    registry.emplace<position>(e);
    if (i % 2 == 0) registry.emplace<velocity>(e);
  }
  EXPECT_EQ(registry.alive(), 10u);
  EXPECT_EQ(registry.count<position>(), 10u);
  EXPECT_EQ(registry.count<velocity>(), 5u);
  EXPECT_EQ(registry.storage<velocity>().size(), 5u);
  ASSERT_NE(std::as_const(registry).storage<velocity>(), nullptr);
  EXPECT_EQ(std::as_const(registry).storage<velocity>()->size(), 5u);
}

TEST(Registry, ClearDestroysEverythingAndInvalidatesOldIds) {
  counting::reset();
  Registry registry;
  std::vector<entity> entities;
  for (int i = 0; i < 20; ++i) {
    entities.push_back(registry.create());
    registry.emplace<counting>(entities.back(), i);
  }
  registry.destroy(entities[4]);
  registry.clear();
  EXPECT_EQ(registry.alive(), 0u);
  EXPECT_EQ(registry.count<counting>(), 0u);
  EXPECT_EQ(counting::live, 0);
  for (const entity e : entities) EXPECT_FALSE(registry.valid(e));
  std::set<std::uint32_t> indices;
  for (int i = 0; i < 20; ++i) {
    const entity e = registry.create();
    EXPECT_TRUE(indices.insert(to_index(e)).second);
    EXPECT_LT(to_index(e), 20u);
    EXPECT_GE(to_version(e), 1u);
  }
  EXPECT_EQ(registry.capacity_used(), 20u);
}

TEST(Registry, ClearOfSomeTypesKeepsEntities) {
  Registry registry;
  const entity e = registry.create();
  registry.emplace<position>(e);
  registry.emplace<velocity>(e);
  registry.clear<position, tag>();
  EXPECT_TRUE(registry.valid(e));
  EXPECT_FALSE(registry.all_of<position>(e));
  EXPECT_TRUE(registry.all_of<velocity>(e));
}

TEST(Registry, ComponentsAreConstructedAndDestroyedOnce) {
  counting::reset();
  {
    Registry registry;
    std::vector<entity> entities;
    for (int i = 0; i < 500; ++i) {
      entities.push_back(registry.create());
      registry.emplace<counting>(entities.back(), i);
      registry.emplace<std::string>(entities.back(), std::to_string(i) + " and a tail longer than SSO");
      registry.emplace<std::unique_ptr<int>>(entities.back(), std::make_unique<int>(i));
    }
    EXPECT_EQ(counting::live, 500);
    for (int i = 0; i < 500; i += 2) registry.destroy(entities[static_cast<std::size_t>(i)]);
    EXPECT_EQ(counting::live, 250);
    for (int i = 1; i < 500; i += 4) registry.remove<counting>(entities[static_cast<std::size_t>(i)]);
    EXPECT_EQ(counting::live, 125);
    for (int i = 1; i < 500; i += 2) {
      const entity e = entities[static_cast<std::size_t>(i)];
      EXPECT_EQ(registry.get<std::string>(e), std::to_string(i) + " and a tail longer than SSO");
      EXPECT_EQ(*registry.get<std::unique_ptr<int>>(e), i);
      if (const counting* c = registry.try_get<counting>(e)) {
        EXPECT_EQ(c->value, i);
      }
    }
  }
  EXPECT_EQ(counting::live, 0);
}

TEST(Registry, IsMovable) {
  Registry registry;
  const entity e = registry.create();
  registry.emplace<position>(e, 4.0f);
  Registry moved = std::move(registry);
  EXPECT_TRUE(moved.valid(e));
  EXPECT_EQ(moved.get<position>(e).x, 4.0f);
  // The moved-from registry is empty and usable.
  EXPECT_EQ(registry.alive(), 0u);  // NOLINT(bugprone-use-after-move): the moved-from state is checked
  EXPECT_FALSE(registry.valid(e));
  const entity fresh = registry.create();
  EXPECT_TRUE(registry.valid(fresh));
  EXPECT_EQ(registry.try_get<position>(fresh), nullptr);
}

TEST(Registry, MoveAssignmentDestroysComponentsBeforeServices) {
  std::vector<std::string> log;
  struct service {
    std::vector<std::string>* log;
    ~service() { log->push_back("service"); }
  };
  struct component {
    std::vector<std::string>* log;
    component(std::vector<std::string>* l) : log(l) {}
    component(component&& other) noexcept : log(std::exchange(other.log, nullptr)) {}
    component& operator=(component&& other) noexcept {
      log = std::exchange(other.log, nullptr);
      return *this;
    }
    ~component() {
      if (log) log->push_back("component");
    }
  };
  Registry registry;
  registry.ctx().emplace<service>(&log);
  registry.emplace<component>(registry.create(), &log);
  Registry other;
  const entity e = other.create();
  other.emplace<position>(e, 1.0f);
  registry = std::move(other);
  EXPECT_EQ(log, (std::vector<std::string>{"component", "service"}));
  EXPECT_TRUE(registry.valid(e));
  EXPECT_EQ(registry.get<position>(e).x, 1.0f);
  EXPECT_EQ(registry.alive(), 1u);
  log.clear();
  {
    Registry scoped;
    scoped.ctx().emplace<service>(&log);
    scoped.emplace<component>(scoped.create(), &log);
  }
  EXPECT_EQ(log, (std::vector<std::string>{"component", "service"}));
}

TEST(Registry, EntityLimitThrows) {
  Registry registry;
  for (std::uint32_t i = 0; i < entity_traits::max_entities; ++i) static_cast<void>(registry.create());
  EXPECT_EQ(registry.alive(), entity_traits::max_entities);
  EXPECT_THROW(static_cast<void>(registry.create()), std::length_error);
  const entity last = make_entity(entity_traits::max_entities - 1, 0);
  ASSERT_TRUE(registry.valid(last));
  registry.destroy(last);
  EXPECT_EQ(to_index(registry.create()), entity_traits::max_entities - 1);
}

TEST(Registry, ContextHoldsPerWorldSingletons) {
  struct clock {
    double now = 0;
  };
  Registry registry;
  registry.ctx().emplace<clock>(1.5);
  EXPECT_TRUE(registry.ctx().contains<clock>());
  EXPECT_EQ(std::as_const(registry).ctx().get<clock>().now, 1.5);
}

// The reference model: every live entity and the components it should have.
struct model_entity {
  std::optional<int> number;
  std::optional<std::string> name;
  bool tagged = false;
};

TEST(Registry, RandomOperationsMatchAReferenceModel) {
  counting::reset();
  std::mt19937 rng(20261212);
  Registry registry;
  std::map<std::uint32_t, std::pair<entity, model_entity>> model;  // by index
  std::vector<entity> dead;
  auto pick = [&]() -> std::pair<entity, model_entity>& {
    auto it = model.begin();
    std::advance(it, static_cast<std::ptrdiff_t>(rng() % model.size()));
    return it->second;
  };
  for (int step = 0; step < 30000; ++step) {
    const unsigned op = rng() % 10;
    if (op < 3 || model.empty()) {
      const entity e = registry.create();
      ASSERT_FALSE(model.contains(to_index(e)));
      model[to_index(e)] = {e, {}};
    } else if (op == 3) {
      auto& [e, m] = pick();
      const entity gone = e;
      registry.destroy(gone);
      model.erase(to_index(gone));
      dead.push_back(gone);
    } else if (op == 4) {
      auto& [e, m] = pick();
      if (!m.number) {
        const int value = static_cast<int>(rng() % 1000);
        registry.emplace<counting>(e, value);
        m.number = value;
      } else {
        EXPECT_EQ(registry.remove<counting>(e), 1u);
        m.number.reset();
      }
    } else if (op == 5) {
      auto& [e, m] = pick();
      if (!m.name) {
        const std::string value = "name-" + std::to_string(rng() % 100000) + std::string(20, 'x');
        registry.emplace<std::string>(e, value);
        m.name = value;
      } else {
        EXPECT_EQ(registry.remove<std::string>(e), 1u);
        m.name.reset();
      }
    } else if (op == 6) {
      auto& [e, m] = pick();
      if (!m.tagged) {
        registry.emplace<tag>(e);
      } else {
        registry.remove<tag>(e);
      }
      m.tagged = !m.tagged;
    } else if (op == 7) {
      auto& [e, m] = pick();
      if (m.number) {
        registry.get<counting>(e).value += 1;
        *m.number += 1;
      }
    } else if (op == 8 && !dead.empty()) {
      const entity stale = dead[rng() % dead.size()];
      if (!model.contains(to_index(stale)) || model[to_index(stale)].first != stale) {
        EXPECT_FALSE(registry.valid(stale));
        EXPECT_EQ(registry.try_get<counting>(stale), nullptr);
        EXPECT_EQ(registry.try_get<std::string>(stale), nullptr);
        EXPECT_FALSE((registry.any_of<counting, std::string, tag>(stale)));
      }
    }
    if (step % 1000 == 999 || step == 29999) {
      ASSERT_EQ(registry.alive(), model.size());
      std::size_t numbers = 0, names = 0, tags = 0;
      for (const auto& [index, entry] : model) {
        const auto& [e, m] = entry;
        ASSERT_TRUE(registry.valid(e));
        const counting* number = registry.try_get<counting>(e);
        ASSERT_EQ(number != nullptr, m.number.has_value());
        if (number) {
          EXPECT_EQ(number->value, *m.number);
        }
        const std::string* name = registry.try_get<std::string>(e);
        ASSERT_EQ(name != nullptr, m.name.has_value());
        if (name) {
          EXPECT_EQ(*name, *m.name);
        }
        EXPECT_EQ(registry.all_of<tag>(e), m.tagged);
        numbers += m.number.has_value();
        names += m.name.has_value();
        tags += m.tagged;
      }
      EXPECT_EQ(registry.count<counting>(), numbers);
      EXPECT_EQ(registry.count<std::string>(), names);
      EXPECT_EQ(registry.count<tag>(), tags);
      EXPECT_EQ(counting::live, static_cast<int>(numbers));
      // Views agree with the model too.
      std::set<std::uint32_t> expected, seen;
      for (const auto& [index, entry] : model) {
        if (entry.second.number && entry.second.name) expected.insert(index);
      }
      registry.view<counting, std::string>().each([&](entity e, counting& c, std::string& s) {
        EXPECT_TRUE(seen.insert(to_index(e)).second);
        EXPECT_EQ(c.value, *model[to_index(e)].second.number);
        EXPECT_EQ(s, *model[to_index(e)].second.name);
      });
      EXPECT_EQ(seen, expected);
    }
  }
}

}  // namespace
}  // namespace herd::ecs
