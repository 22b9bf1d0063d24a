#include "herd/systems/parameter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace herd::systems {
namespace {

Parameter make(std::string path, Rule rule) {
  Parameter p;
  p.path = std::move(path);
  p.rule = std::move(rule);
  return p;
}

struct Moments {
  double mean = 0.0;
  double sd = 0.0;
};

Moments moments(const std::vector<double>& xs) {
  double sum = 0.0;
  double sum2 = 0.0;
  for (const double x : xs) {
    sum += x;
    sum2 += x * x;
  }
  const double n = static_cast<double>(xs.size());
  return {sum / n, std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)))};
}

TEST(ParameterSet, FixedUniformNormalBernoulliOverManyHorses) {
  ParameterSet set;
  const ParameterId fixed = set.add(make("/fixed", Fixed{0.75}));
  const ParameterId uniform = set.add(make("/uniform", Uniform{-1.0, 3.0}));
  const ParameterId normal = set.add(make("/normal", Normal{1.5, 0.25}));
  const ParameterId flag = set.add(make("/flag", Bernoulli{0.3}));
  ASSERT_TRUE(set.resolve("test"));
  const int n = 100000;
  std::vector<double> u;
  std::vector<double> g;
  int hits = 0;
  for (int seed = 0; seed < n; ++seed) {
    const std::vector<double> v = set.roll(static_cast<std::uint64_t>(seed));
    ASSERT_EQ(v[fixed], 0.75);
    ASSERT_GE(v[uniform], -1.0);
    ASSERT_LT(v[uniform], 3.0);
    ASSERT_TRUE(v[flag] == 0.0 || v[flag] == 1.0);
    u.push_back(v[uniform]);
    g.push_back(v[normal]);
    hits += v[flag] == 1.0 ? 1 : 0;
  }
  const Moments mu = moments(u);
  EXPECT_NEAR(mu.mean, 1.0, 0.02);
  EXPECT_NEAR(mu.sd, 4.0 / std::sqrt(12.0), 0.01);
  const Moments mg = moments(g);
  EXPECT_NEAR(mg.mean, 1.5, 0.005);
  EXPECT_NEAR(mg.sd, 0.25, 0.005);
  EXPECT_NEAR(hits / static_cast<double>(n), 0.3, 0.005);
}

TEST(ParameterSet, SameSeedSameValuesDifferentSeedsDiffer) {
  ParameterSet set;
  set.add(make("/a", Uniform{0.0, 1.0}));
  set.add(make("/b", Normal{0.0, 1.0}));
  ASSERT_TRUE(set.resolve("test"));
  EXPECT_EQ(set.roll(99), set.roll(99));
  EXPECT_NE(set.roll(99), set.roll(100));
  // Two parameters with the same rule draw from different streams.
  ParameterSet twins;
  twins.add(make("/x", Uniform{0.0, 1.0}));
  twins.add(make("/y", Uniform{0.0, 1.0}));
  ASSERT_TRUE(twins.resolve("test"));
  const std::vector<double> v = twins.roll(5);
  EXPECT_NE(v[0], v[1]);
}

TEST(ParameterSet, AddingAParameterChangesNoOtherValue) {
  ParameterSet small;
  small.add(make("/height", Normal{0.0, 0.04}));
  small.add(make("/tail", Uniform{-0.2, 0.2}));
  ASSERT_TRUE(small.resolve("test"));
  ParameterSet large;
  large.add(make("/new_first", Uniform{0.0, 1.0}));
  large.add(make("/tail", Uniform{-0.2, 0.2}));
  large.add(make("/height", Normal{0.0, 0.04}));
  ASSERT_TRUE(large.resolve("test"));
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const std::vector<double> a = small.roll(seed);
    const std::vector<double> b = large.roll(seed);
    EXPECT_EQ(a[0], b[2]);
    EXPECT_EQ(a[1], b[1]);
  }
}

TEST(ParameterSet, WeightFollowsHeight) {
  ParameterSet set;
  // Declared before its source: evaluation order must not depend on declaration order.
  Bound weight;
  weight.source = "/shape/height";
  weight.scale = 2.0;
  weight.offset = 0.01;
  const ParameterId w = set.add(make("/shape/weight", weight));
  const ParameterId h = set.add(make("/shape/height", Normal{0.0, 0.05}));
  Bound noisy = weight;
  noisy.noise = Normal{0.0, 0.02};
  const ParameterId wn = set.add(make("/shape/noisy_weight", noisy));
  ASSERT_TRUE(set.resolve("test"));
  const auto order = set.order();
  const auto pos = [&](ParameterId id) { return std::find(order.begin(), order.end(), id) - order.begin(); };
  EXPECT_LT(pos(h), pos(w));
  EXPECT_LT(pos(h), pos(wn));
  std::vector<double> residual;
  double sxy = 0.0;
  double sxx = 0.0;
  for (std::uint64_t seed = 0; seed < 20000; ++seed) {
    const std::vector<double> v = set.roll(seed);
    EXPECT_DOUBLE_EQ(v[w], 2.0 * v[h] + 0.01);
    residual.push_back(v[wn] - (2.0 * v[h] + 0.01));
    sxy += v[h] * (v[wn] - 0.01);
    sxx += v[h] * v[h];
  }
  EXPECT_NEAR(sxy / sxx, 2.0, 0.05);  // the regression slope of weight on height
  const Moments m = moments(residual);
  EXPECT_NEAR(m.mean, 0.0, 0.001);
  EXPECT_NEAR(m.sd, 0.02, 0.001);
}

