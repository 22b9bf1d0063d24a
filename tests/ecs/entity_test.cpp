#include "herd/ecs/entity.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace herd::ecs {
namespace {

TEST(Entity, IsThirtyTwoBits) {
  static_assert(sizeof(entity) == 4);
  static_assert(entity_traits::index_bits + entity_traits::version_bits == 32);
  EXPECT_EQ(entity_traits::index_mask, 0xFFFFFu);
  EXPECT_EQ(entity_traits::version_mask, 0xFFFu);
}

TEST(Entity, SplitsIndexAndVersion) {
  const entity e = make_entity(12345, 67);
  EXPECT_EQ(to_index(e), 12345u);
  EXPECT_EQ(to_version(e), 67u);
  EXPECT_EQ(to_integral(e), 12345u | (67u << 20));
}

TEST(Entity, MasksOutOfRangeParts) {
  const entity e = make_entity(0x1FFFFFu, 0x1FFFu);
  EXPECT_EQ(to_index(e), 0xFFFFFu);
  EXPECT_EQ(to_version(e), 0xFFFu);
}

TEST(Entity, NextVersionWrapsAround) {
  EXPECT_EQ(next_version(0), 1u);
  EXPECT_EQ(next_version(4094), 4095u);
  EXPECT_EQ(next_version(4095), 0u);
}

TEST(Entity, NullHasTheReservedIndex) {
  EXPECT_EQ(to_integral(null), 0xFFFFFFFFu);
  EXPECT_EQ(to_index(null), entity_traits::index_mask);
  EXPECT_EQ(entity_traits::max_entities, entity_traits::index_mask);
  EXPECT_NE(make_entity(0, 0), null);
}

TEST(Entity, IsUsableInConstantExpressions) {
  constexpr entity e = make_entity(3, 4);
  static_assert(to_index(e) == 3 && to_version(e) == 4);
  SUCCEED();
}

}  // namespace
}  // namespace herd::ecs
