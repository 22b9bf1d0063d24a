#include "herd/ecs/type_index.hpp"

#include <gtest/gtest.h>

namespace herd::ecs {
namespace {

struct first {};
struct second {};

TEST(TypeIndex, DistinctTypesGetDistinctIndices) {
  EXPECT_NE(internal::type_index<first>(), internal::type_index<second>());
}

TEST(TypeIndex, IsStableAndIgnoresQualifiers) {
  const auto index = internal::type_index<first>();
  EXPECT_EQ(internal::type_index<first>(), index);
  EXPECT_EQ(internal::type_index<const first>(), index);
  EXPECT_EQ(internal::type_index<first&>(), index);
  EXPECT_EQ(internal::type_index<const first&>(), index);
}

}  // namespace
}  // namespace herd::ecs
