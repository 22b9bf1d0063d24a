#include "herd/systems/variation_system.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_test_support.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/simulation.hpp"

namespace {

using namespace herd;
using namespace herd::systems;
using gpu_test::GpuSystemsTest;
using std::chrono::milliseconds;

constexpr float kDt = 0.5f;  // long steps: horses recycle every few frames

/// Every horse's coat component, by palette slot.
std::vector<VariationComponent*> by_slot(ecs::Registry& registry, std::size_t horses) {
  std::vector<VariationComponent*> out(horses, nullptr);
  registry.view<VariationComponent, AnimationComponent>().each(
      [&](auto, VariationComponent& v, AnimationComponent& a) { out.at(a.slot) = &v; });
  return out;
}

/// A clock that moves on by `step` each time it is read: generations "take" time without the
/// test depending on how fast the machine is.
class SteppingClock final : public render::Clock {
 public:
  explicit SteppingClock(render::Microseconds step) : step_(step) {}
  [[nodiscard]] render::Microseconds now() const override {
    const render::Microseconds t = now_;
    now_ += step_;
    return t;
  }

 private:
  render::Microseconds step_;
  mutable render::Microseconds now_{0};
};

class VariationSystemTest : public GpuSystemsTest {
 protected:
  // One frame of the parade: the simulation's step, then the coats; time moves 16 ms.
  VariationFrameStats frame(Simulation& sim, ecs::Registry& registry, VariationSystem& variation) {
    EXPECT_TRUE(sim.step(registry, kDt));
    const VariationFrameStats stats = variation.update(registry, sim.next_serial());
    clock.advance(milliseconds(16));
    return stats;
  }

  // The texture a fresh generation of `horse`'s variation gives, hashed.
  std::uint64_t fresh_hash(const VariationComponent& horse) {
    auto made = variator_->generate(*prepared_, horse.variation, gpu_test::kTextureSize, 7);
    EXPECT_TRUE(made.has_value());
    if (!made) return 0;
    const std::uint64_t h = texture_hash(resources->get(*made)->texture);
    resources->release(*made);
    return h;
  }
};

TEST_F(VariationSystemTest, NoFrameDoesMoreWorkThanItsBudgetOverARunWithManyRecycles) {
  Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(11));
  ecs::Registry registry;
  sim.spawn(registry, 9);
  auto variation = make_variation(11, VariationBudget{2, 1000.0, 2});
  std::uint64_t generations = 0;
  int busy_frames = 0;  // frames that used the whole budget
  for (int f = 0; f < 160; ++f) {
    const VariationFrameStats stats = frame(sim, registry, *variation);
    EXPECT_LE(stats.generations(), 2) << "frame " << f;
    // Pending horses come first: nothing is made ahead while one waits.
    if (stats.pending > 0) {
      EXPECT_EQ(stats.pregenerated, 0) << "frame " << f;
    }
    generations += static_cast<std::uint64_t>(stats.generations());
    if (stats.generations() == 2) ++busy_frames;
  }
  EXPECT_GT(sim.recycled(), 12u);
  EXPECT_GT(busy_frames, 4);  // the budget really was the limit at the start (9 horses at once)
  EXPECT_EQ(generations, variation->totals().generated + variation->totals().pregenerated);
  for (VariationComponent* horse : by_slot(registry, sim.horses())) {
    EXPECT_EQ(horse->state, ComponentState::ready);
    EXPECT_NE(variation->texture(horse->texture), nullptr);
  }
}

