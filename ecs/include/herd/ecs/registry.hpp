#pragma once
/// The registry: creates and destroys entities, owns one storage per component type and the
/// world's context. Its API is a subset of EnTT's `entt::registry` (see concept.hpp).
///
/// Contract violations (a stale or null id passed to emplace/get/remove/destroy, get of a
/// component the entity lacks, emplace of one it already has) fail HERD_ECS_ASSERT (see
/// assert.hpp); with the checks off they are undefined behaviour, as in EnTT. valid(), try_get(),
/// all_of() and any_of() are safe on any id, null and out-of-range ones included, in every build.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "herd/ecs/assert.hpp"
#include "herd/ecs/context.hpp"
#include "herd/ecs/entity.hpp"
#include "herd/ecs/fwd.hpp"
#include "herd/ecs/sparse_set.hpp"
#include "herd/ecs/storage.hpp"
#include "herd/ecs/type_index.hpp"
#include "herd/ecs/view.hpp"

namespace herd::ecs {

class Registry {
 public:
  /// The entity id type (EnTT's spelling).
  using entity_type = entity;
  /// Size type of counts.
  using size_type = std::size_t;

  Registry() = default;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;
  /// Takes over `other`'s entities, components and context; `other` is left empty.
  Registry(Registry&& other) noexcept
      : ctx_(std::move(other.ctx_)),
        pools_(std::move(other.pools_)),
        slots_(std::move(other.slots_)),
        free_head_(std::exchange(other.free_head_, no_free)),
        alive_(std::exchange(other.alive_, 0)) {}
  /// Destroys this world's components, then its context, then takes over `other`'s.
  Registry& operator=(Registry&& other) noexcept {
    if (this != &other) {
      pools_.clear();  // components first: they may refer to services in the context
      ctx_ = std::move(other.ctx_);
      pools_ = std::move(other.pools_);
      slots_ = std::move(other.slots_);
      free_head_ = std::exchange(other.free_head_, no_free);
      alive_ = std::exchange(other.alive_, 0);
    }
    return *this;
  }
  ~Registry() = default;

  /// Creates an entity, recycling the most recently freed index if there is one.
  /// Throws std::length_error when all 2^20 - 1 indices are alive.
  [[nodiscard]] entity create() {
    if (free_head_ != no_free) {
      const std::uint32_t index = free_head_;
      const entity slot = slots_[index];
      // A free slot keeps the next free index in its index bits and the version to hand out next.
      free_head_ = to_index(slot);
      const entity e = make_entity(index, to_version(slot));
      slots_[index] = e;
      ++alive_;
      return e;
    }
    if (slots_.size() >= entity_traits::max_entities) {
      throw std::length_error("herd::ecs: entity limit (2^20 - 1 alive entities) reached");
    }
    const entity e = make_entity(static_cast<std::uint32_t>(slots_.size()), 0);
    slots_.push_back(e);
    ++alive_;
    return e;
  }

  /// Destroys a valid entity: removes all its components and bumps its slot's version.
  void destroy(entity e) {
    HERD_ECS_ASSERT(valid(e), "destroy of an invalid entity");
    for (const auto& pool : pools_) {
      if (pool) pool->remove(e);
    }
    const std::uint32_t index = to_index(e);
    slots_[index] = make_entity(free_head_, next_version(to_version(e)));
    free_head_ = index;
    --alive_;
  }

  /// Whether `e` names a live entity (this exact index and version); safe on any id.
  [[nodiscard]] bool valid(entity e) const noexcept {
    const std::uint32_t index = to_index(e);
    return index < slots_.size() && slots_[index] == e;
  }

  /// The id the slot of `e`'s index currently has (live or the next to be handed out), or null
  /// for an index never used.
  [[nodiscard]] entity current(entity e) const noexcept {
    const std::uint32_t index = to_index(e);
    if (index >= slots_.size()) return null;
    return make_entity(index, to_version(slots_[index]));
  }

  /// Number of live entities.
  [[nodiscard]] size_type alive() const noexcept { return alive_; }

  /// Number of slots ever used (live plus recyclable).
  [[nodiscard]] size_type capacity_used() const noexcept { return slots_.size(); }

  /// Adds a T built from `args` to a valid entity that has none; returns it.
  template <class T, class... Args>
  T& emplace(entity e, Args&&... args) {
    HERD_ECS_ASSERT(valid(e), "emplace on an invalid entity");
    return assure<T>().emplace(e, std::forward<Args>(args)...);
  }

  /// Replaces the T of a valid entity, or adds one; returns it.
  template <class T, class... Args>
  T& emplace_or_replace(entity e, Args&&... args) {
    HERD_ECS_ASSERT(valid(e), "emplace_or_replace on an invalid entity");
    ecs::storage<T>& pool = assure<T>();
    if (T* existing = pool.try_get(e)) {
      *existing = internal::make_component<T>(std::forward<Args>(args)...);
      return *existing;
    }
    return pool.emplace(e, std::forward<Args>(args)...);
  }

  /// The T of a valid entity that has one.
  template <class T>
  [[nodiscard]] T& get(entity e) noexcept {
    HERD_ECS_ASSERT(valid(e), "get on an invalid entity");
    ecs::storage<T>* pool = find_pool<T>();
    HERD_ECS_ASSERT(pool != nullptr, "get of a component the entity does not have");
    return pool->get(e);
  }
  /// The T of a valid entity that has one.
  template <class T>
  [[nodiscard]] const T& get(entity e) const noexcept {
    HERD_ECS_ASSERT(valid(e), "get on an invalid entity");
    const ecs::storage<T>* pool = find_pool<T>();
    HERD_ECS_ASSERT(pool != nullptr, "get of a component the entity does not have");
    return pool->get(e);
  }

