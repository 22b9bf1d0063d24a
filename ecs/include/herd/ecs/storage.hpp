#pragma once
/// Component storage: a sparse set plus one T per entity, packed in the same dense order, so
/// dense position i holds the component of data()[i]. Removal moves the last component into the
/// hole (swap-and-pop), like the set.
///
/// - Empty (tag) types (`std::is_empty_v<T>`) store no values: membership is the whole state, and
///   get() returns a reference to one shared, stateless instance.
/// - Every other component is constructed once when emplaced and destroyed once when removed;
///   moves happen when the packed array grows or when swap-and-pop fills a hole.
/// - Emplacing may reallocate the packed array: it invalidates pointers and references to this
///   type's components (EnTT keeps them stable with paged storage; herd packs them contiguously
///   so views can walk them as plain arrays).
/// - Construction: `T(args...)` when T is constructible from the arguments, otherwise
///   `T{args...}` (aggregates), as EnTT does.

#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#include "herd/ecs/assert.hpp"
#include "herd/ecs/entity.hpp"
#include "herd/ecs/sparse_set.hpp"

namespace herd::ecs {

namespace internal {

/// Whether a component type stores no per-entity value.
template <class T>
inline constexpr bool is_tag_v = std::is_empty_v<T>;

/// Constructs a T from `args`, with parentheses when a constructor matches, with braces otherwise.
template <class T, class... Args>
T make_component(Args&&... args) {
  if constexpr (std::is_constructible_v<T, Args&&...>) {
    return T(std::forward<Args>(args)...);
  } else {
    return T{std::forward<Args>(args)...};
  }
}

}  // namespace internal

template <class T>
class storage final : public sparse_set {
  static_assert(std::is_same_v<T, std::remove_cvref_t<T>>, "components are plain object types");
  static_assert(!std::is_same_v<T, bool>, "bool is not a component type; wrap it in a struct");
  static_assert(std::is_move_constructible_v<T> && std::is_move_assignable_v<T>,
                "components must be movable (swap-and-pop moves them)");

 public:
  /// The component type.
  using value_type = T;
  /// Whether this storage keeps no values (tag type).
  static constexpr bool is_tag = internal::is_tag_v<T>;

  storage() = default;
  storage(storage&&) noexcept = default;
  storage& operator=(storage&&) noexcept = default;
  ~storage() override = default;

  /// Adds `e` with a component built from `args`; `e` must not be in the storage yet.
  template <class... Args>
  T& emplace(entity e, Args&&... args) {
    HERD_ECS_ASSERT(!contains(e), "emplace of a component the entity already has");
    if constexpr (is_tag) {
      push_entity(e);
      return tag_;
    } else {
      if constexpr (std::is_constructible_v<T, Args&&...>) {
        values_.emplace_back(std::forward<Args>(args)...);
      } else {
        values_.push_back(internal::make_component<T>(std::forward<Args>(args)...));
      }
      try {
        push_entity(e);
      } catch (...) {
        values_.pop_back();
        throw;
      }
      return values_.back();
    }
  }

  /// The component of an entity that is in the storage.
  [[nodiscard]] T& get(entity e) noexcept {
    const std::size_t position = find(e);
    HERD_ECS_ASSERT(position != npos, "get of a component the entity does not have");
    return value_at(position);
  }
  /// The component of an entity that is in the storage.
  [[nodiscard]] const T& get(entity e) const noexcept {
    const std::size_t position = find(e);
    HERD_ECS_ASSERT(position != npos, "get of a component the entity does not have");
    return value_at(position);
  }

  /// The component of `e`, or nullptr when `e` (this exact id) has none; safe on any id.
  [[nodiscard]] T* try_get(entity e) noexcept {
    const std::size_t position = find(e);
    return position == npos ? nullptr : &value_at(position);
  }
  /// The component of `e`, or nullptr when `e` (this exact id) has none; safe on any id.
  [[nodiscard]] const T* try_get(entity e) const noexcept {
    const std::size_t position = find(e);
    return position == npos ? nullptr : &value_at(position);
  }

  /// The component at a dense position (position < size()).
  [[nodiscard]] T& value_at(std::size_t position) noexcept {
    if constexpr (is_tag) {
      static_cast<void>(position);
      return tag_;
    } else {
      return values_[position];
    }
  }
  /// The component at a dense position (position < size()).
  [[nodiscard]] const T& value_at(std::size_t position) const noexcept {
    if constexpr (is_tag) {
      static_cast<void>(position);
      return tag_;
    } else {
      return values_[position];
    }
  }

  /// The packed components in dense order (nullptr for tag types).
  [[nodiscard]] T* raw() noexcept {
    if constexpr (is_tag) {
      return nullptr;
    } else {
      return values_.data();
    }
  }
  /// The packed components in dense order (nullptr for tag types).
  [[nodiscard]] const T* raw() const noexcept {
    if constexpr (is_tag) {
      return nullptr;
    } else {
      return values_.data();
    }
  }

  /// Removes `e` and destroys its component if it has one; returns whether it had one.
  bool remove(entity e) override {
    const std::size_t position = find(e);
    if (position == npos) return false;
    if constexpr (!is_tag) {
      if (position + 1 != values_.size()) values_[position] = std::move(values_.back());
      values_.pop_back();
    }
    pop_entity(position);
    return true;
  }

  /// Removes every entity and destroys every component.
  void clear() override {
    values_.clear();
    sparse_set::clear();
  }

  /// Reserves room for `capacity` components.
  void reserve(std::size_t capacity) {
    sparse_set::reserve(capacity);
    if constexpr (!is_tag) values_.reserve(capacity);
  }

 private:
  struct no_tag {};

  std::vector<T> values_;
  // Tag types hand out this one instance; other types keep an empty placeholder.
  [[no_unique_address]] std::conditional_t<is_tag, T, no_tag> tag_{};
};

}  // namespace herd::ecs