TEST_F(VariationSystemTest, NoGenerationStartsOnceTheTimeBudgetIsSpent) {
  Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(12));
  ecs::Registry registry;
  sim.spawn(registry, 8);
  // Every clock reading is 5 ms later than the one before; the budget is 12 ms.
  SteppingClock stepping(milliseconds(5));
  VariationSystem variation(*variator_, *prepared_, *resources, stepping, log, gpu_test::kTextureSize,
                            HorseRoller(gpu_test::builtin_roller(), 12), VariationBudget{8, 12.0, 0});
  const VariationFrameStats first = variation.update(registry, sim.next_serial());
  EXPECT_GE(first.generated, 1);
  EXPECT_LE(first.generated, 3);  // readings at 5 and 10 ms may start one more each, 15 ms none
  EXPECT_EQ(first.pending, 8 - first.generated);
  EXPECT_GE(first.milliseconds, 12.0);
  int frames = 1;
  int done = first.generated;
  while (done < 8 && frames < 20) {
    done += variation.update(registry, sim.next_serial()).generated;
    ++frames;
  }
  EXPECT_EQ(done, 8);
  EXPECT_GE(frames, 3);

  // The real clock with no time at all: exactly one generation a frame, so horses never starve.
  render::SteadyClock steady;
  Simulation sim2 = gpu_test::make_simulation(gpu_test::short_scene(13));
  ecs::Registry registry2;
  sim2.spawn(registry2, 3);
  VariationSystem tight(*variator_, *prepared_, *resources, steady, log, gpu_test::kTextureSize,
                        HorseRoller(gpu_test::builtin_roller(), 13), VariationBudget{8, 0.0, 0});
  for (int f = 0; f < 3; ++f) EXPECT_EQ(tight.update(registry2, sim2.next_serial()).generated, 1);
  EXPECT_EQ(tight.update(registry2, sim2.next_serial()).generated, 0);
}

TEST_F(VariationSystemTest, AStepBudgetSpreadsCoatsOverFramesAndGivesTheSameTextures) {
  Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(14));
  ecs::Registry registry;
  sim.spawn(registry, 5);
  // One step a frame: every coat takes several frames.
  auto variation = make_variation(
      14, VariationBudget{.max_per_frame = 1, .milliseconds = 1000.0, .lookahead = 2, .steps_per_frame = 1});
  int frames = 0;
  int frames_with_a_coat_under_way = 0;
  std::uint64_t finished = 0;
  for (; frames < 200; ++frames) {
    const VariationFrameStats stats = variation->update(registry, sim.next_serial());
    EXPECT_LE(stats.steps, 1) << "frame " << frames;
    EXPECT_LE(stats.started, 1) << "frame " << frames;
    EXPECT_GE(stats.steps, stats.started) << "a begun coat takes its first step in its frame";
    finished += static_cast<std::uint64_t>(stats.generated + stats.pregenerated);
    if (variation->in_progress_count() > 0) ++frames_with_a_coat_under_way;
    clock.advance(milliseconds(16));
    if (stats.pending == 0 && variation->pregenerated_count() == 2 && variation->in_progress_count() == 0)
      break;
  }
  EXPECT_EQ(finished, 7u);  // five horses and two made ahead
  EXPECT_GT(frames, 2 * 7) << "at one step a frame, a coat needs at least a masks, filter and mipmap step";
  EXPECT_GT(frames_with_a_coat_under_way, 7);
  EXPECT_EQ(variation->totals().steps, static_cast<std::uint64_t>(frames + 1));  // one step every frame
  for (VariationComponent* horse : by_slot(registry, sim.horses())) {
    ASSERT_EQ(horse->state, ComponentState::ready);
    const render::RenderTarget* target = variation->texture(horse->texture);
    ASSERT_NE(target, nullptr);
    EXPECT_EQ(texture_hash(target->texture), fresh_hash(*horse)) << "horse " << horse->serial;
  }

  // Then with recycling: recycled horses find coats made ahead, a step at a time.
  const std::uint64_t recycled_before = sim.recycled();
  int hits = 0;
  for (int f = 0; f < 120 || variation->in_progress_count() == 0; ++f) {
    ASSERT_LT(f, 400);
    EXPECT_TRUE(sim.step(registry, kDt));
    const VariationFrameStats stats = variation->update(registry, sim.next_serial());
    EXPECT_LE(stats.steps, 1);
    hits += stats.adopted_from_lookahead;
    clock.advance(milliseconds(16));
  }
  EXPECT_GT(sim.recycled(), recycled_before);
  EXPECT_GT(hits, 0);
  variation->clear();
  EXPECT_EQ(held_textures(), 0u) << "clear() also lets go of coats in the making";
}

