#pragma once
/// Views: iterate the entities that have every component in Ts.
///
/// `each(fn)` calls `fn(entity, Cs&...)` or `fn(Cs&...)` once per matching entity, where Cs are
/// the non-empty types of Ts in order: tag types (`std::is_empty_v`) filter the entities but are
/// not passed, as in EnTT. A `const` T gives `const T&`; a view taken from a const registry has
/// every type const.
///
/// How it walks: the smallest pool leads, backwards (last dense position first). When the pools
/// hold the same entities at the same dense positions up to some length k (the usual case for
/// entities created and given the same components in the same order; swap-and-pop removal of an
/// entity from all of them keeps them so), positions below k are read straight by index with no
/// lookup; the rest of the lead pool looks each entity up in the other pools. k is cached per
/// pair of pools and recomputed (one sequential compare) only after one of them changed.
///
/// What may change during each:
/// - Destroying the current entity, or removing any of its components, is safe: nothing is
///   skipped and nothing is visited twice.
/// - Creating entities and emplacing components on other entities is safe: entities that join
///   the lead pool during the walk are not visited (they are appended behind it); an entity of
///   the lead pool not yet visited that gains the missing components is visited (the lead pool is
///   the smallest one when each() starts). Emplacing may reallocate a pool,
///   so references to components of that type obtained earlier, including the ones passed to the
///   current call, must not be used after the emplace.
/// - Destroying other entities or removing their components, or clearing, keeps the walk memory
///   safe (every position is bounds-checked against the live pool and looked up again), but
///   entities may then be skipped or visited twice.
/// - Iterating the same pools from several threads at once is not safe, even through const
///   views: the alignment cache is shared state.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <utility>

#include "herd/ecs/entity.hpp"
#include "herd/ecs/fwd.hpp"
#include "herd/ecs/sparse_set.hpp"
#include "herd/ecs/storage.hpp"

namespace herd::ecs {

namespace internal {

/// The positions in Ts of the types that are passed to each() (the non-empty ones).
template <class... Ts>
struct passed_indices {
 private:
  static constexpr std::size_t count = (std::size_t{0} + ... + (is_tag_v<Ts> ? 0 : 1));
  static constexpr std::array<std::size_t, count> positions = [] {
    constexpr bool passed[] = {!is_tag_v<Ts>...};
    std::array<std::size_t, count> out{};
    std::size_t next = 0;
    for (std::size_t i = 0; i < sizeof...(Ts); ++i) {
      if (passed[i]) out[next++] = i;
    }
    return out;
  }();
  template <std::size_t... J>
  static auto make(std::index_sequence<J...>) -> std::index_sequence<positions[J]...>;

 public:
  using type = decltype(make(std::make_index_sequence<count>{}));
};

/// Pointer to the storage a view element type reads (const storage for a const type).
template <class T>
using storage_ptr_t =
    std::conditional_t<std::is_const_v<T>, const storage<std::remove_const_t<T>>*, storage<T>*>;

}  // namespace internal

template <class... Ts>
class view {
  static_assert(sizeof...(Ts) > 0, "a view needs at least one component type");

  static constexpr std::size_t count = sizeof...(Ts);
  using all = std::make_index_sequence<count>;
  using passed = typename internal::passed_indices<std::remove_const_t<Ts>...>::type;
  template <std::size_t I>
  using type_at = std::tuple_element_t<I, std::tuple<Ts...>>;

 public:
  /// The entity type passed to each().
  using entity_type = entity;

  /// An empty view (iterates nothing).
  view() noexcept = default;

  /// A view over these pools; a null pool makes the view empty.
  explicit view(internal::storage_ptr_t<Ts>... pools) noexcept
      : pools_{pools...}, sets_{static_cast<const sparse_set*>(pools)...} {}

  /// Upper bound of the entities each() visits: the size of the smallest pool.
  [[nodiscard]] std::size_t size_hint() const noexcept {
    if (!complete()) return 0;
    std::size_t smallest = sets_[0]->size();
    for (const sparse_set* set : sets_) smallest = std::min(smallest, set->size());
    return smallest;
  }

  /// Whether `e` has every component of the view; safe on any id.
  [[nodiscard]] bool contains(entity e) const noexcept {
    if (!complete()) return false;
    return std::all_of(sets_.begin(), sets_.end(), [e](const sparse_set* set) { return set->contains(e); });
  }

  /// Calls fn(entity, Cs&...) or fn(Cs&...) for every entity that has all of Ts (see the header
  /// comment for what fn may change).
  template <class Fn>
  void each(Fn fn) const {
    static_assert(takes_entity<Fn>(passed{}) || takes_components<Fn>(passed{}),
                  "each() needs fn(entity, Cs&...) or fn(Cs&...) for the non-empty types Cs");
    if (!complete()) return;
    std::size_t lead = 0;
    for (std::size_t j = 1; j < count; ++j) {
      if (sets_[j]->size() < sets_[lead]->size()) lead = j;
    }
    dispatch(fn, lead, all{});
  }

 private:
  template <class Fn, std::size_t... I>
  static constexpr bool takes_entity(std::index_sequence<I...>) {
    return std::is_invocable_v<Fn&, entity, type_at<I>&...>;
  }
  template <class Fn, std::size_t... I>
  static constexpr bool takes_components(std::index_sequence<I...>) {
    return std::is_invocable_v<Fn&, type_at<I>&...>;
  }

