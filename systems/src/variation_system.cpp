#include "herd/systems/variation_system.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

namespace herd::systems {

namespace {

double elapsed_ms(render::Microseconds from, render::Microseconds to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

render::OwnerId owner_of(std::uint64_t serial) { return serial + 1; }

}  // namespace

VariationSystem::VariationSystem(render::TextureVariator& variator, const render::PreparedModel& model,
                                 render::ResourceManager& resources, render::Clock& clock,
                                 render::Logger& logger, int texture_size, HorseRoller roller,
                                 VariationBudget budget, bool enabled)
    : variator_(&variator),
      model_(&model),
      resources_(&resources),
      clock_(&clock),
      logger_(&logger),
      texture_size_(texture_size),
      roller_(std::move(roller)),
      budget_(budget),
      enabled_(enabled) {
  assert(budget.max_per_frame >= 0 && "VariationSystem: max_per_frame must not be negative");
  assert(budget.lookahead >= 0 && "VariationSystem: lookahead must not be negative");
  assert(std::isfinite(budget.milliseconds) && "VariationSystem: the time budget must be finite");
  assert((roller_ || budget.lookahead == 0 || !enabled) &&
         "VariationSystem: lookahead needs a roll function");
}

VariationSystem::~VariationSystem() { clear(); }

bool VariationSystem::may_step(int steps, render::Microseconds start) const {
  if (budget_.steps_per_frame > 0 && steps >= budget_.steps_per_frame) return false;
  // The first step of a frame always may run, or a budget shorter than one step would leave
  // every horse pending forever.
  if (steps == 0) return true;
  return elapsed_ms(start, clock_->now()) < budget_.milliseconds;
}

bool VariationSystem::may_start(int started, int steps, render::Microseconds start) const {
  return started < budget_.max_per_frame && may_step(steps, start);
}

bool VariationSystem::release(render::TargetHandle handle) {
  // A handle a renderer adopted is stale already; releasing it again would only log a warning.
  if (!handle || resources_->get(handle) == nullptr) return false;
  resources_->release(handle);
  ++totals_.released;
  return true;
}

void VariationSystem::drop(Work& work) {
  // A coat in the making releases what it holds when its job goes.
  if (work.job) ++totals_.lookahead_waste;
  work.job.reset();
  if (release(work.handle)) ++totals_.lookahead_waste;
  work.handle = {};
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

void VariationSystem::log_failure(std::uint64_t serial, bool ahead, const std::string& reason) const {
  logger_->log(render::LogLevel::warning,
               "VariationSystem: horse " + std::to_string(serial) + (ahead ? " (made ahead): " : ": ") +
                   reason + (ahead ? "; it will keep the base coat" : "; it keeps the base coat"));
}

VariationSystem::WorkMap::iterator VariationSystem::begin_work(std::uint64_t serial, std::uint64_t seed,
                                                               const render::TextureVariation& variation,
                                                               int size, bool ahead,
                                                               VariationFrameStats& frame) {
  ++frame.started;
  Work work{seed, ahead, std::nullopt, {}};
  Result<render::VariationJob> job = variator_->begin(*model_, variation, size, owner_of(serial));
  if (!job) {
    log_failure(serial, ahead, job.error().message);
    ++frame.failed;
    ++totals_.failed;
    work_[serial] = std::move(work);  // made, on the base coat
    return work_.end();
  }
  work.job.emplace(std::move(job).value());
  return work_.insert_or_assign(serial, std::move(work)).first;
}

bool VariationSystem::run_work(std::uint64_t serial, Work& work, int& steps, render::Microseconds start,
                               VariationFrameStats& frame) {
  while (!work.job->done()) {
    // Without a step limit a coat begun in a frame is finished in it.
    if (budget_.steps_per_frame > 0 && !may_step(steps, start)) return false;
    Status stepped = work.job->step();
    ++steps;
    ++frame.steps;
    ++totals_.steps;
    if (!stepped) {
      log_failure(serial, work.ahead, stepped.error().message);
      work.job.reset();
      ++frame.failed;
      ++totals_.failed;
      return true;
    }
  }
  work.handle = work.job->take();
  work.job.reset();
  if (work.ahead) {
    ++frame.pregenerated;
    ++totals_.pregenerated;
  } else {
    ++frame.generated;
    ++totals_.generated;
  }
  return true;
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
    // A made coat goes to its pending horse.
    const auto hand_over = [&](VariationComponent& horse, Work& work) {
      give(horse, work.handle);  // a failed generation: the base coat, already logged
      if (work.handle && work.ahead) {
        ++frame.adopted_from_lookahead;
        ++totals_.lookahead_hits;
      }
      work_.erase(horse.serial);
    };
    // 1. Pending horses whose coat is made take it at no cost.
    for (VariationComponent* horse : order_) {
      assert(horse->state == ComponentState::pending && "VariationSystem: a horse that is not pending");
      const auto it = work_.find(horse->serial);
      if (it == work_.end()) continue;
      if (it->second.seed != horse->seed) {
        // Rolled otherwise than by this system's roller (a horse given a roll by hand).
        drop(it->second);
        work_.erase(it);
        continue;
      }
      if (!it->second.job) hand_over(*horse, it->second);
    }
    // 2. Coats for serials that have come and gone (no horse of theirs is pending) are of no use.
    for (auto it = work_.begin(); it != work_.end() && it->first < next_serial;) {
      const bool wanted = std::any_of(order_.begin(), order_.end(), [&](const VariationComponent* horse) {
        return horse->serial == it->first && horse->state == ComponentState::pending;
      });
      if (wanted) {
        ++it;
        continue;
      }
      drop(it->second);
      it = work_.erase(it);
    }
    // 3. The other pending horses, lowest serial first.
    int started = 0;
    int steps = 0;
    for (VariationComponent* horse : order_) {
      if (horse->state != ComponentState::pending) continue;
      auto it = work_.find(horse->serial);
      if (it == work_.end()) {
        if (!may_start(started, steps, start)) {
          ++frame.pending;
          continue;
        }
        ++started;
        it = begin_work(horse->serial, horse->seed, horse->variation,
                        horse->coat_size > 0 ? horse->coat_size : texture_size_, false, frame);
        if (it == work_.end()) {
          hand_over(*horse, work_.at(horse->serial));
          continue;
        }
      }
      if (run_work(horse->serial, it->second, steps, start, frame)) {
        hand_over(*horse, it->second);
      } else {
        ++frame.pending;
      }
    }
    // 4. Pre-generation of the upcoming serials with what is left of the budget.
    for (int k = 0; k < budget_.lookahead; ++k) {
      const std::uint64_t serial = next_serial + static_cast<std::uint64_t>(k);
      auto it = work_.find(serial);
      if (it != work_.end() && !it->second.job) continue;  // made already
      if (it == work_.end()) {
        if (!may_start(started, steps, start)) break;
        ++started;
        const HorseRoll roll = roller_.roll(serial);
        it = begin_work(serial, roll.seed, roll.texture, texture_size_, true, frame);
        if (it == work_.end()) continue;
      }
      if (!run_work(serial, it->second, steps, start, frame)) break;
    }
  }

  frame.milliseconds = elapsed_ms(start, clock_->now());
  ++totals_.frames;
  totals_.milliseconds += frame.milliseconds;
  return frame;
}

void VariationSystem::clear() {
  for (auto& entry : work_) {
    entry.second.job.reset();
    release(entry.second.handle);
  }
  work_.clear();
  for (render::TargetHandle handle : issued_) release(handle);
  issued_.clear();
  issued_pruned_size_ = 0;
}

const render::RenderTarget* VariationSystem::texture(TextureId id) const {
  return resources_->get(render::TargetHandle{id.id});
}

std::size_t VariationSystem::pregenerated_count() const {
  return static_cast<std::size_t>(std::count_if(work_.begin(), work_.end(), [](const auto& entry) {
    return entry.second.ahead && !entry.second.job && bool(entry.second.handle);
  }));
}

std::size_t VariationSystem::in_progress_count() const {
  return static_cast<std::size_t>(std::count_if(
      work_.begin(), work_.end(), [](const auto& entry) { return entry.second.job.has_value(); }));
}

}  // namespace herd::systems
