#include "herd/systems/variation_system.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "herd/systems/random.hpp"

namespace herd::systems {

namespace {

double elapsed_ms(render::Microseconds from, render::Microseconds to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

render::OwnerId owner_of(std::uint64_t serial) { return serial + 1; }

}  // namespace

VariationSystem::VariationSystem(render::TextureVariator& variator, const render::PreparedModel& model,
                                 render::ResourceManager& resources, render::Clock& clock,
                                 render::Logger& logger, int texture_size, RollFunction roll,
                                 std::uint64_t run_seed, VariationBudget budget, bool enabled)
    : variator_(&variator),
      model_(&model),
      resources_(&resources),
      clock_(&clock),
      logger_(&logger),
      texture_size_(texture_size),
      roll_(std::move(roll)),
      run_seed_(run_seed),
      budget_(budget),
      enabled_(enabled) {
  assert(budget.max_per_frame >= 0 && "VariationSystem: max_per_frame must not be negative");
  assert(budget.lookahead >= 0 && "VariationSystem: lookahead must not be negative");
  assert(std::isfinite(budget.milliseconds) && "VariationSystem: the time budget must be finite");
  assert((roll_ || budget.lookahead == 0 || !enabled) && "VariationSystem: lookahead needs a roll function");
}

VariationSystem::~VariationSystem() { clear(); }

bool VariationSystem::budget_left(int started, render::Microseconds start) const {
  if (started >= budget_.max_per_frame) return false;
  // The first generation of a frame always may start, or a budget shorter than one generation
  // would leave every horse pending forever.
  if (started == 0) return true;
  return elapsed_ms(start, clock_->now()) < budget_.milliseconds;
}

bool VariationSystem::release(render::TargetHandle handle) {
  // A handle a renderer adopted is stale already; releasing it again would only log a warning.
  if (!handle || resources_->get(handle) == nullptr) return false;
  resources_->release(handle);
  ++totals_.released;
  return true;
}

void VariationSystem::give(VariationComponent& horse, render::TargetHandle handle) {
  release(render::TargetHandle{horse.texture.id});
  horse.texture = TextureId{handle.id};
  horse.state = ComponentState::ready;
  if (handle) issued_.push_back(handle);
}

void VariationSystem::prune_issued() {
  // Amortised: the list only grows past twice its last pruned size before it is swept.
  if (issued_.size() < 2 * issued_pruned_size_ + 16) return;
  std::erase_if(issued_, [this](render::TargetHandle h) { return resources_->get(h) == nullptr; });
  issued_pruned_size_ = issued_.size();
}

VariationFrameStats VariationSystem::update_pending(std::span<VariationComponent* const> pending,
                                                    std::uint64_t next_serial) {
  const render::Microseconds start = clock_->now();
  VariationFrameStats frame;
  order_.assign(pending.begin(), pending.end());
  std::sort(order_.begin(), order_.end(),
            [](const VariationComponent* a, const VariationComponent* b) { return a->serial < b->serial; });
  prune_issued();

  if (!enabled_) {
    for (VariationComponent* horse : order_) {
      assert(horse->state == ComponentState::pending && "VariationSystem: a horse that is not pending");
      give(*horse, {});
      ++frame.disabled;
    }
  } else {
    // 1. Horses whose texture was made ahead take it at no cost.
    for (VariationComponent* horse : order_) {
      assert(horse->state == ComponentState::pending && "VariationSystem: a horse that is not pending");
      const auto it = ahead_.find(horse->serial);
      if (it == ahead_.end()) continue;
      const Ahead ahead = it->second;
      ahead_.erase(it);
      if (ahead.seed != horse->seed) {
        // Rolled otherwise than this system expected (another roll function or run seed).
        if (release(ahead.handle)) ++totals_.lookahead_waste;
        continue;
      }
      give(*horse, ahead.handle);  // a failed pre-generation: the base coat, already logged
      if (ahead.handle) {
        ++frame.adopted_from_lookahead;
        ++totals_.lookahead_hits;
      }
    }
    // 2. The other pending horses, lowest serial first.
    int started = 0;
    for (VariationComponent* horse : order_) {
      if (horse->state != ComponentState::pending) continue;
      if (!budget_left(started, start)) {
        ++frame.pending;
        continue;
      }
      ++started;
      Result<render::TargetHandle> made =
          variator_->generate(*model_, horse->variation, texture_size_, owner_of(horse->serial));
      if (made) {
        give(*horse, *made);
        ++frame.generated;
        ++totals_.generated;
      } else {
        logger_->log(render::LogLevel::warning, "VariationSystem: horse " + std::to_string(horse->serial) +
                                                    ": " + made.error().message + "; it keeps the base coat");
        give(*horse, {});
        ++frame.failed;
        ++totals_.failed;
      }
    }
    // 3. Textures made ahead for horses that have come and gone are of no use any more.
    for (auto it = ahead_.begin(); it != ahead_.end() && it->first < next_serial;) {
      if (release(it->second.handle)) ++totals_.lookahead_waste;
      it = ahead_.erase(it);
    }
    // 4. Pre-generation of the upcoming serials with what is left of the budget.
    for (int k = 0; k < budget_.lookahead; ++k) {
      const std::uint64_t serial = next_serial + static_cast<std::uint64_t>(k);
      if (ahead_.count(serial) != 0) continue;
      if (!budget_left(started, start)) break;
      ++started;
      const std::uint64_t seed = horse_seed(run_seed_, serial);
      const HorseRoll roll = roll_(seed);
      Result<render::TargetHandle> made =
          variator_->generate(*model_, roll.texture, texture_size_, owner_of(serial));
      if (made) {
        ahead_[serial] = Ahead{roll.seed, *made};
        ++frame.pregenerated;
        ++totals_.pregenerated;
      } else {
        logger_->log(render::LogLevel::warning, "VariationSystem: horse " + std::to_string(serial) +
                                                    " (made ahead): " + made.error().message +
                                                    "; it will keep the base coat");
        ahead_[serial] = Ahead{roll.seed, {}};
        ++frame.failed;
        ++totals_.failed;
      }
    }
  }

  frame.milliseconds = elapsed_ms(start, clock_->now());
  ++totals_.frames;
  totals_.milliseconds += frame.milliseconds;
  return frame;
}

void VariationSystem::clear() {
  for (const auto& entry : ahead_) release(entry.second.handle);
  ahead_.clear();
  for (render::TargetHandle handle : issued_) release(handle);
  issued_.clear();
  issued_pruned_size_ = 0;
}

const render::RenderTarget* VariationSystem::texture(TextureId id) const {
  return resources_->get(render::TargetHandle{id.id});
}

std::size_t VariationSystem::pregenerated_count() const {
  return static_cast<std::size_t>(std::count_if(ahead_.begin(), ahead_.end(),
                                                [](const auto& entry) { return bool(entry.second.handle); }));
}

}  // namespace herd::systems