TEST_F(VariationSystemTest, ARecycledHorseGetsItsPregeneratedCoatOnItsRecycleFrame) {
  Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(21));
  ecs::Registry registry;
  sim.spawn(registry, 9);
  // One generation a frame: a recycled horse can only be ready at once through the lookahead.
  auto variation = make_variation(21, VariationBudget{1, 1000.0, 3});
  // The first horses' coats and the look-ahead, before anyone walks.
  for (int f = 0; f < 12; ++f) EXPECT_EQ(variation->update(registry, sim.next_serial()).generations(), 1);
  EXPECT_EQ(variation->pregenerated_count(), 3u);
  std::vector<std::uint64_t> serials(sim.horses(), ~std::uint64_t{0});
  int recycles_seen = 0;
  int hashes_checked = 0;
  int invalid_rolls = 0;
  for (int f = 0; f < 220; ++f) {
    const std::uint64_t recycled_before = sim.recycled();
    const VariationFrameStats stats = frame(sim, registry, *variation);
    const auto horses = by_slot(registry, sim.horses());
    int recycled_now = 0;
    int invalid_now = 0;
    for (std::size_t slot = 0; slot < horses.size(); ++slot) {
      const VariationComponent& horse = *horses[slot];
      const bool recycled = serials[slot] != ~std::uint64_t{0} && serials[slot] != horse.serial;
      serials[slot] = horse.serial;
      if (!recycled) continue;
      ++recycled_now;
      // A roll the variator rejects has no coat to make ahead (that case has its own test).
      if (!variator_->validate(*prepared_, horse.variation)) {
        ++invalid_now;
        continue;
      }
      EXPECT_EQ(horse.state, ComponentState::ready) << "serial " << horse.serial << " frame " << f;
      const render::RenderTarget* texture = variation->texture(horse.texture);
      ASSERT_NE(texture, nullptr) << "serial " << horse.serial;
      EXPECT_EQ(resources->owner(render::TargetHandle{horse.texture.id}), horse.serial + 1);
      // The texture made ahead is the one its roll gives.
      if (hashes_checked < 4) {
        EXPECT_EQ(texture_hash(texture->texture), fresh_hash(horse)) << "serial " << horse.serial;
        ++hashes_checked;
      }
    }
    EXPECT_EQ(static_cast<std::uint64_t>(recycled_now), sim.recycled() - recycled_before);
    if (recycled_now > 0) {
      EXPECT_EQ(stats.adopted_from_lookahead, recycled_now - invalid_now) << "frame " << f;
      EXPECT_EQ(stats.generated, 0) << "frame " << f;
    }
    recycles_seen += recycled_now;
    invalid_rolls += invalid_now;
  }
  EXPECT_GT(recycles_seen, 15);
  EXPECT_GE(variation->totals().lookahead_hits, static_cast<std::uint64_t>(recycles_seen - invalid_rolls));
  EXPECT_LE(variation->totals().failed, static_cast<std::uint64_t>(invalid_rolls) + 3);  // + 3 made ahead
}

TEST_F(VariationSystemTest, OldTexturesGoBackAndClearReleasesEverything) {
  Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(31));
  ecs::Registry registry;
  sim.spawn(registry, 6);
  {
    auto variation = make_variation(31, VariationBudget{2, 1000.0, 2});
    std::uint64_t misses_warm = 0;
    std::uint64_t generations_warm = 0;
    for (int f = 0; f < 200; ++f) {
      frame(sim, registry, *variation);
      // One texture per horse at most, plus those made ahead.
      EXPECT_LE(held_textures(), sim.horses() + 2) << "frame " << f;
      EXPECT_LE(variation->pregenerated_count(), 2u);
      if (f == 19) {
        misses_warm = resources->stats().misses;
        generations_warm = variation->totals().generated + variation->totals().pregenerated;
      }
    }
    EXPECT_GT(sim.recycled(), 10u);
    // Every replaced texture went back (at most one still held per horse and look-ahead slot).
    const VariationTotals& totals = variation->totals();
    const std::uint64_t generations = totals.generated + totals.pregenerated;
    EXPECT_GE(totals.released + sim.horses() + 2, generations);
    // Once warm, released targets are the next generations' pool hits: allocations are rare.
    EXPECT_LT(4 * (resources->stats().misses - misses_warm), generations - generations_warm);
    variation->clear();
    EXPECT_EQ(held_textures(), 0u);
    EXPECT_EQ(variation->pregenerated_count(), 0u);
    for (VariationComponent* horse : by_slot(registry, sim.horses())) {
      EXPECT_EQ(variation->texture(horse->texture), nullptr);
    }
    // Working again after clear(), then the destructor releases what it made since.
    for (int f = 0; f < 20; ++f) frame(sim, registry, *variation);
    EXPECT_GT(held_textures(), 0u);
  }
  EXPECT_EQ(held_textures(), 0u);
}

