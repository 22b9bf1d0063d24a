#pragma once
// A component that counts its live objects, to check that storage constructs and destroys each
// value exactly once.

namespace herd::ecs::testing {

struct counting {
  static inline int live = 0;
  static inline int constructions = 0;

  int value = 0;

  counting() : counting(0) {}
  explicit counting(int v) : value(v) { ++live, ++constructions; }
  counting(const counting& other) : value(other.value) { ++live, ++constructions; }
  counting(counting&& other) noexcept : value(other.value) { ++live, ++constructions; }
  counting& operator=(const counting&) = default;
  counting& operator=(counting&&) noexcept = default;
  ~counting() { --live; }

  static void reset() { live = 0, constructions = 0; }
};

}  // namespace herd::ecs::testing
