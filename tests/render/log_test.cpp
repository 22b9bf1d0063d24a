#include "herd/render/log.hpp"

#include <gtest/gtest.h>

#include "herd/render/clock.hpp"

namespace herd::render {
namespace {

TEST(MemoryLogger, CountsByLevelAndText) {
  MemoryLogger log;
  log.log(LogLevel::debug, "one");
  log.log(LogLevel::warning, "two things");
  log.log(LogLevel::error, "three things");
  EXPECT_EQ(log.count(LogLevel::debug), 3u);
  EXPECT_EQ(log.count(LogLevel::warning), 2u);
  EXPECT_EQ(log.count(LogLevel::debug, "things"), 2u);
  EXPECT_EQ(log.count(LogLevel::error, "things"), 1u);
  ASSERT_EQ(log.entries().size(), 3u);
  EXPECT_EQ(log.entries()[1].message, "two things");
  log.clear();
  EXPECT_EQ(log.count(LogLevel::debug), 0u);
}

TEST(TeeLogger, SendsToBoth) {
  MemoryLogger a;
  MemoryLogger b;
  TeeLogger tee(a, b);
  tee.log(LogLevel::info, "x");
  EXPECT_EQ(a.count(LogLevel::info, "x"), 1u);
  EXPECT_EQ(b.count(LogLevel::info, "x"), 1u);
}

TEST(LogLevel, Names) {
  EXPECT_EQ(to_string(LogLevel::debug), "debug");
  EXPECT_EQ(to_string(LogLevel::info), "info");
  EXPECT_EQ(to_string(LogLevel::warning), "warning");
  EXPECT_EQ(to_string(LogLevel::error), "error");
}

TEST(ManualClock, MovesOnlyWhenTold) {
  ManualClock clock(Microseconds{10});
  EXPECT_EQ(clock.now(), Microseconds{10});
  clock.advance(Microseconds{5});
  EXPECT_EQ(clock.now(), Microseconds{15});
  clock.set(Microseconds{100});
  EXPECT_EQ(clock.now(), Microseconds{100});
}

TEST(SteadyClock, NeverGoesBackwards) {
  SteadyClock clock;
  const Microseconds a = clock.now();
  const Microseconds b = clock.now();
  EXPECT_LE(a, b);
}

}  // namespace
}  // namespace herd::render
