#include "herd/ecs/view.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "herd/ecs/registry.hpp"

namespace herd::ecs {
namespace {

// Components carry their entity's index so every call can check it got the right ones.
struct a_comp {
  std::uint32_t owner = 0;
};
struct b_comp {
  std::uint32_t owner = 0;
  float payload[5] = {};
};
struct c_comp {
  std::string owner;
};
struct tag {};

entity make_with(Registry& registry, bool a, bool b, bool c, bool t = false) {
  const entity e = registry.create();
  if (a) registry.emplace<a_comp>(e, to_index(e));
  if (b) registry.emplace<b_comp>(e, to_index(e));
  if (c) registry.emplace<c_comp>(e, std::to_string(to_index(e)));
  if (t) registry.emplace<tag>(e);
  return e;
}

TEST(View, VisitsEveryMatchingEntityOnce) {
  Registry registry;
  std::set<entity> expected;
  for (int i = 0; i < 300; ++i) {
    const bool a = i % 2 == 0, b = i % 3 == 0;
    const entity e = make_with(registry, a, b, false);
    if (a && b) expected.insert(e);
  }
  std::set<entity> seen;
  registry.view<a_comp, b_comp>().each([&](entity e, a_comp& a, b_comp& b) {
    EXPECT_TRUE(seen.insert(e).second);
    EXPECT_EQ(a.owner, to_index(e));
    EXPECT_EQ(b.owner, to_index(e));
  });
  EXPECT_EQ(seen, expected);
}

TEST(View, PassesOnlyComponentsWhenFnTakesNoEntity) {
  Registry registry;
  for (int i = 0; i < 10; ++i) make_with(registry, true, true, false);
  int calls = 0;
  registry.view<a_comp, b_comp>().each([&](a_comp& a, b_comp& b) {
    EXPECT_EQ(a.owner, b.owner);
    ++calls;
  });
  EXPECT_EQ(calls, 10);
}

TEST(View, WritesThroughReferences) {
  Registry registry;
  std::vector<entity> entities;
  entities.reserve(50);
  for (int i = 0; i < 50; ++i) entities.push_back(make_with(registry, true, true, false));
  registry.view<a_comp, b_comp>().each(
      [](a_comp& a, b_comp& b) { b.payload[0] = static_cast<float>(a.owner) * 2; });
  for (const entity e : entities)
    EXPECT_EQ(registry.get<b_comp>(e).payload[0], static_cast<float>(to_index(e)) * 2);
}

TEST(View, TagsFilterButAreNotPassed) {
  Registry registry;
  std::set<entity> expected;
  for (int i = 0; i < 40; ++i) {
    const entity e = make_with(registry, true, false, false, i % 4 == 0);
    if (i % 4 == 0) expected.insert(e);
  }
  std::set<entity> seen;
  registry.view<a_comp, tag>().each([&](entity e, a_comp& a) {
    EXPECT_EQ(a.owner, to_index(e));
    seen.insert(e);
  });
  EXPECT_EQ(seen, expected);
  std::set<entity> tagged;
  registry.view<tag>().each([&](entity e) { tagged.insert(e); });
  EXPECT_EQ(tagged, expected);
  int calls = 0;
  registry.view<tag>().each([&]() { ++calls; });
  EXPECT_EQ(calls, 10);
}

TEST(View, ConstViewsGiveConstReferences) {
  Registry registry;
  for (int i = 0; i < 5; ++i) make_with(registry, true, true, false);
  const Registry& read_only = registry;
  int calls = 0;
  read_only.view<a_comp, b_comp>().each([&](entity, const a_comp& a, const b_comp& b) {
    EXPECT_EQ(a.owner, b.owner);
    ++calls;
  });
  EXPECT_EQ(calls, 5);
  read_only.view<a_comp>().each(
      [](auto& a) -> void { static_assert(std::is_const_v<std::remove_reference_t<decltype(a)>>); });
  registry.view<const a_comp, b_comp>().each([](auto& a, auto& b) -> void {
    static_assert(std::is_const_v<std::remove_reference_t<decltype(a)>>);
    static_assert(!std::is_const_v<std::remove_reference_t<decltype(b)>>);
  });
  static_assert(std::is_same_v<decltype(read_only.view<a_comp>()), view<const a_comp>>);
}

TEST(View, OverTypesNoEntityHas) {
  Registry registry;
  for (int i = 0; i < 20; ++i) make_with(registry, true, false, false);
  int calls = 0;
  registry.view<b_comp>().each([&](b_comp&) { ++calls; });
  registry.view<a_comp, c_comp>().each([&](a_comp&, c_comp&) { ++calls; });
  const Registry& read_only = registry;
  struct never_used {
    int x;
  };
  read_only.view<never_used>().each([&](const never_used&) { ++calls; });  // no pool at all
  read_only.view<a_comp, never_used>().each([&](const a_comp&, const never_used&) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(registry.view<b_comp>().size_hint(), 0u);
  EXPECT_EQ(read_only.view<never_used>().size_hint(), 0u);
  EXPECT_FALSE(read_only.view<never_used>().contains(make_entity(0, 0)));
  view<a_comp> empty;
  empty.each([&](a_comp&) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(View, SizeHintAndContains) {
  Registry registry;
  const entity both = make_with(registry, true, true, false);
  const entity only_a = make_with(registry, true, false, false);
  make_with(registry, true, false, false);
  const auto v = registry.view<a_comp, b_comp>();
  EXPECT_EQ(v.size_hint(), 1u);
  EXPECT_TRUE(v.contains(both));
  EXPECT_FALSE(v.contains(only_a));
  EXPECT_FALSE(v.contains(null));
}

TEST(View, AlignedAndUnalignedPoolsGiveTheSameResult) {
  Registry registry;
  std::vector<entity> entities;
  entities.reserve(1000);
  for (int i = 0; i < 1000; ++i) entities.push_back(make_with(registry, true, true, true));
  auto collect = [&] {
    std::map<entity, int> seen;
    registry.view<a_comp, b_comp, c_comp>().each([&](entity e, a_comp& a, b_comp& b, c_comp& c) {
      ++seen[e];
      EXPECT_EQ(a.owner, to_index(e));
      EXPECT_EQ(b.owner, to_index(e));
      EXPECT_EQ(c.owner, std::to_string(to_index(e)));
    });
    return seen;
  };
  EXPECT_EQ(collect().size(), 1000u);  // fully aligned
  // Break the alignment in the middle of one pool: remove and re-add b on some entities.
  for (int i = 100; i < 1000; i += 7) {
    registry.remove<b_comp>(entities[static_cast<std::size_t>(i)]);
    registry.emplace<b_comp>(entities[static_cast<std::size_t>(i)],
                             to_index(entities[static_cast<std::size_t>(i)]));
  }
  auto seen = collect();
  EXPECT_EQ(seen.size(), 1000u);
  for (const auto& [e, times] : seen) EXPECT_EQ(times, 1);
  // Destroying the same entities everywhere keeps the pools aligned.
  for (int i = 0; i < 1000; i += 3) registry.destroy(entities[static_cast<std::size_t>(i)]);
  seen = collect();
  EXPECT_EQ(seen.size(), 666u);
  for (const auto& [e, times] : seen) {
    EXPECT_EQ(times, 1);
    EXPECT_TRUE(registry.valid(e));
  }
}

TEST(View, TheSmallestPoolLeads) {
  Registry registry;
  std::set<entity> expected;
  for (int i = 0; i < 500; ++i) {
    const entity e = make_with(registry, true, i % 10 == 0, true);
    if (i % 10 == 0) expected.insert(e);
  }
  for (int order = 0; order < 3; ++order) {
    std::set<entity> seen;
    auto record = [&](entity e, auto&...) { EXPECT_TRUE(seen.insert(e).second); };
    if (order == 0) registry.view<a_comp, b_comp, c_comp>().each(record);
    if (order == 1) registry.view<b_comp, c_comp, a_comp>().each(record);
    if (order == 2) registry.view<c_comp, a_comp, b_comp>().each(record);
    EXPECT_EQ(seen, expected);
  }
}

// Destroys or strips the current entity on a pattern; every matching entity must be visited
// exactly once.
void check_mutation_of_current(Registry& registry, std::mt19937& rng, int mode) {
  std::set<entity> expected;
  registry.view<a_comp, b_comp, c_comp>().each(
      [&](entity e, a_comp&, b_comp&, c_comp&) { expected.insert(e); });
  std::map<entity, int> seen;
  registry.view<a_comp, b_comp, c_comp>().each([&](entity e, a_comp& a, b_comp& b, c_comp& c) {
    ++seen[e];
    ASSERT_EQ(a.owner, to_index(e));
    ASSERT_EQ(b.owner, to_index(e));
    ASSERT_EQ(c.owner, std::to_string(to_index(e)));
    const unsigned roll = rng() % 6;
    if (mode == 0 || roll == 0) {
      registry.destroy(e);
    } else if (roll == 1) {
      registry.remove<a_comp>(e);
    } else if (roll == 2) {
      registry.remove<b_comp>(e);
    } else if (roll == 3) {
      registry.remove<c_comp, a_comp>(e);
    }
  });
  EXPECT_EQ(seen.size(), expected.size());
  for (const auto& [e, times] : seen) {
    EXPECT_EQ(times, 1);
    EXPECT_TRUE(expected.contains(e));
  }
}

TEST(View, DestroyingTheCurrentEntityIsSafeOnAlignedPools) {
  std::mt19937 rng(1);
  Registry registry;
  for (int i = 0; i < 2000; ++i) make_with(registry, true, true, true);
  check_mutation_of_current(registry, rng, 0);
  EXPECT_EQ(registry.alive(), 0u);
  EXPECT_EQ(registry.count<a_comp>(), 0u);
}

TEST(View, DestroyingTheCurrentEntityIsSafeOnUnalignedPools) {
  std::mt19937 rng(2);
  Registry registry;
  for (int i = 0; i < 2000; ++i) make_with(registry, true, i % 3 != 0, true);
  for (int i = 0; i < 500; ++i) make_with(registry, false, true, true);  // b longer than the view
  const std::size_t matching = registry.view<a_comp, b_comp, c_comp>().size_hint();
  ASSERT_GT(matching, 0u);
  check_mutation_of_current(registry, rng, 0);
  EXPECT_EQ(registry.count<a_comp>(), 2000u - 1333u);
}

TEST(View, MutatingTheCurrentEntityWhenTheLeadIsAPrefixOfLongerPools) {
  // a = the first 1000 entities, b and c hold them at the same positions and 500 more behind:
  // the whole lead is aligned, and each swap-and-pop pulls one of the extra entities into the
  // hole in b and c.
  for (int mode = 0; mode < 2; ++mode) {
    std::mt19937 rng(static_cast<unsigned>(30 + mode));
    Registry registry;
    for (int i = 0; i < 1000; ++i) make_with(registry, true, true, true);
    for (int i = 0; i < 500; ++i) make_with(registry, false, true, true);
    check_mutation_of_current(registry, rng, mode);
    check_mutation_of_current(registry, rng, 1);
  }
}

TEST(View, MutatingTheCurrentEntityWithAnAlignedPrefixAndAShuffledTail) {
  std::mt19937 rng(77);
  Registry registry;
  std::vector<entity> entities;
  entities.reserve(1200);
  for (int i = 0; i < 1200; ++i) entities.push_back(make_with(registry, true, true, true));
  for (int i = 1000; i < 1200; i += 2) {
    const entity e = entities[static_cast<std::size_t>(i)];
    registry.remove<c_comp>(e);
    registry.emplace<c_comp>(e, std::to_string(to_index(e)));
  }
  check_mutation_of_current(registry, rng, 1);
  check_mutation_of_current(registry, rng, 1);
  check_mutation_of_current(registry, rng, 0);
  int left = 0;
  registry.view<a_comp, b_comp, c_comp>().each([&](a_comp&, b_comp&, c_comp&) { ++left; });
  EXPECT_EQ(left, 0);
}

TEST(View, RemovingComponentsOfTheCurrentEntityIsSafe) {
  for (unsigned seed = 10; seed < 16; ++seed) {
    std::mt19937 rng(seed);
    Registry registry;
    std::vector<entity> entities;
    for (int i = 0; i < 1500; ++i) {
      const unsigned shape = rng() % 4;
      entities.push_back(make_with(registry, shape != 1, shape != 2, true));
    }
    // Shuffle the dense order of one pool in part so some runs start unaligned.
    if (seed % 2 == 0) {
      for (int i = 0; i < 300; ++i) {
        const entity e = entities[rng() % entities.size()];
        if (registry.remove<c_comp>(e) == 1) registry.emplace<c_comp>(e, std::to_string(to_index(e)));
      }
    }
    check_mutation_of_current(registry, rng, 1);
    check_mutation_of_current(registry, rng, 1);
  }
}

TEST(View, CreatingAndEmplacingDuringEachIsSafe) {
  Registry registry;
  std::set<entity> expected;
  for (int i = 0; i < 300; ++i) expected.insert(make_with(registry, true, true, true));
  std::set<entity> seen;
  registry.view<a_comp, b_comp, c_comp>().each([&](entity e, a_comp& a, b_comp&, c_comp&) {
    ASSERT_EQ(a.owner, to_index(e));
    seen.insert(e);
    // New entities join the pools behind the walk (and make them reallocate): not visited.
    for (int k = 0; k < 3; ++k) make_with(registry, true, true, true);
  });
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(registry.count<a_comp>(), 1200u);
}

TEST(View, AnEntityGainingTheMissingComponentLaterInTheWalkIsVisited) {
  Registry registry;
  // c = [x, y] is the smallest pool and leads, walked backwards: y first. While visiting y, x
  // gains the b it lacked, so x is visited after it.
  const entity x = make_with(registry, true, false, true);
  const entity y = make_with(registry, true, true, true);
  make_with(registry, true, true, false);
  make_with(registry, true, true, false);
  std::vector<entity> seen;
  registry.view<a_comp, b_comp, c_comp>().each([&](entity e, a_comp&, b_comp&, c_comp&) {
    seen.push_back(e);
    if (e == y) registry.emplace<b_comp>(x, to_index(x));
  });
  EXPECT_EQ(seen, (std::vector<entity>{y, x}));
}

TEST(View, DestroyingOtherEntitiesStaysMemorySafe) {
  // Not a supported pattern (entities may be skipped or visited twice), but it must not read
  // freed or destroyed components: every call must get a live entity's own components.
  std::mt19937 rng(99);
  Registry registry;
  std::vector<entity> entities;
  entities.reserve(1000);
  for (int i = 0; i < 1000; ++i) entities.push_back(make_with(registry, true, true, true));
  registry.view<a_comp, b_comp, c_comp>().each([&](entity e, a_comp& a, b_comp& b, c_comp& c) {
    ASSERT_TRUE(registry.valid(e));
    ASSERT_EQ(a.owner, to_index(e));
    ASSERT_EQ(b.owner, to_index(e));
    ASSERT_EQ(c.owner, std::to_string(to_index(e)));
    for (int k = 0; k < 2; ++k) {
      const entity other = entities[rng() % entities.size()];
      if (other != e && registry.valid(other)) registry.destroy(other);
    }
  });
  int calls = 0;
  registry.view<a_comp, b_comp, c_comp>().each([&](entity e, a_comp&, b_comp&, c_comp&) {
    ++calls;
    if (calls == 10) registry.clear();
    EXPECT_LE(calls, 10);
    static_cast<void>(e);
  });
}

TEST(View, NestedViewsOverTheSamePools) {
  Registry registry;
  for (int i = 0; i < 30; ++i) make_with(registry, true, true, false);
  int pairs = 0;
  registry.view<a_comp, b_comp>().each([&](entity outer, a_comp&, b_comp&) {
    registry.view<a_comp, b_comp>().each([&](entity inner, a_comp&, b_comp&) {
      if (inner != outer) ++pairs;
    });
  });
  EXPECT_EQ(pairs, 30 * 29);
}

TEST(View, RandomMutationsDuringEachAgainstAModel) {
  std::mt19937 rng(424242);
  Registry registry;
  for (int round = 0; round < 40; ++round) {
    // Random structure: new entities with random shapes, some destroyed, some reshuffled.
    for (int i = 0; i < 200; ++i) {
      const unsigned shape = rng() % 8;
      make_with(registry, shape & 1, (shape & 2) != 0 || shape == 0, (shape & 4) != 0 || shape == 0);
    }
    std::vector<entity> all;
    registry.view<c_comp>().each([&](entity e, c_comp&) { all.push_back(e); });
    for (int i = 0; i < 60 && !all.empty(); ++i) {
      const entity e = all[rng() % all.size()];
      if (!registry.valid(e)) continue;
      if (rng() % 2) {
        registry.destroy(e);
      } else if (registry.remove<a_comp>(e) == 1) {
        registry.emplace<a_comp>(e, to_index(e));
      }
    }
    check_mutation_of_current(registry, rng, 1);
  }
}

}  // namespace
}  // namespace herd::ecs
