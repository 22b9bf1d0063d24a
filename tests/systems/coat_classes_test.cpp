// Coat size classes (issue 18 §2): the job's choice with its hysteresis and capacities, and the
// budget's plan.
#include "herd/systems/coat_classes.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace herd::systems {
namespace {

struct Classes {
  std::vector<int> sizes{1024, 512, 256, 128};
  std::vector<int> capacities{10, 10, 10, 10};
  std::vector<float> px;
  std::vector<std::uint8_t> visible, previous, classes;
  std::vector<std::uint32_t> order;

  std::vector<std::uint8_t> run(std::vector<float> screen, std::vector<std::uint8_t> before = {},
                                std::vector<std::uint8_t> seen = {}) {
    px = std::move(screen);
    previous = before.empty() ? std::vector<std::uint8_t>(px.size(), no_coat_class) : std::move(before);
    visible = seen.empty() ? std::vector<std::uint8_t>(px.size(), 1) : std::move(seen);
    classes.assign(px.size(), 0);
    order.assign(px.size(), 0);
    CoatClassJob job{sizes, capacities, 2.0f, 0.8f, px, visible, previous, order, classes};
    EXPECT_TRUE(job.run());
    return classes;
  }
};

TEST(CoatClassJob, NearerHorsesGetLargerCoats) {
  Classes c;
  // Diameters of 600, 300, 100, 20 px want coats of 1200, 600, 200, 40 texels.
  EXPECT_EQ(c.run({600.0f, 300.0f, 100.0f, 20.0f}), (std::vector<std::uint8_t>{0, 0, 2, 3}));
  EXPECT_EQ(c.run({200.0f}), std::vector<std::uint8_t>{1}) << "400 texels: the 512 class";
  EXPECT_EQ(c.run({2000.0f}), std::vector<std::uint8_t>{0}) << "beyond the largest: the largest";
}

TEST(CoatClassJob, HysteresisHoldsAHorseOnItsClassWithinTheBand) {
  Classes c;
  // 240 px needs 480 texels: the 512 class. On 512 already it stays there; on 1024 it keeps 1024
  // (512 · 0.8 = 410 < 480), and steps down only once 512 · 0.8 covers the need (≤ 204 px).
  EXPECT_EQ(c.run({240.0f}, {1}), std::vector<std::uint8_t>{1});
  EXPECT_EQ(c.run({240.0f}, {0}), std::vector<std::uint8_t>{0});
  EXPECT_EQ(c.run({204.0f}, {0}), std::vector<std::uint8_t>{1});
  // Going larger is at once: 260 px needs 520 texels, more than the 512 class.
  EXPECT_EQ(c.run({260.0f}, {1}), std::vector<std::uint8_t>{0});
  // Several classes down in one step when the band allows it.
  EXPECT_EQ(c.run({10.0f}, {0}), std::vector<std::uint8_t>{3});
}

TEST(CoatClassJob, AFullClassSendsTheFarthestDownFirst) {
  Classes c;
  c.capacities = {2, 1, 10, 10};
  // Four horses all near enough for 1024: the two largest on screen keep it, the next takes the
  // 512 class, the farthest the 256 class.
  EXPECT_EQ(c.run({500.0f, 800.0f, 700.0f, 600.0f}), (std::vector<std::uint8_t>{2, 0, 0, 1}));
  // With no room anywhere the farthest have no class (the base coat).
  c.capacities = {1, 0, 0, 1};
  EXPECT_EQ(c.run({500.0f, 800.0f, 10.0f}), (std::vector<std::uint8_t>{3, 0, no_coat_class}));
}

TEST(CoatClassJob, HorsesOutOfViewKeepTheirClassAndArePlacedLast) {
  Classes c;
  c.capacities = {1, 10, 10, 10};
  // The unseen horse holds 1024 and would keep it, but the seen one is placed first and takes it.
  EXPECT_EQ(c.run({0.0f, 600.0f}, {0, 1}, {0, 1}), (std::vector<std::uint8_t>{1, 0}));
  // Alone, it keeps it; a new unseen horse goes to the smallest class.
  EXPECT_EQ(c.run({0.0f, 0.0f}, {0, no_coat_class}, {0, 0}), (std::vector<std::uint8_t>{0, 3}));
}

TEST(CoatClassJob, BadSpansAreRefused) {
  std::vector<int> sizes{512, 1024};  // not falling
  std::vector<int> capacities{1, 1};
  std::vector<float> px{1.0f};
  std::vector<std::uint8_t> one{1}, out{0};
  std::vector<std::uint32_t> order{0};
  CoatClassJob job{sizes, capacities, 2.0f, 0.8f, px, one, one, order, out};
  EXPECT_FALSE(job.run());
  sizes = {1024, 512};
  EXPECT_TRUE(job.run());
  job.coarsen_band = 0.0f;
  EXPECT_FALSE(job.validate());
  job.coarsen_band = 0.8f;
  job.classes = {};
  EXPECT_FALSE(job.validate());
}

TEST(CoatClasses, ThePlanSharesTheBudgetSmallestFirst) {
  constexpr std::uint64_t mib = 1u << 20;
  EXPECT_EQ(coat_class_sizes(1024), (std::vector<int>{1024, 512, 256, 128}));
  EXPECT_EQ(coat_class_sizes(64), (std::vector<int>{64, 32}));
  EXPECT_EQ(coat_class_sizes(16), std::vector<int>{16});
  const Result<CoatClassPlan> plan = plan_coat_classes(64 * mib, 100, 1024, render::CoatFormat::rgba8);
  ASSERT_TRUE(plan.has_value()) << plan.error().message;
  ASSERT_EQ(plan->capacities.size(), 4u);
  EXPECT_EQ(plan->capacities.back(), 100) << "every horse a 128² coat";
  EXPECT_LE(plan->bytes, 64 * mib);
  for (std::size_t k = 1; k < plan->capacities.size(); ++k)
    EXPECT_LE(plan->capacities[k - 1], plan->capacities[k]);
  EXPECT_EQ(coat_class_layers(2047, 2048), 2048);
  EXPECT_EQ(coat_class_layers(2048, 2048), 2050) << "a second array, with its base layer";
  EXPECT_FALSE(plan_coat_classes(64 * mib, 0, 1024, render::CoatFormat::rgba8).has_value());
  EXPECT_FALSE(plan_coat_classes(64 * mib, 10, 1000, render::CoatFormat::rgba8).has_value());
}

}  // namespace
}  // namespace herd::systems