TEST(ParameterSet, ChainedBindingsResolveInDependencyOrder) {
  ParameterSet set;
  Bound c{"/b", 3.0, 0.0, std::nullopt};
  Bound b{"/a", 2.0, 1.0, std::nullopt};
  const ParameterId ic = set.add(make("/c", c));
  const ParameterId ib = set.add(make("/b", b));
  const ParameterId ia = set.add(make("/a", Fixed{0.5}));
  ASSERT_TRUE(set.resolve("test"));
  const std::vector<double> v = set.roll(1);
  EXPECT_EQ(v[ia], 0.5);
  EXPECT_EQ(v[ib], 2.0);
  EXPECT_EQ(v[ic], 6.0);
}

TEST(ParameterSet, ClampThenDomain) {
  ParameterSet set;
  Parameter p = make("/n", Normal{0.0, 10.0});
  p.clamp = Range{-1.0, 2.0};
  p.domain = Range{0.0, 5.0};
  const ParameterId id = set.add(p);
  ASSERT_TRUE(set.resolve("test"));
  bool saw_low = false;
  bool saw_high = false;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    const double v = set.roll(seed)[id];
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, 2.0);
    saw_low = saw_low || v == 0.0;
    saw_high = saw_high || v == 2.0;
  }
  EXPECT_TRUE(saw_low);
  EXPECT_TRUE(saw_high);
}

TEST(ParameterSet, CycleIsAnError) {
  ParameterSet set;
  set.add(make("/a", Bound{"/b", 1.0, 0.0, std::nullopt}));
  set.add(make("/b", Bound{"/a", 1.0, 0.0, std::nullopt}));
  const Status s = set.resolve("r.json");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "r.json: /a/bind: binding cycle /a -> /b -> /a");
}

TEST(ParameterSet, LongerCycleBehindAChainAndSelfBinding) {
  ParameterSet set;
  set.add(make("/x", Bound{"/p", 1.0, 0.0, std::nullopt}));
  set.add(make("/p", Bound{"/q", 1.0, 0.0, std::nullopt}));
  set.add(make("/q", Bound{"/r", 1.0, 0.0, std::nullopt}));
  set.add(make("/r", Bound{"/p", 1.0, 0.0, std::nullopt}));
  const Status s = set.resolve("r.json");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "r.json: /p/bind: binding cycle /p -> /q -> /r -> /p");

  ParameterSet self;
  self.add(make("/s", Bound{"/s", 1.0, 0.0, std::nullopt}));
  const Status t = self.resolve("r.json");
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().message, "r.json: /s/bind: binding cycle /s -> /s");
}

TEST(ParameterSet, UnknownReferenceIsAnError) {
  ParameterSet set;
  set.add(make("/shape/height", Fixed{0.0}));
  set.add(make("/shape/weight", Bound{"/shape/hieght", 1.0, 0.0, std::nullopt}));
  const Status s = set.resolve("r.json");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "r.json: /shape/weight/bind: no parameter at '/shape/hieght'");
}

TEST(ParameterSet, FindByPath) {
  ParameterSet set;
  const ParameterId a = set.add(make("/a", Fixed{1.0}));
  EXPECT_EQ(set.find("/a"), a);
  EXPECT_FALSE(set.find("/b").has_value());
}

TEST(Draw, RulesWithoutSources) {
  Rng rng(1);
  EXPECT_EQ(draw(Fixed{4.0}, rng), 4.0);
  const double u = draw(Uniform{2.0, 2.5}, rng);
  EXPECT_GE(u, 2.0);
  EXPECT_LT(u, 2.5);
  EXPECT_EQ(draw(Normal{3.0, 0.0}, rng), 3.0);
  EXPECT_EQ(draw(Bernoulli{1.0}, rng), 1.0);
  EXPECT_EQ(draw(Bernoulli{0.0}, rng), 0.0);
}

}  // namespace
}  // namespace herd::systems
