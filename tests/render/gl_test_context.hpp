#pragma once
// A headless GL 4.5 context for render tests: created in SetUp, current for the whole test. The
// tests render for real (llvmpipe here); a missing context fails the test, it never skips it.

#include <gtest/gtest.h>

#include <memory>

#include "herd/render/context.hpp"
#include "herd/render/log.hpp"

namespace herd::render::testing {

/// Fixture with `context` (current) and `log` (every message it and the code under test logged).
class GlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto created = create_headless_context(log);
    ASSERT_TRUE(created.has_value()) << created.error().message;
    context = std::move(created).value();
  }
  void TearDown() override { context.reset(); }

  /// Messages at warning or above that the driver or the code under test produced.
  [[nodiscard]] std::size_t warnings() const { return log.count(LogLevel::warning); }

  MemoryLogger log;
  std::unique_ptr<Context> context;
};

}  // namespace herd::render::testing
