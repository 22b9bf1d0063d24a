#pragma once
// Time for the resource manager's expiry (and anything else that ages): an injected Clock, so
// tests can step it exactly with a ManualClock.

#include <cassert>
#include <chrono>

namespace herd::render {

/// Microseconds on some monotonic time line (the origin is the clock's business).
using Microseconds = std::chrono::microseconds;

/// A monotonic time source.
class Clock {
 public:
  virtual ~Clock() = default;
  /// The current time; never goes backwards.
  [[nodiscard]] virtual Microseconds now() const = 0;
};

/// std::chrono::steady_clock, for real use.
class SteadyClock final : public Clock {
 public:
  [[nodiscard]] Microseconds now() const override {
    return std::chrono::duration_cast<Microseconds>(std::chrono::steady_clock::now().time_since_epoch());
  }
};

/// A clock that only moves when told to (tests, deterministic replays).
class ManualClock final : public Clock {
 public:
  explicit ManualClock(Microseconds start = Microseconds{0}) : now_(start) {}
  [[nodiscard]] Microseconds now() const override { return now_; }
  /// Moves time forward by `step` (must not be negative).
  void advance(Microseconds step) {
    assert(step.count() >= 0 && "ManualClock::advance: time never goes backwards");
    now_ += step;
  }
  /// Jumps to `time` (must not be earlier than now()).
  void set(Microseconds time) {
    assert(time >= now_ && "ManualClock::set: time never goes backwards");
    now_ = time;
  }

 private:
  Microseconds now_;
};

}  // namespace herd::render
