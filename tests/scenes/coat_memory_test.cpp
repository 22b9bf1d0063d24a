#include "coat_memory.hpp"

#include <gtest/gtest.h>

namespace herd::scenes {
namespace {

constexpr std::uint64_t mib = 1u << 20;

TEST(CoatMemory, TheLargestCoatFollowsTheBaseCoat) {
  EXPECT_EQ(largest_coat_size(0, 1024), 1024);
  EXPECT_EQ(largest_coat_size(0, 4096), 1024);
  EXPECT_EQ(largest_coat_size(0, 256), 256);
  EXPECT_EQ(largest_coat_size(0, 16), min_auto_texture_size);
  EXPECT_EQ(largest_coat_size(128, 1024), 128) << "a requested size is kept";
}

// Nine horses in 512 MiB: every class holds all nine, and new coats are made at 1024².
TEST(CoatMemory, ASmallHerdKeepsFullSizeCoats) {
  const Result<ParadeCoats> coats = plan_parade_coats(1024, 9, 512 * mib, render::CoatFormat::rgba8);
  ASSERT_TRUE(coats.has_value()) << coats.error().message;
  EXPECT_EQ(coats->plan.sizes, (std::vector<int>{1024, 512, 256, 128}));
  EXPECT_EQ(coats->plan.capacities, (std::vector<int>{9, 9, 9, 9}));
  EXPECT_EQ(coats->initial_size, 1024);
  EXPECT_EQ(coats->first_slots, 9);
  ASSERT_EQ(coats->more.size(), 3u);
  EXPECT_EQ(coats->more[0].size, 512);
  EXPECT_EQ(coats->more[2].slots, 9);
}

// The field view's 10,000 unique horses within 1 GiB of BC1 coats (issue 18 §4): every horse has
// a coat of its own, the smallest class in arrays of at most coat_array_layers layers, and the
// arrays take no more than the budget.
TEST(CoatMemory, TenThousandHorsesFitOneGibibyteOfBc1Coats) {
  const Result<ParadeCoats> coats = plan_parade_coats(1024, 10000, 1024 * mib, render::CoatFormat::bc1);
  ASSERT_TRUE(coats.has_value()) << coats.error().message;
  EXPECT_EQ(coats->plan.capacities.back(), 10000);
  EXPECT_LE(coats->plan.bytes, 1024 * mib);
  EXPECT_GT(coats->plan.capacities.front(), 100) << "near horses keep 1024² coats";
  EXPECT_EQ(coats->initial_size, 128) << "only the smallest class holds every horse";
  std::uint64_t bytes = (coats->first_slots + 1ull) * render::coat_bytes(1024, render::CoatFormat::bc1);
  std::uint64_t slots = static_cast<std::uint64_t>(coats->first_slots);
  for (const render::CoatArrayConfig& array : coats->more) {
    EXPECT_LE(array.slots + 1, coat_array_layers);
    bytes += (array.slots + 1ull) * render::coat_bytes(array.size, render::CoatFormat::bc1);
    slots += static_cast<std::uint64_t>(array.slots);
  }
  EXPECT_EQ(bytes, coats->plan.bytes);
  std::uint64_t capacity = 0;
  for (int c : coats->plan.capacities) capacity += static_cast<std::uint64_t>(c);
  EXPECT_EQ(slots, capacity);
  EXPECT_LE(coats->more.size() + 1, render::max_coat_arrays);
}

// The same 1,001 horses within 512 MiB: RGBA8 leaves the larger classes fewer coats than BC1.
TEST(CoatMemory, CompressedCoatsKeepMoreLargeCoatsForTheSameBudget) {
  const Result<ParadeCoats> rgba8 = plan_parade_coats(1024, 1001, 512 * mib, render::CoatFormat::rgba8);
  const Result<ParadeCoats> bc1 = plan_parade_coats(1024, 1001, 512 * mib, render::CoatFormat::bc1);
  ASSERT_TRUE(rgba8 && bc1);
  EXPECT_EQ(rgba8->plan.capacities.back(), 1001);
  EXPECT_LT(rgba8->plan.capacities.front(), bc1->plan.capacities.front());
  EXPECT_LE(rgba8->plan.bytes, 512 * mib);
  EXPECT_LE(bc1->plan.bytes, 512 * mib);
}

TEST(CoatMemory, ABudgetBelowOneSmallCoatIsRefused) {
  const Result<ParadeCoats> none = plan_parade_coats(1024, 9, 10000, render::CoatFormat::bc1);
  ASSERT_FALSE(none.has_value());
  EXPECT_NE(none.error().message.find("texture budget: "), std::string::npos) << none.error().message;
  EXPECT_NE(none.error().message.find("holds no 128px bc1 coat"), std::string::npos) << none.error().message;
  // Two 128² BC1 coats (one a base layer) fit; the larger classes get nothing.
  const Result<ParadeCoats> one = plan_parade_coats(1024, 9, 2 * 10936, render::CoatFormat::bc1);
  ASSERT_TRUE(one.has_value()) << one.error().message;
  EXPECT_EQ(one->plan.sizes, std::vector<int>{128});
  EXPECT_EQ(one->plan.capacities, std::vector<int>{1});
  EXPECT_EQ(one->initial_size, 128);
}

TEST(CoatMemory, EveryClassBudgetHoldsEveryHorseInEveryClass) {
  const std::uint64_t budget = every_class_budget(1024, 9, render::CoatFormat::rgba8);
  const Result<ParadeCoats> coats = plan_parade_coats(1024, 9, budget, render::CoatFormat::rgba8);
  ASSERT_TRUE(coats.has_value());
  EXPECT_EQ(coats->plan.capacities, (std::vector<int>{9, 9, 9, 9}));
  EXPECT_EQ(coats->plan.bytes, budget);
}

}  // namespace
}  // namespace herd::scenes