class VariationDeterminismTest : public VariationSystemTest {
 protected:
  // The coats of the first `count` horses of a run seeded `seed`, hashed by slot.
  std::vector<std::uint64_t> coats(std::uint64_t seed, std::size_t count) {
    Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(seed));
    ecs::Registry registry;
    sim.spawn(registry, count);
    auto variation = make_variation(seed, VariationBudget{2, 1000.0, 1});
    for (int f = 0; f < 10; ++f) variation->update(registry, sim.next_serial());
    std::vector<std::uint64_t> hashes;
    for (VariationComponent* horse : by_slot(registry, sim.horses())) {
      const render::RenderTarget* texture = variation->texture(horse->texture);
      EXPECT_NE(texture, nullptr);
      hashes.push_back(texture != nullptr ? texture_hash(texture->texture) : 0);
    }
    return hashes;
  }
};

TEST_F(VariationDeterminismTest, TheSameSeedGivesTheSameTexturesBitForBit) {
  const auto a = coats(7, 4);
  const auto b = coats(7, 4);  // targets reused from the pool, still holding the first run's pixels
  EXPECT_EQ(a, b);
}

TEST_F(VariationDeterminismTest, DifferentSeedsGiveDifferentCoats) {
  const auto a = coats(7, 4);
  const auto b = coats(8, 4);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NE(a[i], b[i]) << "slot " << i;
  // Neighbours differ too.
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_NE(a[i - 1], a[i]);
}

TEST_F(VariationSystemTest, DisabledGeneratesNothingAndEveryHorseShowsTheBaseCoat) {
  Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(41));
  ecs::Registry registry;
  sim.spawn(registry, 6);
  const render::ResourceStats before = resources->stats();
  auto variation = make_variation(41, VariationBudget{2, 1000.0, 2}, false);
  int disabled = 0;
  for (int f = 0; f < 150; ++f) {
    const VariationFrameStats stats = frame(sim, registry, *variation);
    EXPECT_EQ(stats.generations(), 0);
    disabled += stats.disabled;
    for (VariationComponent* horse : by_slot(registry, sim.horses())) {
      EXPECT_EQ(horse->state, ComponentState::ready);
      EXPECT_FALSE(horse->texture);
    }
  }
  EXPECT_GT(sim.recycled(), 6u);
  EXPECT_EQ(static_cast<std::uint64_t>(disabled), sim.horses() + sim.recycled());
  EXPECT_EQ(variation->totals().generated + variation->totals().pregenerated, 0u);
  EXPECT_EQ(resources->stats().misses, before.misses);
  EXPECT_EQ(resources->stats().hits, before.hits);
  EXPECT_EQ(held_textures(), 0u);
}

TEST_F(VariationSystemTest, AFailedGenerationIsLoggedOnceAndNotRetried) {
  Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(51));
  ecs::Registry registry;
  sim.spawn(registry, 3);
  auto horses = by_slot(registry, 3);
  // Slot 1 asks for a mask the model does not have.
  render::TextureModifier bad;
  bad.lightness = 0.5f;
  bad.image_masks = {"no_such_mask"};
  horses[1]->variation.modifiers.push_back(bad);
  const std::string needle = "VariationSystem: horse " + std::to_string(horses[1]->serial);

  auto variation = make_variation(51, VariationBudget{3, 1000.0, 0});
  const VariationFrameStats first = variation->update(registry, sim.next_serial());
  EXPECT_EQ(first.generated, 2);
  EXPECT_EQ(first.failed, 1);
  for (int f = 0; f < 5; ++f) EXPECT_EQ(variation->update(registry, sim.next_serial()).generations(), 0);
  EXPECT_EQ(variation->totals().failed, 1u);
  EXPECT_EQ(log.count(render::LogLevel::warning, needle), 1u);
  EXPECT_EQ(log.count(render::LogLevel::warning, "no_such_mask"), 1u);
  EXPECT_EQ(horses[1]->state, ComponentState::ready);
  EXPECT_FALSE(horses[1]->texture);  // the base coat
  EXPECT_NE(variation->texture(horses[0]->texture), nullptr);
  EXPECT_NE(variation->texture(horses[2]->texture), nullptr);
}

