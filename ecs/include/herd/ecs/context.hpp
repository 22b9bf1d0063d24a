#pragma once
/// A world's context: at most one object per type (a clock, a service, settings), owned by the
/// registry and destroyed after its components, in reverse order of insertion. The operations
/// follow EnTT's `registry.ctx()`.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "herd/ecs/assert.hpp"
#include "herd/ecs/fwd.hpp"
#include "herd/ecs/type_index.hpp"

namespace herd::ecs {

class context {
 public:
  context() = default;
  context(const context&) = delete;
  context& operator=(const context&) = delete;
  context(context&&) noexcept = default;
  context& operator=(context&& other) noexcept {
    if (this != &other) {
      clear();
      entries_ = std::move(other.entries_);
      other.entries_.clear();
    }
    return *this;
  }
  ~context() { clear(); }

  /// Creates the T from `args` (braces for aggregates) if there is none yet; returns the one held
  /// either way.
  template <class T, class... Args>
  T& emplace(Args&&... args) {
    if (T* existing = find<T>()) return *existing;
    entries_.reserve(entries_.size() + 1);  // so the push_back below cannot throw
    std::unique_ptr<T> object;
    if constexpr (std::is_constructible_v<T, Args&&...>) {
      object.reset(new T(std::forward<Args>(args)...));
    } else {
      object.reset(new T{std::forward<Args>(args)...});  // aggregates, as storage does
    }
    T& ref = *object;
    entries_.push_back({internal::type_index<T>(), object.release(), &destroy<T>});
    return ref;
  }

  /// Replaces the T (or creates it) with `value`; returns the one held.
  template <class T>
  T& insert_or_assign(T&& value) {
    using U = std::remove_cvref_t<T>;
    if (U* existing = find<U>()) {
      *existing = std::forward<T>(value);
      return *existing;
    }
    return emplace<U>(std::forward<T>(value));
  }

  /// The T held; there must be one.
  template <class T>
  [[nodiscard]] T& get() noexcept {
    T* object = find<T>();
    HERD_ECS_ASSERT(object != nullptr, "context has no object of this type");
    return *object;
  }
  /// The T held; there must be one.
  template <class T>
  [[nodiscard]] const T& get() const noexcept {
    const T* object = find<T>();
    HERD_ECS_ASSERT(object != nullptr, "context has no object of this type");
    return *object;
  }

  /// The T held, or nullptr.
  template <class T>
  [[nodiscard]] T* find() noexcept {
    const entry* found = lookup(internal::type_index<T>());
    return found ? static_cast<T*>(found->object) : nullptr;
  }
  /// The T held, or nullptr.
  template <class T>
  [[nodiscard]] const T* find() const noexcept {
    const entry* found = lookup(internal::type_index<T>());
    return found ? static_cast<const T*>(found->object) : nullptr;
  }

  /// Whether a T is held.
  template <class T>
  [[nodiscard]] bool contains() const noexcept {
    return lookup(internal::type_index<T>()) != nullptr;
  }

  /// Destroys the T held; returns whether there was one.
  template <class T>
  bool erase() noexcept {
    const std::uint32_t type = internal::type_index<T>();
    const auto it =
        std::find_if(entries_.begin(), entries_.end(), [type](const entry& e) { return e.type == type; });
    if (it == entries_.end()) return false;
    const entry removed = *it;
    entries_.erase(it);
    removed.destroy(removed.object);
    return true;
  }

  /// Number of objects held.
  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }

  /// Destroys every object, newest first.
  void clear() noexcept {
    while (!entries_.empty()) {
      const entry last = entries_.back();
      entries_.pop_back();
      last.destroy(last.object);
    }
  }

 private:
  struct entry {
    std::uint32_t type;
    void* object;
    void (*destroy)(void*) noexcept;
  };

  template <class T>
  static void destroy(void* object) noexcept {
    delete static_cast<T*>(object);
  }

  [[nodiscard]] const entry* lookup(std::uint32_t type) const noexcept {
    for (const entry& e : entries_) {
      if (e.type == type) return &e;
    }
    return nullptr;
  }

  std::vector<entry> entries_;
};

}  // namespace herd::ecs
