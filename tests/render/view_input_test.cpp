#include <gtest/gtest.h>

#include "herd/render/window.hpp"

namespace herd::render {
namespace {

TEST(ViewInputTracker, DragsCountOnlyWhileTheLeftButtonIsDown) {
  ViewInputTracker tracker;
  tracker.cursor({10.0, 10.0});  // moving without the button: no drag
  tracker.button(true, {10.0, 10.0});
  tracker.cursor({14.0, 7.0});
  tracker.cursor({20.0, 5.0});
  tracker.button(false, {20.0, 5.0});
  tracker.cursor({100.0, 100.0});
  const ViewInput input = tracker.take();
  EXPECT_EQ(input.drag, glm::vec2(10.0f, -5.0f));
  EXPECT_EQ(input.scroll, 0.0f);
  EXPECT_FALSE(input.reset);
}

TEST(ViewInputTracker, TakeEmptiesItAndAHeldButtonDragsOn) {
  ViewInputTracker tracker;
  tracker.button(true, {0.0, 0.0});
  tracker.cursor({3.0, 0.0});
  tracker.scroll(1.0);
  tracker.scroll(0.5);
  tracker.reset();
  const ViewInput first = tracker.take();
  EXPECT_EQ(first.drag, glm::vec2(3.0f, 0.0f));
  EXPECT_EQ(first.scroll, 1.5f);
  EXPECT_TRUE(first.reset);
  const ViewInput empty = tracker.take();
  EXPECT_EQ(empty.drag, glm::vec2(0.0f));
  EXPECT_EQ(empty.scroll, 0.0f);
  EXPECT_FALSE(empty.reset);
  tracker.cursor({5.0, 1.0});  // still held from before the take
  EXPECT_EQ(tracker.take().drag, glm::vec2(2.0f, 1.0f));
}

}  // namespace
}  // namespace herd::render
