#include "herd/ecs/storage.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "counting.hpp"

namespace herd::ecs {
namespace {

using testing::counting;

struct point {
  float x = 0, y = 0;
};
struct tag {};

TEST(Storage, EmplacesAndGets) {
  storage<point> pool;
  const entity a = make_entity(3, 0), b = make_entity(1, 5);
  point& pa = pool.emplace(a, 1.0f, 2.0f);
  EXPECT_EQ(pa.x, 1.0f);
  pool.emplace(b, point{3.0f, 4.0f});
  EXPECT_EQ(pool.size(), 2u);
  EXPECT_EQ(pool.get(a).y, 2.0f);
  EXPECT_EQ(pool.get(b).x, 3.0f);
  pool.get(b).x = 9.0f;
  EXPECT_EQ(std::as_const(pool).get(b).x, 9.0f);
  EXPECT_EQ(pool.raw()[1].x, 9.0f);
  EXPECT_EQ(&pool.value_at(0), &pool.get(a));
}

TEST(Storage, AggregatesAreBuiltFromTheirMembers) {
  struct aggregate {
    int a;
    std::string b;
  };
  storage<aggregate> pool;
  pool.emplace(make_entity(0, 0), 4, std::string("four"));
  EXPECT_EQ(pool.get(make_entity(0, 0)).b, "four");
  EXPECT_EQ(internal::make_component<point>(5.0f).x, 5.0f);
}

TEST(Storage, TryGetIsSafeOnAnyId) {
  storage<point> pool;
  pool.emplace(make_entity(2, 1));
  EXPECT_NE(pool.try_get(make_entity(2, 1)), nullptr);
  EXPECT_EQ(pool.try_get(make_entity(2, 0)), nullptr);
  EXPECT_EQ(pool.try_get(make_entity(3, 1)), nullptr);
  EXPECT_EQ(pool.try_get(null), nullptr);
  EXPECT_EQ(std::as_const(pool).try_get(make_entity(900000, 0)), nullptr);
}

TEST(Storage, RemoveKeepsComponentsWithTheirEntities) {
  storage<int> pool;
  for (std::uint32_t i = 0; i < 10; ++i) pool.emplace(make_entity(i, 0), static_cast<int>(i) * 10);
  EXPECT_TRUE(pool.remove(make_entity(2, 0)));
  EXPECT_TRUE(pool.remove(make_entity(0, 0)));
  EXPECT_FALSE(pool.remove(make_entity(0, 0)));
  EXPECT_EQ(pool.size(), 8u);
  for (std::size_t i = 0; i < pool.size(); ++i) {
    EXPECT_EQ(pool.value_at(i), static_cast<int>(to_index(pool.at(i))) * 10);
  }
}

TEST(Storage, TagTypesStoreNoValues) {
  storage<tag> pool;
  static_assert(storage<tag>::is_tag);
  EXPECT_EQ(pool.raw(), nullptr);
  const entity a = make_entity(1, 0), b = make_entity(2, 0);
  tag& ta = pool.emplace(a);
  tag& tb = pool.emplace(b);
  EXPECT_EQ(&ta, &tb);  // one shared, stateless instance
  EXPECT_TRUE(pool.contains(a));
  EXPECT_NE(pool.try_get(b), nullptr);
  EXPECT_TRUE(pool.remove(a));
  EXPECT_FALSE(pool.contains(a));
  EXPECT_EQ(pool.try_get(a), nullptr);
  EXPECT_EQ(pool.size(), 1u);
  // A pool of tags costs no per-entity component memory: only the set and a few pointers.
  EXPECT_LE(sizeof(storage<tag>), sizeof(sparse_set) + 3 * sizeof(void*));
}

TEST(Storage, NonTrivialValuesLiveExactlyAsLongAsTheirEntities) {
  counting::reset();
  {
    storage<counting> pool;
    std::vector<entity> alive;
    for (std::uint32_t i = 0; i < 1000; ++i) {
      pool.emplace(make_entity(i, 0), static_cast<int>(i));
      alive.push_back(make_entity(i, 0));
      ASSERT_EQ(counting::live, static_cast<int>(pool.size()));
    }
    std::mt19937 rng(7);
    while (alive.size() > 300) {
      const std::size_t k = rng() % alive.size();
      ASSERT_TRUE(pool.remove(alive[k]));
      alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(k));
      ASSERT_EQ(counting::live, static_cast<int>(pool.size()));
    }
    for (const entity e : alive) EXPECT_EQ(pool.get(e).value, static_cast<int>(to_index(e)));
    pool.clear();
    EXPECT_EQ(counting::live, 0);
    pool.emplace(make_entity(5, 0), 5);
    EXPECT_EQ(counting::live, 1);
  }
  EXPECT_EQ(counting::live, 0);
}

TEST(Storage, StringsAndUniquePointersAreMovedNotLost) {
  storage<std::string> strings;
  storage<std::unique_ptr<int>> pointers;
  for (std::uint32_t i = 0; i < 200; ++i) {
    const entity e = make_entity(i, 0);
    strings.emplace(e, std::string(40, static_cast<char>('a' + i % 26)));  // past any small-string buffer
    pointers.emplace(e, std::make_unique<int>(static_cast<int>(i)));
  }
  for (std::uint32_t i = 0; i < 200; i += 3) {
    strings.remove(make_entity(i, 0));
    pointers.remove(make_entity(i, 0));
  }
  for (std::size_t k = 0; k < strings.size(); ++k) {
    const entity e = strings.at(k);
    EXPECT_EQ(strings.value_at(k), std::string(40, static_cast<char>('a' + to_index(e) % 26)));
    ASSERT_NE(pointers.get(e), nullptr);
    EXPECT_EQ(*pointers.get(e), static_cast<int>(to_index(e)));
  }
}

TEST(Storage, EmplaceBumpsTheChangeCounter) {
  storage<int> pool;
  const auto start = pool.changes();
  pool.emplace(make_entity(0, 0), 1);
  pool.remove(make_entity(0, 0));
  EXPECT_EQ(pool.changes(), start + 2);
}

}  // namespace
}  // namespace herd::ecs
