// Contract violations abort with a message. This executable defines HERD_ECS_ENABLE_ASSERTS, so
// the checks are on in every build type (Release and the sanitizer build included).
#include "herd/ecs/assert.hpp"

#include <gtest/gtest.h>

#include "herd/ecs/registry.hpp"

namespace herd::ecs {
namespace {

struct position {
  float x = 0;
};

static_assert(HERD_ECS_ASSERTS_ON, "the ecs tests must be built with the contract checks on");

TEST(AssertDeathTest, GetOfAMissingComponent) {
  Registry registry;
  const entity e = registry.create();
  EXPECT_DEATH(static_cast<void>(registry.get<position>(e)), "get of a component the entity does not have");
  registry.emplace<position>(e);
  const entity other = registry.create();
  EXPECT_DEATH(static_cast<void>(registry.get<position>(other)),
               "get of a component the entity does not have");
}

TEST(AssertDeathTest, StaleEntities) {
  Registry registry;
  const entity e = registry.create();
  registry.emplace<position>(e);
  registry.destroy(e);
  EXPECT_DEATH(static_cast<void>(registry.get<position>(e)), "get on an invalid entity");
  EXPECT_DEATH(registry.emplace<position>(e), "emplace on an invalid entity");
  EXPECT_DEATH(registry.remove<position>(e), "remove on an invalid entity");
  EXPECT_DEATH(registry.destroy(e), "destroy of an invalid entity");
  EXPECT_DEATH(registry.emplace<position>(null), "emplace on an invalid entity");
}

TEST(AssertDeathTest, EmplaceTwice) {
  Registry registry;
  const entity e = registry.create();
  registry.emplace<position>(e);
  EXPECT_DEATH(registry.emplace<position>(e), "emplace of a component the entity already has");
}

TEST(AssertDeathTest, ContextGetOfAMissingObject) {
  Registry registry;
  EXPECT_DEATH(static_cast<void>(registry.ctx().get<position>()), "context has no object of this type");
}

TEST(AssertDeathTest, SetIndexOfAMissingEntity) {
  sparse_set set;
  EXPECT_DEATH(static_cast<void>(set.index(make_entity(1, 0))), "entity is not in the set");
  set.insert(make_entity(1, 0));
  EXPECT_DEATH(set.insert(make_entity(1, 0)), "entity inserted twice into a set");
}

TEST(Assert, SafeCallsDoNotAssertOnAnyId) {
  Registry registry;
  const entity e = registry.create();
  registry.destroy(e);
  for (const entity id : {e, null, make_entity(0xABCDE, 7), make_entity(0, 0)}) {
    EXPECT_FALSE(registry.valid(id));
    EXPECT_EQ(registry.try_get<position>(id), nullptr);
    EXPECT_FALSE(registry.all_of<position>(id));
    EXPECT_FALSE(registry.any_of<position>(id));
  }
}

}  // namespace
}  // namespace herd::ecs
