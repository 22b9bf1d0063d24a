// Includes every public header of herd::ecs in one translation unit (next to the generated
// one-header-only units): the headers must not clash and their inline code must link once.
#include "herd/ecs/assert.hpp"
#include "herd/ecs/concept.hpp"
#include "herd/ecs/context.hpp"
#include "herd/ecs/entity.hpp"
#include "herd/ecs/fwd.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/ecs/sparse_set.hpp"
#include "herd/ecs/storage.hpp"
#include "herd/ecs/type_index.hpp"
#include "herd/ecs/view.hpp"

#include <gtest/gtest.h>

namespace {

struct odr_component {
  int value = 0;
};

TEST(Odr, EveryHeaderTogether) {
  herd::ecs::Registry registry;
  const auto e = registry.create();
  registry.emplace<odr_component>(e, 3);
  int sum = 0;
  registry.view<odr_component>().each([&](odr_component& c) { sum += c.value; });
  EXPECT_EQ(sum, 3);
  // The same type gets the same index in every translation unit.
  EXPECT_EQ(herd::ecs::internal::type_index<odr_component>(),
            herd::ecs::internal::type_index<const odr_component>());
}

}  // namespace