  [[nodiscard]] bool complete() const noexcept {
    return std::all_of(sets_.begin(), sets_.end(), [](const sparse_set* set) { return set != nullptr; });
  }

  template <class Fn, std::size_t... L>
  void dispatch(Fn& fn, std::size_t lead, std::index_sequence<L...>) const {
    static_cast<void>(((lead == L ? (walk<L>(fn), true) : false) || ...));
  }

  using changes_t = std::array<std::uint64_t, count>;

  // Whether every pool's positions below `limit` are as they were when `seen` was taken; if so,
  // `seen` is brought up to date.
  bool unchanged_below(changes_t& seen, std::size_t limit) const noexcept {
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint64_t now = sets_[j]->changes();
      if (now != seen[j] && sets_[j]->lowest_change_since(seen[j]) < limit) return false;
    }
    for (std::size_t j = 0; j < count; ++j) seen[j] = sets_[j]->changes();
    return true;
  }

  template <std::size_t... J>
  bool any_change(const changes_t& seen, std::index_sequence<J...>) const noexcept {
    // Unrolled, branch-free: lets the compiler keep the counters in registers.
    return ((std::uint64_t{0} | ... | (sets_[J]->changes() ^ seen[J]))) != 0;
  }

  template <std::size_t L, class Fn>
  void walk(Fn& fn) const {
    const sparse_set& lead = *sets_[L];
    changes_t seen{};
    for (std::size_t j = 0; j < count; ++j) seen[j] = sets_[j]->changes();
    const std::size_t n = lead.size();
    std::size_t aligned = n;
    for (std::size_t j = 0; j < count; ++j) {
      if (j != L) aligned = std::min(aligned, lead.aligned_prefix(*sets_[j]));
    }
    if (aligned < n) {
      walk_lookup<L>(fn, n, aligned);
      if (!unchanged_below(seen, aligned)) {
        walk_lookup<L>(fn, aligned, 0);
        return;
      }
    }
    walk_aligned<L>(fn, aligned, seen);
  }

  // Positions [0, end) of the lead pool, known to hold the same entity in every pool.
  template <std::size_t L, class Fn>
  void walk_aligned(Fn& fn, std::size_t end, changes_t& seen) const {
    std::size_t i = end;
    while (i > 0) {
      i = run_aligned<L>(fn, i, sets_[L]->data(), raw_pointers(all{}), seen);
      if (i == 0) return;
      // fn changed a pool at position i: go on by index if only visited positions moved (the
      // packed arrays may have been reallocated; run_aligned reloads them), by lookup otherwise.
      if (!unchanged_below(seen, i)) {
        walk_lookup<L>(fn, i, 0);
        return;
      }
    }
  }

  // Walks positions down from `end` until fn changes a pool; returns the position of that call,
  // or 0 once done. Kept free of stores other than fn's so the compiler can hoist the change
  // check out of the loop when fn provably leaves the pools alone.
  template <std::size_t L, class Fn, class Values>
  std::size_t run_aligned(Fn& fn, std::size_t end, const entity* entities, const Values values,
                          const changes_t seen) const {
    for (std::size_t i = end; i > 0;) {
      --i;
      call_aligned(fn, entities, values, i, passed{});
      if (any_change(seen, all{})) [[unlikely]]
        return i;
    }
    return 0;
  }

  // Positions [stop, start) of the lead pool, each looked up in the other pools.
  template <std::size_t L, class Fn>
  void walk_lookup(Fn& fn, std::size_t start, std::size_t stop) const {
    const sparse_set& lead = *sets_[L];
    std::array<std::size_t, count> positions{};
    for (std::size_t i = start; i > stop;) {
      --i;
      // The walk may have shrunk the lead pool (fn removed entities); carry on below its end.
      const std::size_t size = lead.size();
      if (i >= size) {
        i = size;
        continue;
      }
      const entity e = lead.at(i);
      positions[L] = i;
      if (locate<L>(e, positions, all{})) call_lookup(fn, e, positions, passed{});
    }
  }

  template <std::size_t L, std::size_t... J>
  bool locate(entity e, std::array<std::size_t, count>& positions, std::index_sequence<J...>) const noexcept {
    return ((J == L || (positions[J] = sets_[J]->find(e)) != sparse_set::npos) && ...);
  }

  template <std::size_t... J>
  auto raw_pointers(std::index_sequence<J...>) const noexcept {
    return std::make_tuple(std::get<J>(pools_)->raw()...);
  }

  template <class Fn, class Values, std::size_t... I>
  static void call_aligned(Fn& fn, const entity* entities, const Values& values, std::size_t i,
                           std::index_sequence<I...>) {
    if constexpr (takes_entity<Fn>(passed{})) {
      fn(entities[i], std::get<I>(values)[i]...);
    } else {
      static_cast<void>(entities);
      fn(std::get<I>(values)[i]...);
    }
  }

  template <class Fn, std::size_t... I>
  void call_lookup(Fn& fn, entity e, const std::array<std::size_t, count>& positions,
                   std::index_sequence<I...>) const {
    if constexpr (takes_entity<Fn>(passed{})) {
      fn(e, std::get<I>(pools_)->value_at(positions[I])...);
    } else {
      static_cast<void>(e);
      static_cast<void>(positions);
      fn(std::get<I>(pools_)->value_at(positions[I])...);
    }
  }

  std::tuple<internal::storage_ptr_t<Ts>...> pools_{};
  std::array<const sparse_set*, count> sets_{};
};

}  // namespace herd::ecs