  /// The T of `e`, or nullptr when `e` is not live or has none; safe on any id.
  template <class T>
  [[nodiscard]] T* try_get(entity e) noexcept {
    ecs::storage<T>* pool = find_pool<T>();
    return pool ? pool->try_get(e) : nullptr;
  }
  /// The T of `e`, or nullptr when `e` is not live or has none; safe on any id.
  template <class T>
  [[nodiscard]] const T* try_get(entity e) const noexcept {
    const ecs::storage<T>* pool = find_pool<T>();
    return pool ? pool->try_get(e) : nullptr;
  }

  /// Removes the components Ts a valid entity has (absent ones are skipped); returns how many.
  template <class... Ts>
  size_type remove(entity e) {
    static_assert(sizeof...(Ts) > 0, "remove needs at least one component type");
    HERD_ECS_ASSERT(valid(e), "remove on an invalid entity");
    return (size_type{0} + ... + remove_one<Ts>(e));
  }

  /// Whether `e` has every component in Ts; false for a dead or null id.
  template <class... Ts>
  [[nodiscard]] bool all_of(entity e) const noexcept {
    return (has<Ts>(e) && ...);
  }

  /// Whether `e` has at least one component in Ts; false for a dead or null id.
  template <class... Ts>
  [[nodiscard]] bool any_of(entity e) const noexcept {
    return (has<Ts>(e) || ...);
  }

  /// With no types: destroys every entity (their components included). With types: removes
  /// those components from every entity.
  template <class... Ts>
  void clear() {
    if constexpr (sizeof...(Ts) == 0) {
      for (const auto& pool : pools_) {
        if (pool) pool->clear();
      }
      // Every slot becomes free with a bumped version, so no old id is valid again.
      free_head_ = no_free;
      for (std::size_t i = slots_.size(); i > 0; --i) {
        const std::uint32_t index = static_cast<std::uint32_t>(i - 1);
        const entity slot = slots_[index];
        if (to_index(slot) == index) {
          slots_[index] = make_entity(free_head_, next_version(to_version(slot)));
        } else {
          slots_[index] = make_entity(free_head_, to_version(slot));
        }
        free_head_ = index;
      }
      alive_ = 0;
    } else {
      (clear_one<Ts>(), ...);
    }
  }

  /// Number of entities with a T.
  template <class T>
  [[nodiscard]] size_type count() const noexcept {
    const ecs::storage<T>* pool = find_pool<T>();
    return pool ? pool->size() : 0;
  }

  /// The pool of T (created empty if missing).
  template <class T>
  [[nodiscard]] ecs::storage<T>& storage() {
    return assure<T>();
  }
  /// The pool of T, or nullptr when no T was ever emplaced or asked for.
  template <class T>
  [[nodiscard]] const ecs::storage<T>* storage() const noexcept {
    return find_pool<T>();
  }

  /// A view over the entities that have all of Ts (pools are created if missing).
  template <class... Ts>
  [[nodiscard]] ecs::view<Ts...> view() {
    return ecs::view<Ts...>(&assure<std::remove_const_t<Ts>>()...);
  }
  /// A read-only view over the entities that have all of Ts; empty if a pool is missing.
  template <class... Ts>
  [[nodiscard]] ecs::view<const Ts...> view() const {
    return ecs::view<const Ts...>(find_pool<std::remove_const_t<Ts>>()...);
  }

  /// Per-world singletons (clock, services).
  [[nodiscard]] context& ctx() noexcept { return ctx_; }
  /// Per-world singletons (clock, services).
  [[nodiscard]] const context& ctx() const noexcept { return ctx_; }

 private:
  static constexpr std::uint32_t no_free = entity_traits::index_mask;

  template <class T>
  using storage_t = ecs::storage<T>;

  template <class T>
  storage_t<T>& assure() {
    static_assert(std::is_same_v<T, std::remove_cvref_t<T>>, "component types are plain object types");
    const std::uint32_t type = internal::type_index<T>();
    if (type >= pools_.size()) pools_.resize(type + 1);
    auto& pool = pools_[type];
    if (!pool) pool = std::make_unique<storage_t<T>>();
    return static_cast<storage_t<T>&>(*pool);
  }

  template <class T>
  storage_t<std::remove_cvref_t<T>>* find_pool() const noexcept {
    const std::uint32_t type = internal::type_index<std::remove_cvref_t<T>>();
    if (type >= pools_.size()) return nullptr;
    return static_cast<storage_t<std::remove_cvref_t<T>>*>(pools_[type].get());
  }

  template <class T>
  bool has(entity e) const noexcept {
    const storage_t<std::remove_cvref_t<T>>* pool = find_pool<T>();
    return pool != nullptr && pool->contains(e);
  }

  template <class T>
  size_type remove_one(entity e) {
    storage_t<T>* pool = find_pool<T>();
    return pool != nullptr && pool->remove(e) ? 1 : 0;
  }

  template <class T>
  void clear_one() {
    if (storage_t<T>* pool = find_pool<T>()) pool->clear();
  }

  // Declared first so it outlives the components, which may refer to its services.
  context ctx_;
  std::vector<std::unique_ptr<sparse_set>> pools_;
  std::vector<entity> slots_;
  std::uint32_t free_head_ = no_free;
  size_type alive_ = 0;
};

}  // namespace herd::ecs
