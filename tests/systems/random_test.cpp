#include "herd/systems/random.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace herd::systems {
namespace {

TEST(Random, Splitmix64MatchesReferenceOutputs) {
  // Reference outputs of Vigna's splitmix64.c for the state 0.
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(splitmix64(state), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(splitmix64(state), 0x06c45d188009454fULL);
}

TEST(Random, Xoshiro256StarStarMatchesReferenceOutputs) {
  // Reference outputs of xoshiro256** from the state {1, 2, 3, 4}.
  Rng rng = Rng::from_state({1, 2, 3, 4});
  EXPECT_EQ(rng.next_u64(), 11520ULL);
  EXPECT_EQ(rng.next_u64(), 0ULL);
  EXPECT_EQ(rng.next_u64(), 1509978240ULL);
  EXPECT_EQ(rng.next_u64(), 1215971899390074240ULL);
}

TEST(Random, Fnv1aMatchesReferenceHashes) {
  EXPECT_EQ(hash_string(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(hash_string("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(hash_string("foobar"), 0x85944171f73967e8ULL);
}

TEST(Random, SameSeedSameSequenceDifferentSeedDifferent) {
  Rng a(42);
  Rng b(42);
  Rng c(43);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differ += x != c.next_u64() ? 1 : 0;
  }
  EXPECT_EQ(differ, 100);
}

TEST(Random, HorseAndStreamSeedsArePinned) {
  // The determinism contract (README, "Determinism"): worked out by
  // tests/systems/determinism_golden.py from the documented formulas, not by this code. A change
  // to any of them changes every horse of every saved seed.
  EXPECT_EQ(horse_seed(1, 0), 0x83cd62b96d17d778ULL);
  EXPECT_EQ(horse_seed(5, 3), 0xcf09db39d6b7bcbaULL);
  EXPECT_EQ(horse_seed(0xffffffffffffffffULL, 12345), 0x6a8105af41e2dac2ULL);
  EXPECT_EQ(stream_seed(0x83cd62b96d17d778ULL, "/shape/tail"), 0x261d01addf5cc4ccULL);
  EXPECT_EQ(stream_seed(7, ""), 0xbe7e6d3fcecf3b31ULL);
  // The generator seeded by splitmix64 (its first output from seed 0).
  EXPECT_EQ(Rng(0).next_u64(), 0x99ec5f36cb75f2b4ULL);
}

TEST(Random, HorseSeedsAreDistinctAndDependOnTheRunSeed) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t serial = 0; serial < 1000; ++serial) seeds.insert(horse_seed(1, serial));
  for (std::uint64_t serial = 0; serial < 1000; ++serial) seeds.insert(horse_seed(2, serial));
  EXPECT_EQ(seeds.size(), 2000u);
  EXPECT_NE(stream_seed(5, "/shape/height"), stream_seed(5, "/shape/weight"));
}

TEST(Random, Uniform01RangeMeanAndVariance) {
  Rng rng(1);
  const int n = 100000;
  double sum = 0.0;
  double sum2 = 0.0;
  double lo = 1.0;
  double hi = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform01();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x;
    sum2 += x * x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - mean * mean, 1.0 / 12.0, 0.002);
  EXPECT_LT(lo, 0.001);
  EXPECT_GT(hi, 0.999);
}

TEST(Random, UniformMinMax) {
  Rng rng(2);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double x = rng.uniform(-3.0, 5.0);
    ASSERT_GE(x, -3.0);
    ASSERT_LT(x, 5.0);
    sum += x;
  }
  EXPECT_NEAR(sum / 100000, 1.0, 0.04);
}

TEST(Random, NormalMeanAndSd) {
  Rng rng(3);
  const int n = 100000;
  double sum = 0.0;
  double sum2 = 0.0;
  int within_one_sd = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(10.0, 2.0);
    sum += x;
    sum2 += x * x;
    within_one_sd += std::abs(x - 10.0) < 2.0 ? 1 : 0;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 10.0, 0.02);
  EXPECT_NEAR(sd, 2.0, 0.02);
  EXPECT_NEAR(static_cast<double>(within_one_sd) / n, 0.6827, 0.005);
}

TEST(Random, BernoulliRate) {
  Rng rng(4);
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += rng.bernoulli(0.25) ? 1 : 0;
  EXPECT_NEAR(hits / 100000.0, 0.25, 0.005);
  Rng never(5);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_FALSE(never.bernoulli(0.0));
    EXPECT_TRUE(never.bernoulli(1.0));
  }
}

TEST(Random, BoxMullerKnownValues) {
  // u1 = e^-2 gives radius 2; u2 = 1/8 is the angle π/4.
  const NormalPair a = box_muller(std::exp(-2.0), 0.125);
  EXPECT_NEAR(a.x1, std::numbers::sqrt2, 1e-14);
  EXPECT_NEAR(a.x2, std::numbers::sqrt2, 1e-14);
  const NormalPair b = box_muller(1.0, 0.3);
  EXPECT_EQ(b.x1, 0.0);
  EXPECT_EQ(b.x2, 0.0);
  const NormalPair c = box_muller(0.5, 0.25);  // radius √(2 ln 2), angle π/2
  EXPECT_NEAR(c.x1, 0.0, 1e-15);
  EXPECT_NEAR(c.x2, std::sqrt(2.0 * std::log(2.0)), 1e-14);
  const NormalPair d = box_muller(0.5, 0.5);
  EXPECT_NEAR(d.x1, -std::sqrt(2.0 * std::log(2.0)), 1e-14);
  EXPECT_NEAR(d.x2, 0.0, 1e-15);
}

TEST(Random, PortableMathAgreesWithLibm) {
  Rng rng(6);
  for (int i = 0; i < 20000; ++i) {
    const double u = rng.uniform01();
    const double x = 1.0 - u;  // (0, 1], like Box–Muller's u1
    EXPECT_NEAR(math::log(x), std::log(x), 4e-16 * std::max(1.0, std::abs(std::log(x))));
    const double angle = 2.0 * std::numbers::pi * u;
    EXPECT_NEAR(math::cos_2pi(u), std::cos(angle), 1e-15);
    EXPECT_NEAR(math::sin_2pi(u), std::sin(angle), 1e-15);
  }
  EXPECT_EQ(math::log(1.0), 0.0);
  EXPECT_NEAR(math::log(1e-300), std::log(1e-300), 1e-12);
  EXPECT_NEAR(math::log(0x1p-1074), std::log(0x1p-1074), 1e-12);  // the smallest subnormal
  EXPECT_NEAR(math::log(1e300), std::log(1e300), 1e-12);
  EXPECT_EQ(math::cos_2pi(0.0), 1.0);
  EXPECT_EQ(math::sin_2pi(0.0), 0.0);
}

TEST(Random, NormalDrawsAreFiniteEvenAtTheExtremes) {
  // The smallest u1 the generator produces is 2^-53: the radius stays finite (about 8.57).
  const NormalPair extreme = box_muller(0x1p-53, 0.0);
  EXPECT_TRUE(std::isfinite(extreme.x1));
  EXPECT_NEAR(extreme.x1, std::sqrt(-2.0 * std::log(0x1p-53)), 1e-12);
}

}  // namespace
}  // namespace herd::systems
