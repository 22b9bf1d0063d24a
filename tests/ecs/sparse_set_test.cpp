#include "herd/ecs/sparse_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

namespace herd::ecs {
namespace {

std::vector<entity> dense_of(const sparse_set& set) { return {set.begin(), set.end()}; }

TEST(SparseSet, StartsEmpty) {
  const sparse_set set;
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(set.size(), 0u);
  EXPECT_FALSE(set.contains(make_entity(0, 0)));
  EXPECT_EQ(set.find(make_entity(0, 0)), sparse_set::npos);
}

TEST(SparseSet, InsertsInDenseOrder) {
  sparse_set set;
  const entity a = make_entity(7, 0), b = make_entity(3, 1), c = make_entity(5000, 2);
  set.insert(a);
  set.insert(b);
  set.insert(c);
  EXPECT_EQ(set.size(), 3u);
  EXPECT_EQ(dense_of(set), (std::vector<entity>{a, b, c}));
  EXPECT_EQ(set.index(a), 0u);
  EXPECT_EQ(set.index(b), 1u);
  EXPECT_EQ(set.index(c), 2u);
  EXPECT_EQ(set.at(2), c);
}

TEST(SparseSet, ContainsChecksTheVersion) {
  sparse_set set;
  set.insert(make_entity(4, 2));
  EXPECT_TRUE(set.contains(make_entity(4, 2)));
  EXPECT_FALSE(set.contains(make_entity(4, 1)));
  EXPECT_FALSE(set.contains(make_entity(4, 3)));
  EXPECT_FALSE(set.contains(make_entity(5, 2)));
}

TEST(SparseSet, IsSafeOnAnyId) {
  sparse_set set;
  set.insert(make_entity(1, 0));
  EXPECT_FALSE(set.contains(null));
  EXPECT_FALSE(set.contains(make_entity(entity_traits::index_mask - 1, 0)));
  EXPECT_FALSE(set.contains(make_entity(sparse_set::page_size * 3, 0)));
  EXPECT_FALSE(set.remove(null));
  EXPECT_FALSE(set.remove(make_entity(1, 1)));
  EXPECT_EQ(set.size(), 1u);
}

TEST(SparseSet, NullIsNotFoundEvenWhenTheLastPageExists) {
  sparse_set set;
  // An index on the same sparse page as null's reserved index.
  const entity neighbour = make_entity(entity_traits::index_mask - 1, entity_traits::version_mask);
  set.insert(neighbour);
  EXPECT_TRUE(set.contains(neighbour));
  EXPECT_FALSE(set.contains(null));
}

TEST(SparseSet, RemoveSwapsTheLastIntoTheHole) {
  sparse_set set;
  const entity a = make_entity(0, 0), b = make_entity(1, 0), c = make_entity(2, 0), d = make_entity(3, 0);
  for (const entity e : {a, b, c, d}) set.insert(e);
  EXPECT_TRUE(set.remove(b));
  EXPECT_EQ(dense_of(set), (std::vector<entity>{a, d, c}));
  EXPECT_EQ(set.index(d), 1u);
  EXPECT_FALSE(set.contains(b));
  EXPECT_TRUE(set.remove(c));  // the last one: nothing moves
  EXPECT_EQ(dense_of(set), (std::vector<entity>{a, d}));
  EXPECT_FALSE(set.remove(c));
}

TEST(SparseSet, ReinsertsAfterRemoval) {
  sparse_set set;
  set.insert(make_entity(9, 0));
  set.remove(make_entity(9, 0));
  set.insert(make_entity(9, 1));
  EXPECT_TRUE(set.contains(make_entity(9, 1)));
  EXPECT_FALSE(set.contains(make_entity(9, 0)));
}

TEST(SparseSet, ClearEmptiesEverything) {
  sparse_set set;
  for (std::uint32_t i = 0; i < 100; ++i) set.insert(make_entity(i * 97, 0));
  set.clear();
  EXPECT_TRUE(set.empty());
  for (std::uint32_t i = 0; i < 100; ++i) EXPECT_FALSE(set.contains(make_entity(i * 97, 0)));
  set.insert(make_entity(97, 0));
  EXPECT_EQ(set.index(make_entity(97, 0)), 0u);
}

TEST(SparseSet, CountsStructuralChanges) {
  sparse_set set;
  const auto start = set.changes();
  set.insert(make_entity(1, 0));
  set.insert(make_entity(2, 0));
  EXPECT_EQ(set.changes(), start + 2);
  EXPECT_FALSE(set.remove(make_entity(3, 0)));  // nothing removed, nothing changed
  EXPECT_EQ(set.changes(), start + 2);
  set.remove(make_entity(1, 0));
  EXPECT_EQ(set.changes(), start + 3);
  set.clear();
  EXPECT_EQ(set.changes(), start + 4);
}

TEST(SparseSet, RemembersTheLowestPositionChanged) {
  sparse_set set;
  for (std::uint32_t i = 0; i < 10; ++i) set.insert(make_entity(i, 0));
  const auto mark = set.changes();
  EXPECT_EQ(set.lowest_change_since(mark), sparse_set::npos);
  set.remove(make_entity(7, 0));
  EXPECT_EQ(set.lowest_change_since(mark), 7u);
  set.insert(make_entity(20, 0));  // appended at position 9
  EXPECT_EQ(set.lowest_change_since(mark), 7u);
  set.remove(make_entity(2, 0));
  EXPECT_EQ(set.lowest_change_since(mark), 2u);
  const auto later = set.changes();
  set.insert(make_entity(21, 0));
  EXPECT_EQ(set.lowest_change_since(later), 9u);
  set.clear();
  EXPECT_EQ(set.lowest_change_since(later), 0u);
}

TEST(SparseSet, ForgetsPositionsBeyondTheLogAndSaysSo) {
  sparse_set set;
  const auto mark = set.changes();
  for (std::uint32_t i = 0; i < sparse_set::change_log_size + 1; ++i) set.insert(make_entity(100 + i, 0));
  // Every change appended (positions 0..8) but too many to remember: reported as position 0.
  EXPECT_EQ(set.lowest_change_since(mark), 0u);
  const auto recent = set.changes() - sparse_set::change_log_size;
  EXPECT_EQ(set.lowest_change_since(recent), 1u);
}

TEST(SparseSet, AlignedPrefixComparesDenseOrder) {
  sparse_set a, b;
  for (std::uint32_t i = 0; i < 200; ++i) a.insert(make_entity(i, 0));
  for (std::uint32_t i = 0; i < 150; ++i) b.insert(make_entity(i, 0));
  EXPECT_EQ(a.aligned_prefix(b), 150u);
  EXPECT_EQ(b.aligned_prefix(a), 150u);
  b.remove(make_entity(100, 0));  // 149 moves into position 100
  EXPECT_EQ(a.aligned_prefix(b), 100u);
  a.remove(make_entity(100, 0));  // 199 moves into position 100 of a
  EXPECT_EQ(a.aligned_prefix(b), 100u);
  sparse_set c;
  EXPECT_EQ(a.aligned_prefix(c), 0u);
  c.insert(make_entity(5, 0));
  EXPECT_EQ(a.aligned_prefix(c), 0u);
}

TEST(SparseSet, AlignedPrefixCacheFollowsChanges) {
  sparse_set a, b;
  for (std::uint32_t i = 0; i < 70; ++i) {
    a.insert(make_entity(i, 0));
    b.insert(make_entity(i, 0));
  }
  EXPECT_EQ(a.aligned_prefix(b), 70u);
  EXPECT_EQ(a.aligned_prefix(b), 70u);  // cached
  b.remove(make_entity(3, 0));
  EXPECT_EQ(a.aligned_prefix(b), 3u);
  a.remove(make_entity(3, 0));  // both moved 69 into position 3
  EXPECT_EQ(a.aligned_prefix(b), 69u);
  // More partners than cache entries: each answer still right.
  std::vector<sparse_set> others(6);
  for (std::size_t k = 0; k < others.size(); ++k) {
    for (std::uint32_t i = 0; i < k * 10; ++i) others[k].insert(a.at(i));
  }
  for (int round = 0; round < 3; ++round) {
    for (std::size_t k = 0; k < others.size(); ++k) EXPECT_EQ(a.aligned_prefix(others[k]), k * 10);
  }
}

TEST(SparseSet, RandomOperationsMatchAReferenceSet) {
  std::mt19937 rng(1234);
  sparse_set set;
  std::set<std::uint32_t> model;
  for (int step = 0; step < 20000; ++step) {
    const std::uint32_t index = std::uniform_int_distribution<std::uint32_t>(0, 20000)(rng);
    const entity e = make_entity(index, index % 7);
    if (rng() % 3 != 0) {
      if (!model.contains(index)) {
        set.insert(e);
        model.insert(index);
      }
    } else {
      EXPECT_EQ(set.remove(e), model.erase(index) == 1);
    }
  }
  ASSERT_EQ(set.size(), model.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    const entity e = set.at(i);
    EXPECT_TRUE(model.contains(to_index(e)));
    EXPECT_EQ(set.index(e), i);
  }
}

}  // namespace
}  // namespace herd::ecs