TEST_F(VariationSystemTest, ATextureSizePastTheGpuLimitFailsOncePerHorse) {
  Simulation sim = gpu_test::make_simulation(gpu_test::short_scene(52));
  ecs::Registry registry;
  sim.spawn(registry, 3);
  const int too_large = info().max_texture_size * 2;
  auto variation = make_variation(52, VariationBudget{8, 1000.0, 2}, true, too_large);
  for (int f = 0; f < 5; ++f) variation->update(registry, sim.next_serial());
  // Three horses and two serials made ahead, each failed once.
  EXPECT_EQ(variation->totals().failed, 5u);
  EXPECT_EQ(log.count(render::LogLevel::warning, "VariationSystem: horse"), 5u);
  for (VariationComponent* horse : by_slot(registry, 3)) {
    EXPECT_EQ(horse->state, ComponentState::ready);
    EXPECT_FALSE(horse->texture);
  }
  // The next horse number arrives (a recycle): it takes its failed look-ahead at no cost, no new
  // message for it; only the newly upcoming number is tried (and fails) once.
  VariationComponent& horse = *by_slot(registry, 3)[0];
  SkinComponent skin;
  const std::uint64_t serial = sim.next_serial();
  assign_roll(sim.roller().roll(serial), serial, horse, skin);
  const VariationFrameStats stats = variation->update(registry, serial + 1);
  EXPECT_EQ(stats.generations(), 1);
  EXPECT_EQ(stats.failed, 1);
  EXPECT_EQ(stats.generated + stats.pregenerated, 0);
  EXPECT_EQ(horse.state, ComponentState::ready);
  EXPECT_EQ(log.count(render::LogLevel::warning, "VariationSystem: horse " + std::to_string(serial)), 1u);
  EXPECT_EQ(variation->totals().failed, 6u);
  EXPECT_EQ(held_textures(), 0u);
}

// The parade's coats compile few filter programs: one per number of modifiers a tile meets and
// how their masks are read, not one per combination of masks (llvmpipe keeps each for the run).
// With masks at half size the filter meets each union with its image masks at full size: more
// kinds of reads (a union alone, or times one or two image masks), still within the bound. And
// a program compiled for one coat serves the next: a second round of the same coats compiles
// nothing.
TEST_F(GpuSystemsTest, TheParadesCoatsShareAFewFilterPrograms) {
  auto recipe = builtin_recipe();
  ASSERT_TRUE(recipe.has_value());
  for (const int downscale : {1, 2}) {
    SCOPED_TRACE("mask_downscale " + std::to_string(downscale));
    auto variator = render::TextureVariator::create(*resources, info(), {.mask_downscale = downscale});
    ASSERT_TRUE(variator.has_value()) << variator.error().message;
    auto model = variator->prepare(gpu_test::small_horse());
    ASSERT_TRUE(model.has_value());
    int with_image_masks = 0;
    std::size_t after_first_round = 0;
    for (int round = 0; round < 2; ++round) {
      for (std::uint64_t serial = 0; serial < 24; ++serial) {
        const HorseRoll roll = roll_horse(*recipe, horse_seed(12, serial));
        for (const render::TextureModifier& m : roll.texture.modifiers)
          with_image_masks += m.image_masks.empty() ? 0 : 1;
        auto coat = variator->generate(*model, roll.texture, gpu_test::kTextureSize, 1);
        ASSERT_TRUE(coat.has_value()) << coat.error().message;
        resources->release(*coat);
      }
      if (round == 0) after_first_round = variator->filter_programs();
    }
    EXPECT_GT(with_image_masks, 48);
    // The dilating and interior-tile variants per (modifiers ≤ 8, lone image masks ≤ 2 in the
    // parade), and the margin gather.
    EXPECT_LE(variator->filter_programs(), 2u * 8u * 3u + 1u);
    EXPECT_GT(variator->filter_programs(), 2u);
    EXPECT_EQ(variator->filter_programs(), after_first_round);
  }
}

}  // namespace
