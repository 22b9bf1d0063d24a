#include "herd/ecs/context.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace herd::ecs {
namespace {

struct clock {
  double seconds = 0;
};
struct settings {
  std::string name;
  int horses = 0;
};

struct recorder {
  std::vector<int>* log;
  int id;
  recorder(std::vector<int>* l, int i) : log(l), id(i) {}
  ~recorder() { log->push_back(id); }
};
template <int N>
struct recorder_n : recorder {
  using recorder::recorder;
};

TEST(Context, EmplaceFindGetContainsErase) {
  context ctx;
  EXPECT_FALSE(ctx.contains<clock>());
  EXPECT_EQ(ctx.find<clock>(), nullptr);
  clock& c = ctx.emplace<clock>(2.5);
  EXPECT_EQ(c.seconds, 2.5);
  EXPECT_TRUE(ctx.contains<clock>());
  EXPECT_EQ(ctx.find<clock>(), &c);
  EXPECT_EQ(&ctx.get<clock>(), &c);
  EXPECT_EQ(std::as_const(ctx).get<clock>().seconds, 2.5);
  EXPECT_EQ(std::as_const(ctx).find<clock>(), &c);
  EXPECT_EQ(ctx.size(), 1u);
  EXPECT_TRUE(ctx.erase<clock>());
  EXPECT_FALSE(ctx.erase<clock>());
  EXPECT_FALSE(ctx.contains<clock>());
  EXPECT_EQ(ctx.size(), 0u);
}

TEST(Context, EmplaceKeepsAnExistingObject) {
  context ctx;
  ctx.emplace<settings>(std::string("first"), 3);
  settings& again = ctx.emplace<settings>(std::string("second"), 9);
  EXPECT_EQ(again.name, "first");
  settings& replaced = ctx.insert_or_assign(settings{"third", 4});
  EXPECT_EQ(replaced.name, "third");
  EXPECT_EQ(&replaced, &again);
  EXPECT_EQ(ctx.size(), 1u);
}

TEST(Context, OneObjectPerTypeAndTypesDoNotMix) {
  context ctx;
  ctx.emplace<clock>(1.0);
  ctx.emplace<settings>(std::string("herd"), 12);
  ctx.emplace<int>(7);
  EXPECT_EQ(ctx.get<clock>().seconds, 1.0);
  EXPECT_EQ(ctx.get<settings>().horses, 12);
  EXPECT_EQ(ctx.get<int>(), 7);
  EXPECT_EQ(ctx.size(), 3u);
  ctx.erase<settings>();
  EXPECT_EQ(ctx.get<int>(), 7);
  EXPECT_EQ(ctx.get<clock>().seconds, 1.0);
}

TEST(Context, DestroysNewestFirst) {
  std::vector<int> log;
  {
    context ctx;
    ctx.emplace<recorder_n<1>>(&log, 1);
    ctx.emplace<recorder_n<2>>(&log, 2);
    ctx.emplace<recorder_n<3>>(&log, 3);
  }
  EXPECT_EQ(log, (std::vector<int>{3, 2, 1}));
}

TEST(Context, MoveTransfersOwnership) {
  std::vector<int> log;
  context a;
  a.emplace<recorder_n<1>>(&log, 1);
  context b = std::move(a);
  EXPECT_TRUE(b.contains<recorder_n<1>>());
  context c;
  c.emplace<recorder_n<2>>(&log, 2);
  c = std::move(b);  // c's own object is destroyed, b's moves in
  EXPECT_EQ(log, (std::vector<int>{2}));
  EXPECT_TRUE(c.contains<recorder_n<1>>());
  c.clear();
  EXPECT_EQ(log, (std::vector<int>{2, 1}));
}

}  // namespace
}  // namespace herd::ecs
